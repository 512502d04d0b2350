"""Shared fixtures of the Python package's tests: the build tree's CLI, and a real run and a
real study made with it once per session (ctest sets GAITLAB_CLI, GAITLAB_SOURCE_DIR,
GAITLAB_KERNEL_VALUES and PYTHONPATH; see tests/CMakeLists.txt)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(os.environ["GAITLAB_SOURCE_DIR"])
CLI = os.environ["GAITLAB_CLI"]
# The build tree's test plugins (tests/plugin_fixtures), beside its CLI unless told.
TEST_MODULES = Path(os.environ.get("GAITLAB_TEST_MODULES", Path(CLI).parent.parent / "test_modules"))
# Set when the suite runs on an installed package (tests/external_plugin/downstream_test.sh):
# its prefix, under which the package imported must be.
INSTALLED_PREFIX = os.environ.get("GAITLAB_INSTALLED_PREFIX")
if INSTALLED_PREFIX:
    import gaitlab  # noqa: E402

    assert Path(gaitlab.__file__).resolve().is_relative_to(Path(INSTALLED_PREFIX).resolve()), gaitlab.__file__
sys.path.insert(0, str(SOURCE / "tools"))
from summary_checks import contradictions  # noqa: E402


def assert_consistent(run_folder):
    """The run's summary.json does not contradict itself (tools/summary_checks.py)."""
    summary = json.loads((Path(run_folder) / "summary.json").read_text())
    assert contradictions(summary) == [], (run_folder, summary["run"])


def cli(*args, check=True):
    """Runs the gaitlab command line; returns the finished process (stdout, stderr as text)."""
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=check)


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """The default config, 2 s of it, run by the command line."""
    out = tmp_path_factory.mktemp("cli") / "run"
    cli("run", SOURCE / "configs/default.yaml", "--set", "task.duration=2", "--no-plots",
        "--no-replay", "--log-level", "warn", "--out", out)
    assert_consistent(out)
    return out


@pytest.fixture(scope="session")
def study_folder(tmp_path_factory):
    """The chapter's wave-vs-ripple study, small: two gaits, two engines, two terrain seeds,
    2 s each, made by `gaitlab study`."""
    folder = tmp_path_factory.mktemp("study")
    study = folder / "wave_vs_ripple.yaml"
    study.write_text(
        f"""name: wave_vs_ripple
base: {SOURCE}/configs/seed/test3_rough_wave.yaml
set: {{task.duration: 2}}
vary:
  gait.type: [gait.wave, gait.ripple]
  physics.type: [physics.ode, physics.mujoco]
  task.seed: [1, 2]
repeat_over: task.seed
metrics:
  - {{key: analyser.trajectory.mean_speed, label: speed, unit: m/s}}
  - {{key: analyser.slip.slip_share, label: slip share}}
"""
    )
    out = folder / "out"
    cli("study", study, "-j", "2", "--no-plots", "--log-level", "warn", "--out", out)
    for run in (out / "runs").iterdir():
        assert_consistent(run)
    return out
