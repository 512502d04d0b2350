"""gaitlab.run: the same run as the command line's, bit for bit; configs as files or dicts;
errors as the command line prints them."""

import json
import os
import signal
import threading
from pathlib import Path

import pytest
import yaml

import gaitlab
from conftest import INSTALLED_PREFIX, SOURCE, cli
from summary_checks import contradictions

# What a run writes besides the time it took: these files must be equal byte for byte.
EXACT = ("timeseries.csv", "events.csv", "config.resolved.yaml")


def summary_without_timing(folder):
    summary = json.loads((folder / "summary.json").read_text())
    for key in ("wall_time", "real_time_factor"):
        summary["run"].pop(key)
    return summary


def test_a_run_from_python_is_the_command_lines_bit_for_bit(cli_run, tmp_path):
    calls = []
    run = gaitlab.run(
        SOURCE / "configs/default.yaml",
        set={"task.duration": 2},
        out=tmp_path / "py",
        progress=lambda sim, duration, wall: calls.append((sim, duration)),
    )
    assert run.folder == (tmp_path / "py").resolve()
    assert run.summary["run"]["completed"]
    for name in EXACT:
        assert (run.folder / name).read_bytes() == (cli_run / name).read_bytes(), name
    assert summary_without_timing(run.folder) == summary_without_timing(cli_run)
    # Every 500 steps of 1 ms, in order, of the 2 s asked for.
    assert [sim for sim, _ in calls] == sorted(sim for sim, _ in calls)
    assert len(calls) >= 4 and all(duration == 2 for _, duration in calls)


def test_a_config_given_as_a_dict_runs_as_its_file(cli_run, tmp_path):
    config = yaml.safe_load((SOURCE / "configs/default.yaml").read_text())
    run = gaitlab.run(config, set={"task.duration": 2}, out=tmp_path / "dict",
                      base_dir=SOURCE / "configs")
    assert (run.folder / "timeseries.csv").read_bytes() == (cli_run / "timeseries.csv").read_bytes()
    assert run.summary["config"] == "<dict>"


def test_a_bad_config_raises_config_error_with_the_command_lines_messages(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        (SOURCE / "configs/default.yaml").read_text()
        .replace("type: gait.ripple", "type: gait.ripple\n  params: {duty_factor: 1.7}")
        .replace("robot: robots/hexapod.yaml", f"robot: {SOURCE}/configs/robots/hexapod.yaml")
        .replace("record_rate: 50", "record_rate: -3")
    )
    with pytest.raises(gaitlab.ConfigError) as caught:
        gaitlab.run(bad)
    printed = cli("validate", bad, check=False)
    assert printed.returncode == 2
    lines = printed.stderr.splitlines()
    assert len(caught.value.diagnostics) >= 2
    assert lines[-1] == f"{len(caught.value.diagnostics)} error(s); nothing was run"
    assert str(caught.value).splitlines() == lines[:-1]
    first = caught.value.diagnostics[0]
    assert first.file == str(bad) and first.line > 0 and first.column > 0
    assert first.key_path == "gait.params.duty_factor"
    assert f"{bad}:{first.line}:{first.column}: gait.params.duty_factor: " in str(caught.value)


def test_a_bad_override_and_a_bad_dict_are_config_errors_too(tmp_path):
    with pytest.raises(gaitlab.ConfigError, match="^set physics.type=physics.none: physics.type: no plugin offers type 'physics.none'"):
        gaitlab.load_config(SOURCE / "configs/default.yaml", set={"physics.type": "physics.none"})
    with pytest.raises(gaitlab.ConfigError, match="<dict>:"):
        gaitlab.load_config({"gait": {"type": "gait.nothing"}}, base_dir=tmp_path)


def test_a_progress_callback_that_raises_stops_the_run_and_keeps_its_record(tmp_path):
    def stop(sim, duration, wall):
        if sim > 0.6:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough") as raised:
        gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 2},
                    out=tmp_path / "stopped", progress=stop)
    # Stopped at the step after the callback, its record written whole and attached.
    run = raised.value.run
    assert run.status == "interrupted"
    assert 0.6 < run.summary["run"]["sim_time"] < 2
    assert len(run.timeseries) == round(run.summary["run"]["sim_time"] * 50) + 1


def test_ctrl_c_stops_a_python_run_with_keyboard_interrupt_and_the_run_attached(tmp_path):
    # A real SIGINT to this process, from another thread, while the run steps.
    def interrupt():
        import os
        import signal
        import time
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    with pytest.raises(KeyboardInterrupt) as raised:
        gaitlab.run(SOURCE / "configs/default.yaml",
                    set={"task.duration": 600, "gait.type": "gait.wave",
                         "task.waypoints": [[0, 0], [4, 0]]},
                    out=tmp_path / "ctrl_c")
    run = raised.value.run
    assert run.status == "interrupted"
    assert 0 < run.summary["run"]["sim_time"] < 600
    assert (tmp_path / "ctrl_c" / "events.csv").read_text().count(",interrupted,") == 1


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_sigterm_and_sighup_stop_a_python_run_and_exit_as_the_command_line_does(tmp_path, signum):
    # The signal's default handler would end the process and lose the run (under nohup SIGHUP
    # is ignored: this test asks for the default).
    before = signal.signal(signum, signal.SIG_DFL)
    sent = []

    def send_once(sim, duration, wall):
        if not sent:
            sent.append(sim)
            os.kill(os.getpid(), signum)

    try:
        with pytest.raises(SystemExit) as raised:
            gaitlab.run(SOURCE / "configs/default.yaml",
                        set={"task.duration": 600, "gait.type": "gait.wave",
                             "task.waypoints": [[0, 0], [4, 0]]},
                        out=tmp_path / "stopped", progress=send_once)
        # The run's handler was the run's alone: the default is back.
        assert signal.getsignal(signum) == signal.SIG_DFL
    finally:
        signal.signal(signum, before)
    assert raised.value.code == 128 + signum
    run = raised.value.run
    assert run.status == "interrupted"
    assert sent[0] < run.summary["run"]["sim_time"] < 600
    assert contradictions(run.summary) == []


def test_other_threads_run_while_a_run_steps_and_runs_in_threads_go_one_at_a_time(tmp_path):
    # The GIL is released while the run steps: a Python thread counting meanwhile has counted
    # on between two progress calls (which hold the GIL), where a run holding the GIL would
    # have stopped it.
    counted = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            counted[0] += 1

    seen = []
    counter = threading.Thread(target=count)
    counter.start()
    try:
        gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 2}, out=tmp_path / "c",
                    progress=lambda *_: seen.append(counted[0]))
    finally:
        done.set()
        counter.join()
    assert seen[-1] > seen[0]
    # Two runs started from two threads: one after the other (their progress calls, every 500
    # steps from the first step to the last, do not interleave), each the run made alone.
    import time
    outs = [tmp_path / "a", tmp_path / "b"]
    calls = {str(o): [] for o in outs}
    threads = [
        threading.Thread(target=gaitlab.run, args=(SOURCE / "configs/default.yaml",),
                         kwargs={"set": {"task.duration": 1}, "out": o,
                                 "progress": lambda *_, o=o: calls[str(o)].append(time.monotonic())})
        for o in outs
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = [(min(c), max(c)) for c in calls.values()]
    assert all(len(c) == 3 for c in calls.values()), calls  # steps 0, 500 and 1000
    assert a1 < b0 or b1 < a0, f"the runs overlapped: {calls}"
    alone = gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 1}, out=tmp_path / "alone")
    for o in outs:
        assert (o / "timeseries.csv").read_bytes() == (alone.folder / "timeseries.csv").read_bytes()


@pytest.mark.skipif(not INSTALLED_PREFIX, reason="the robot search path of an installed package")
def test_an_installed_package_finds_the_bundled_robots(tmp_path):
    # A config of its own naming a robot by its bare name: found in PREFIX/share/gaitlab/robots,
    # as the command line finds it.
    config = tmp_path / "mine.yaml"
    config.write_text((SOURCE / "configs/default.yaml").read_text().replace("robots/hexapod.yaml", "hexapod.yaml"))
    loaded = gaitlab.load_config(config, set={"task.duration": 0.1})
    assert loaded.resolved["robot"].endswith("share/gaitlab/robots/hexapod.yaml")
    assert Path(loaded.resolved["robot"]).resolve().is_relative_to(Path(INSTALLED_PREFIX).resolve())
