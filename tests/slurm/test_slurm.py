"""`gaitlab study --executor slurm` against a real Slurm (Debian's slurm-wlm and munge, a private
single-node cluster started for these tests: private_slurm.py): the quick study through Slurm
gives the local executor's study.csv, number for number; a run cancelled mid-run (scancel) is
marked killed, and `--resume` runs it alone, after which the collect job shows every run.

ctest sets GAITLAB_CLI and GAITLAB_SOURCE_DIR (tests/CMakeLists.txt)."""

import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from private_slurm import PrivateSlurm  # noqa: E402

SOURCE = Path(os.environ["GAITLAB_SOURCE_DIR"])
CLI = os.environ["GAITLAB_CLI"]
# The two numbers of a summary that time the run itself: they differ between any two runs.
TIMINGS = {"run.wall_time", "run.real_time_factor"}


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    with PrivateSlurm(tmp_path_factory.mktemp("cluster")) as cluster:
        yield cluster


def gaitlab(slurm, *args, check=True):
    r = subprocess.run([CLI, *map(str, args)], env=slurm.env, capture_output=True, text=True)
    if check and r.returncode != 0:
        pytest.fail(f"gaitlab {' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def table(folder):
    """study.csv without the timing columns, as a list of rows."""
    with open(Path(folder) / "study.csv", newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if name not in TIMINGS]
    assert len(keep) == len(rows[0]) - len(TIMINGS), rows[0]
    return [[row[i] for i in keep] for row in rows]


def jobs_of(folder):
    with open(Path(folder) / "slurm" / "jobs.tsv") as f:
        return [line.rstrip("\n").split("\t") for line in f][1:]


def wait_for(condition, seconds, what, slurm):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.1)
    pytest.fail(f"{what} within {seconds} s; squeue: {slurm.queue()}\n{slurm.log('slurmctld')[-2000:]}")


def test_the_quick_study_through_slurm_is_the_local_study_and_resumes_a_cancelled_run(slurm, tmp_path):
    quick = SOURCE / "configs" / "studies" / "quick.yaml"
    local = tmp_path / "local"
    gaitlab(slurm, "study", quick, "-j", "2", "--no-plots", "--out", local)

    out = tmp_path / "slurm"
    submitted = gaitlab(slurm, "study", quick, "--executor", "slurm", "--no-plots", "--out", out)
    assert submitted.stdout.strip() == str(out)
    (array, kind, offset, tasks), (collect, collect_kind, _, _) = jobs_of(out)
    assert (kind, offset, tasks, collect_kind) == ("array", "0", "0-5", "collect")
    assert (out / "array.sbatch").is_file() and (out / "collect.sbatch").is_file()

    # The second run, cancelled once Slurm runs it and it has begun writing its folder.
    cancelled = out / "runs" / "2_gait.wave_physics.bullet"
    wait_for(lambda: [f"{array}_1", "R"] in slurm.queue() and (cancelled / "config.resolved.yaml").exists(),
             120, "task 1 did not start", slurm)
    subprocess.run(["scancel", f"{array}_1"], env=slurm.env, check=True)
    slurm.wait_until_empty(300)  # the other runs, then the collect job
    # Slurm's SIGTERM stopped the run at its next step: it wrote its record (status
    # interrupted) and its task lived on to say so and keep the run's log.
    rows = {row[0]: row for row in table(out)[1:]}
    status = table(out)[0].index("status")
    assert rows["2_gait.wave_physics.bullet"][status] == "interrupted", rows
    assert sorted(row[status] for row in rows.values()) == ["completed"] * 5 + ["interrupted"]
    assert (cancelled / "run.log").is_file()
    assert json.loads((cancelled / "summary.json").read_text())["run"]["status"] == "interrupted"
    assert "CANCELLED" in (out / "slurm" / f"{array}_1.out").read_text()
    counts = gaitlab(slurm, "study", "status", out).stdout
    assert ("  done     5\n  failed   0\n  stopped  1\n  running  0\n  pending  0\n"
            "  not run  0\n") in counts, counts
    assert "stopped: 2_gait.wave_physics.bullet" in counts, counts

    resumed = gaitlab(slurm, "study", "--resume", out, "--executor", "slurm", "--no-plots")
    assert "5 of 6 runs complete, 0 still queued in Slurm, 1 to run" in resumed.stderr, resumed.stderr
    assert [row[1:] for row in jobs_of(out)[2:]] == [["array", "1", "0"], ["collect", "", ""]]
    slurm.wait_until_empty(300)

    # Every run now, and the study as the local executor made it, number for number.
    assert table(out) == table(local)
    counts = gaitlab(slurm, "study", "status", out).stdout
    assert "  done     6\n  failed   0\n  stopped  0\n" in counts, counts
    assert (out / "runs.tsv").read_text() == (local / "runs.tsv").read_text()
    for run in rows:
        assert (out / "runs" / run / "run.status").read_text() == "completed\n"
        assert (out / "runs" / run / "timeseries.csv").read_bytes() == (
            local / "runs" / run / "timeseries.csv").read_bytes(), run
