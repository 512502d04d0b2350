"""What tools/plot_run.py and tools/plot_study.py share: reading a run's timeseries.csv, and
saving a figure so that a process killed at any moment leaves no half-written file behind.

The figure is written into an unnamed file in its folder (O_TMPFILE) and only linked under
its name once complete; where the file system has no O_TMPFILE, into a hidden temporary that
is renamed into place.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_timeseries(folder):
    """A run folder's timeseries.csv as {channel name (unit cut off): [values]}; None if absent."""
    path = os.path.join(folder, "timeseries.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = [h.split("[")[0] for h in rows[0]]
    return {n: [float(r[i]) for r in rows[1:]] for i, n in enumerate(names)}


def _link(fd, name, folder_fd):
    # linkat(AT_SYMLINK_FOLLOW) on /proc/self/fd/N names an O_TMPFILE file. Python calls
    # plain link(), which does not follow the /proc link, unless a dir_fd is given.
    os.link("/proc/self/fd/%d" % fd, name, src_dir_fd=folder_fd, follow_symlinks=True)


def _publish_unnamed(fd, final):
    folder_fd = os.open(os.path.dirname(final), os.O_RDONLY | os.O_DIRECTORY)
    try:
        try:
            _link(fd, final, folder_fd)
            return
        except FileExistsError:
            pass
        # link() does not replace: link a hidden second name, then rename it over the old file.
        hidden = os.path.join(os.path.dirname(final), ".%s.%d.new" % (os.path.basename(final), os.getpid()))
        if os.path.lexists(hidden):
            os.unlink(hidden)
        _link(fd, hidden, folder_fd)
        os.replace(hidden, final)
    finally:
        os.close(folder_fd)


def save(fig, folder, name, dpi=110):
    """Writes fig as folder/plots/name atomically and closes it; returns the path."""
    plots = os.path.join(folder, "plots")
    os.makedirs(plots, exist_ok=True)
    final = os.path.join(plots, name)
    try:
        fd = os.open(plots, os.O_TMPFILE | os.O_WRONLY, 0o644)
    except (OSError, AttributeError):
        fd = None
    if fd is None:
        hidden = os.path.join(plots, ".%s.partial" % name)
        fig.savefig(hidden, dpi=dpi, format="png")
        plt.close(fig)
        os.replace(hidden, final)
        return final
    with os.fdopen(fd, "wb", closefd=False) as f:
        fig.savefig(f, dpi=dpi, format="png")
        f.flush()
        os.fsync(fd)
    plt.close(fig)
    try:
        _publish_unnamed(fd, final)
    finally:
        os.close(fd)
    return final
