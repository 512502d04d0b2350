"""Reading run and study folders into pandas: what ``gaitlab run`` and ``gaitlab study`` wrote.

A run folder holds summary.json, timeseries.csv (one column per channel, headed
``name[unit]``), events.csv and config.resolved.yaml; a study folder holds study.csv (a row per
run: the grid's values, the status and every summary number), study.json and runs/NAME/.
"""

from __future__ import annotations

import html
import io
import json
import os
import signal
import subprocess
import sys
from functools import cached_property
from pathlib import Path
from typing import Dict, Iterator, Optional

import pandas as pd

from . import _core

__all__ = ["Run", "load_run", "load_study"]


def _split_unit(header: str) -> tuple[str, str]:
    """"L1_coxa_torque[N m]" -> ("L1_coxa_torque", "N m"); a header without one -> (it, "")."""
    if header.endswith("]") and "[" in header:
        at = header.rindex("[")
        return header[:at], header[at + 1 : -1]
    return header, ""


def _read_channels(path: Path) -> tuple[pd.DataFrame, Dict[str, str]]:
    # float_precision="round_trip": the numbers exactly as written (gaitlab writes the
    # shortest text that reads back to the same double), not pandas' faster approximation.
    source = path
    if path.name.endswith(".partial.csv"):
        # A killed run's rows: whole lines only (the last may have been cut by the kill).
        text = path.read_text()
        source = io.StringIO(text[: text.rfind("\n") + 1])
    frame = pd.read_csv(source, float_precision="round_trip")
    units: Dict[str, str] = {}
    names = []
    for header in frame.columns:
        name, unit = _split_unit(header)
        names.append(name)
        units[name] = unit
    frame.columns = names
    # A bool channel (unit "bool", written 0 or 1) is a bool column.
    for name, unit in units.items():
        if unit == "bool" and name in frame.columns:
            frame[name] = frame[name].astype(bool)
    return frame, units


class Run:
    """One run folder, read lazily: each part is read the first time it is asked for."""

    def __init__(self, folder: os.PathLike | str):
        self.folder = Path(folder).resolve()
        # A run killed outright (SIGKILL) wrote no summary, only the rows it had flushed.
        self.killed = (not (self.folder / "summary.json").is_file()
                       and (self.folder / "timeseries.partial.csv").is_file())
        if not (self.folder / "summary.json").is_file() and not self.killed:
            raise FileNotFoundError(
                f"{self.folder}: not a run folder (no summary.json, no timeseries.partial.csv)"
            )

    @cached_property
    def summary(self) -> dict:
        """summary.json: the run's outcome and each analyser's section. A killed run's is
        only its ending: interrupted, at the last row it flushed."""
        if self.killed:
            rows = self.timeseries
            reached = float(rows.index[-1]) if len(rows) else 0.0
            return {"run": {"status": "interrupted", "status_time": reached, "sim_time": reached,
                            "completed": False, "arrived": False, "fell": False,
                            "status_detail": "killed before it wrote its summary; the rows it "
                                             "had flushed are in timeseries.partial.csv"}}
        return json.loads((self.folder / "summary.json").read_text())

    @property
    def status(self) -> str:
        """How the run ended: arrived, completed, fell, left_terrain, sank, diverged,
        interrupted or plugin_failed (summary.json's run.status)."""
        return self.summary.get("run", {}).get("status", "unknown")

    @property
    def status_detail(self) -> str:
        """The ending in a sentence, with its time and, where there is one, the place."""
        return self.summary.get("run", {}).get("status_detail", "")

    @cached_property
    def timeseries(self) -> pd.DataFrame:
        """Every recorded channel, indexed by time (s); names without their units, which are
        in ``.units`` and in the frame's ``attrs["units"]``."""
        name = "timeseries.partial.csv" if self.killed else "timeseries.csv"
        frame, units = _read_channels(self.folder / name)
        frame = frame.set_index("time")
        frame.attrs["units"] = units  # time's, "s", with the channels'
        return frame

    @property
    def units(self) -> Dict[str, str]:
        """Each channel's unit, by channel name ("N m", "rad", "bool", ...), and the index's:
        ``units["time"]`` is "s"."""
        return self.timeseries.attrs["units"]

    @cached_property
    def events(self) -> pd.DataFrame:
        """events.csv: time (s), type (slip, unreachable, fall, ...), subject, detail (none for a
        killed run: events are written at the end)."""
        if self.killed and not (self.folder / "events.csv").is_file():
            return pd.DataFrame(columns=["time", "type", "subject", "detail"])
        frame, units = _read_channels(self.folder / "events.csv")
        frame.attrs["units"] = units
        return frame

    @cached_property
    def config(self) -> dict:
        """The resolved config the run ran (every default filled in), as a dict typed as the
        core read it (YAML 1.2: ``physics.params.cfm`` is the float 1e-09)."""
        return _core.load_yaml_file(str(self.folder / "config.resolved.yaml"))

    @property
    def replay(self) -> Optional[Path]:
        """The run's replay.html (the 3D playback page), when it was written."""
        page = self.folder / "replay.html"
        return page if page.is_file() else None

    def plot(self) -> Path:
        """Draws the run's figures into its plots/ folder (what ``gaitlab run`` draws after a
        run, with matplotlib); returns that folder. Raises RuntimeError if the script fails."""
        _run_script("plot_run.py", self.folder)
        return self.folder / "plots"

    def write_replay(self) -> Path:
        """Writes the run's replay.html (its 3D playback page) and returns it."""
        _run_command("replay", str(self.folder))
        return self.folder / "replay.html"

    def __repr__(self) -> str:
        run = self.summary.get("run", {})
        return (
            f"<gaitlab.Run {self.folder.name}: {run.get('gait', '?')} on "
            f"{run.get('backend', '?')}, {self.status}>"
        )

    def _repr_html_(self) -> str:
        """A notebook's view: the ending, and the summary's numbers by analyser."""
        run = self.summary.get("run", {})
        rows = "".join(
            f"<tr><td>{html.escape(k)}</td><td>{html.escape(str(v))}</td></tr>"
            for k, v in _flat(self.summary).items() if not k.startswith("run.")
        )
        return (
            f"<div><b>gaitlab run</b> {html.escape(self.folder.name)}: "
            f"{html.escape(str(run.get('gait', '?')))} on {html.escape(str(run.get('backend', '?')))}, "
            f"<b>{html.escape(self.status)}</b> ({html.escape(self.status_detail)})"
            f"<details><summary>summary</summary><table>{rows}</table></details></div>"
        )


def _flat(tree: dict, prefix: str = "") -> Dict[str, object]:
    """{"analyser": {"slip": {"slips": 3}}} -> {"analyser.slip.slips": 3}: numbers and text."""
    out: Dict[str, object] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flat(value, name + "."))
        elif not isinstance(value, list):
            out[name] = value
    return out


def _run_script(script: str, folder: Path) -> None:
    """Runs one of gaitlab's plot scripts on a folder with Debian's interpreter (matplotlib's)."""
    python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    path = Path(_core.plot_scripts_folder()) / script
    done = subprocess.run([python, str(path), str(folder)], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{path} {folder}: exit {done.returncode}: {done.stderr.strip()}")


def _run_command(*arguments: str, ok: tuple = (0,), show_progress: bool = False):
    """Runs the gaitlab command line installed beside this package's core; (its standard
    output, its exit code). An exit code not in `ok` raises RuntimeError with what it printed
    on stderr.
    `show_progress`: its stderr goes to this process's (a study's progress lines). Ctrl-C
    reaches it as it reaches this process; it is waited for, so that it ends as it does on the
    command line (a study writes its table, its runs interrupted), and then raised here."""
    program = _core.command_line()
    if not os.path.exists(program):
        raise RuntimeError(f"the gaitlab command line is not at {program}")
    with subprocess.Popen([program, *arguments], stdout=subprocess.PIPE,
                          stderr=None if show_progress else subprocess.PIPE, text=True) as child:
        try:
            out, err = child.communicate()
        except KeyboardInterrupt:
            # A terminal's Ctrl-C reached it too; a KeyboardInterrupt of this process alone is
            # passed on (the command line stops at its first signal, and dies at its third).
            try:
                child.wait(timeout=2)
            except subprocess.TimeoutExpired:
                child.send_signal(signal.SIGINT)
                child.wait()
            if child.returncode not in ok:
                raise
            return "", child.returncode  # the caller says what its stop means
    if child.returncode not in ok:
        raise RuntimeError(f"gaitlab {' '.join(arguments)}: exit {child.returncode}: {(err or '').strip()}")
    return out, child.returncode


def load_run(folder: os.PathLike | str) -> Run:
    """Reads a run folder (``gaitlab run``'s, or one of a study's runs/NAME)."""
    return Run(folder)


def load_study(folder: os.PathLike | str) -> pd.DataFrame:
    """Reads a study folder into one tidy DataFrame: a row per run, indexed by the run's name,
    with the grid's values (one column per varied key, as study.csv labels them), the
    status, every number of the run's summary (flattened: "analyser.slip.slip_ratio") and
    the run's folder. ``df.gaitlab.run(name)`` loads one run; ``df.attrs`` holds the study's
    name, axes and metrics from study.json."""
    folder = Path(folder).resolve()
    if not (folder / "study.csv").is_file():
        raise FileNotFoundError(f"{folder}: not a study folder (no study.csv)")
    frame = pd.read_csv(folder / "study.csv", float_precision="round_trip", dtype={"run": str})
    frame = frame.set_index("run")
    # Whether each run completed, arrived or fell: bool columns (study.csv writes 1 or 0, or
    # nothing for a run that did not run).
    for column in frame.columns:
        if column.split(".")[-1] in ("completed", "arrived", "fell"):
            values = frame[column]
            if values.dropna().isin([True, False, "true", "false", 0, 1]).all():
                mapped = values.map({True: True, False: False, "true": True, "false": False, 1: True, 0: False})
                frame[column] = mapped.astype("boolean")
    meta_file = folder / "study.json"
    if not meta_file.is_file():
        raise FileNotFoundError(f"{folder}: not a study folder (no study.json)")
    try:
        meta = json.loads(meta_file.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"{meta_file}:{e.lineno}:{e.colno}: not a study's JSON ({e.msg})") from e
    by_name = {r["name"]: r for r in meta.get("runs", [])}
    # The runs' folders where the study keeps them now (runs/NAME), so a moved study still reads.
    frame["folder"] = [
        str(folder / "runs" / name)
        if (folder / "runs" / name).is_dir()
        else by_name.get(name, {}).get("folder", "")
        for name in frame.index
    ]
    frame.attrs["study"] = meta.get("name", folder.name)
    frame.attrs["folder"] = str(folder)
    frame.attrs["axes"] = [a["key"] for a in meta.get("axes", [])]
    frame.attrs["metrics"] = meta.get("metrics", [])
    return frame


@pd.api.extensions.register_dataframe_accessor("gaitlab")
class _StudyAccessor:
    """``df.gaitlab`` on a frame from :func:`load_study`: its runs."""

    def __init__(self, frame: pd.DataFrame):
        if "folder" not in frame.columns:
            raise AttributeError("df.gaitlab needs a frame from gaitlab.load_study (a 'folder' column)")
        self._frame = frame

    def run(self, name: str) -> Run:
        """The run called `name` (a row's index)."""
        return Run(self._frame.loc[name, "folder"])

    def runs(self) -> Iterator[Run]:
        """Every run that finished (has a summary.json), in the table's order."""
        for folder in self._frame["folder"]:
            if (Path(folder) / "summary.json").is_file():
                yield Run(folder)
