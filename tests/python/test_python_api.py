"""What a researcher working in Python and Jupyter meets: signatures, docstrings and reprs,
pickling and stacked postures, the log level, errors in Python's words, a study, plots and
the replay page made from Python."""

import inspect
import io
import json
import pickle
from contextlib import redirect_stderr

import numpy as np
import pytest

import gaitlab
from conftest import SOURCE


@pytest.fixture(scope="module")
def robot():
    return gaitlab.Robot.load(SOURCE / "configs/robots/quadruped.urdf")


def test_the_robot_has_signatures_docstrings_and_a_repr_that_say_what_it_is(robot):
    parameters = list(inspect.signature(gaitlab.Robot.inverse_dynamics).parameters)
    assert parameters == ["self", "leg", "q", "qd", "qdd", "gravity", "foot_force"]
    for name in ("forward_kinematics", "jacobian", "mass_matrix", "inverse_kinematics", "load"):
        assert getattr(gaitlab.Robot, name).__doc__, name
    text = repr(robot)
    assert text.startswith("<gaitlab.Robot sample_quadruped: 4 legs, 12 joints, ")
    assert "quadruped.urdf" in text
    assert repr(gaitlab.load_config(SOURCE / "configs/default.yaml")).startswith("<gaitlab.Config ")


def test_the_robot_pickles_and_its_kernels_take_stacked_postures(robot):
    again = pickle.loads(pickle.dumps(robot))
    stance = robot.leg(0)["stance"]
    assert np.array_equal(again.forward_kinematics(0, stance), robot.forward_kinematics(0, stance))
    rng = np.random.default_rng(3)
    q = stance + 0.1 * rng.standard_normal((5, 3))
    qd = rng.standard_normal((5, 3))
    feet = robot.forward_kinematics("FL_foot", q)
    assert feet.shape == (5, 3)
    for k in range(5):
        assert np.array_equal(feet[k], robot.forward_kinematics("FL_foot", q[k]))
        assert np.array_equal(robot.jacobian(0, q)[k], robot.jacobian(0, q[k]))
        assert np.array_equal(robot.mass_matrix(0, q)[k], robot.mass_matrix(0, q[k]))
        # A posture's arguments stacked, the one gravity for all.
        assert np.array_equal(robot.inverse_dynamics(0, q, qd, qd)[k],
                              robot.inverse_dynamics(0, q[k], qd[k], qd[k]))
    with pytest.raises(ValueError, match="rows"):
        robot.coriolis_torque(0, q, qd[:3])


def test_the_log_level_is_set_from_python(tmp_path, capfd):
    with pytest.raises(ValueError, match="must be trace, debug, info, warn, error or off"):
        gaitlab.set_log_level("loud")
    try:
        gaitlab.set_log_level("off")
        gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 0.2}, out=tmp_path / "quiet")
        assert "run completed" not in capfd.readouterr().err
        gaitlab.set_log_level("info")
        gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 0.2}, out=tmp_path / "told")
        assert "run completed" in capfd.readouterr().err
    finally:
        gaitlab.set_log_level("info")


def test_errors_name_the_arguments_python_has(tmp_path):
    a_file = tmp_path / "not_a_folder"
    a_file.write_text("")
    with pytest.raises(gaitlab.ConfigError) as caught:
        gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 0.1}, out=a_file)
    assert caught.value.diagnostics[0].key_path == "out"
    assert "--out" not in str(caught.value) and "--set" not in str(caught.value)
    with pytest.raises(gaitlab.ConfigError, match="^set task.duration=soon: "):
        gaitlab.load_config(SOURCE / "configs/default.yaml", set={"task.duration": "soon"})


def test_a_study_runs_from_python_and_its_runs_plot_and_replay(tmp_path):
    table = gaitlab.study(
        {"name": "two_gaits", "base": str(SOURCE / "configs/default.yaml"),
         "set": {"task.duration": 0.5}, "vary": {"gait.type": ["gait.wave", "gait.ripple"]}},
        jobs=2, out=tmp_path / "study", base_dir=tmp_path)
    assert list(table["gait.type"]) == ["gait.wave", "gait.ripple"]
    assert table["run.completed"].all() and str(table["run.completed"].dtype) == "boolean"
    assert not list(tmp_path.glob(".gaitlab-*")), "the dict's file is removed"
    run = table.gaitlab.run(table.index[0])
    plots = run.plot()
    assert sorted(p.name for p in plots.glob("*.png")), "plots drawn"
    page = run.write_replay()
    assert page.is_file() and b"gaitlab-data" in page.read_bytes()
    html = run._repr_html_()
    assert run.status in html and "analyser.trajectory.mean_speed" in html
    # A bad study is refused in this process, with its place, before anything runs.
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base: {SOURCE}/configs/default.yaml\nvary:\n  gait.type: [gait.nothing]\n")
    with pytest.raises(gaitlab.ConfigError, match="gait.nothing"):
        gaitlab.study(bad, out=tmp_path / "never")
    assert not (tmp_path / "never").exists()


def test_ctrl_c_stops_a_study_from_python_with_its_table(tmp_path):
    # Ctrl-C as a terminal sends it: SIGINT to the whole process group (Python, the study, its
    # runs). The study ends as on the command line and gaitlab.study raises KeyboardInterrupt
    # with the table.
    import os
    import signal
    import subprocess
    import sys
    import time

    script = f"""
import gaitlab
try:
    gaitlab.study({{"name": "stopped", "base": {str(SOURCE / "configs/default.yaml")!r},
                   "set": {{"task.duration": 60}}, "vary": {{"gait.type": ["gait.wave", "gait.ripple"]}}}},
                  jobs=2, out={str(tmp_path / "study")!r}, base_dir={str(tmp_path)!r})
except KeyboardInterrupt as e:
    print("interrupted:", ",".join(e.study["status"]))
"""
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, start_new_session=True, env=os.environ)
    deadline = time.time() + 60
    while len(list((tmp_path / "study").glob("runs/*/timeseries.partial.csv"))) < 2 and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    os.killpg(child.pid, signal.SIGINT)
    out, err = child.communicate(timeout=120)
    assert child.returncode == 0, err
    assert out.startswith("interrupted: "), (out, err)
    statuses = out.split(": ", 1)[1].strip().split(",")
    assert len(statuses) == 2 and all(s != "completed" for s in statuses), statuses
    assert not list(tmp_path.glob(".gaitlab-*"))
