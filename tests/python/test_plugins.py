"""Gaits, controllers and analysers written in Python (gaitlab.plugins): named in a config and
run by the command line, in a study and by gaitlab.run; handed to gaitlab.run; checked by the
plugin test kit (gaitlab.testing); and their failures reported with the Python place."""

import json
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import gaitlab
import gaitlab.testing as kit
from conftest import CLI, SOURCE, assert_consistent, cli

EXAMPLE = SOURCE / "configs/examples/python_ripple.yaml"
sys.path.insert(0, str(EXAMPLE.parent))
from python_gaits import BodyHeight, Ripple  # noqa: E402


@pytest.fixture(scope="module")
def cli_python_run(tmp_path_factory):
    """The example, its Python ripple and analyser, run whole by the command line."""
    out = tmp_path_factory.mktemp("python_cli") / "run"
    cli("run", EXAMPLE, "--no-plots", "--no-replay", "--log-level", "warn", "--out", out)
    assert_consistent(out)
    return out


def test_a_python_gait_walks_the_hexapod_2_m_from_the_command_line(cli_python_run):
    summary = json.loads((cli_python_run / "summary.json").read_text())
    assert summary["run"]["status"] == "arrived"
    assert summary["analyser.trajectory"]["distance_travelled"] > 1.9
    gait = summary["plugins"]["gait"]
    assert gait["type"] == "python:python_gaits.Ripple"
    assert gait["file"] == str(EXAMPLE.parent / "python_gaits.py")
    # The Python analyser's channel and section.
    section = summary["python:python_gaits.BodyHeight"]
    assert 0.09 < section["mean_clearance"] < 0.12 and section["low_share"] == 0.0
    header = (cli_python_run / "timeseries.csv").read_text().splitlines()[0]
    assert "body_clearance[m]" in header.split(",")


def test_the_python_ripple_runs_as_gait_ripple_does_bit_for_bit(cli_python_run, tmp_path):
    cpp = tmp_path / "cpp"
    cli("run", EXAMPLE, "--set", "gait.type=gait.ripple", "--no-plots", "--no-replay",
        "--log-level", "warn", "--out", cpp)
    assert (cli_python_run / "timeseries.csv").read_bytes() == (cpp / "timeseries.csv").read_bytes()
    assert (cli_python_run / "events.csv").read_bytes() == (cpp / "events.csv").read_bytes()


def test_gaitlab_run_runs_a_config_naming_python_plugins_as_the_cli_does(cli_python_run, tmp_path):
    run = gaitlab.run(EXAMPLE, out=tmp_path / "run")
    assert run.status == "arrived"
    assert (tmp_path / "run/timeseries.csv").read_bytes() == (cli_python_run / "timeseries.csv").read_bytes()
    assert run.summary["python:python_gaits.BodyHeight"]["mean_clearance"] > 0.09


def test_plugins_handed_to_gaitlab_run_take_their_slots(tmp_path):
    """A gait instance replaces the config's gait, an analyser class is appended, a
    controller class replaces the controller: the same run as the config that names them."""

    class Servo(gaitlab.Controller):
        """joint_servo's command: the desired angles and rates, through the servos."""
        command_mode = "position"

        def compute(self, measured, desired):
            return desired.q, desired.qd

    run = gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 2},
                      plugins=[Ripple(), BodyHeight, Servo], out=tmp_path / "given")
    assert run.config["gait"]["type"] == "python:python_gaits.Ripple"
    assert run.config["controller"]["type"].endswith("Servo")
    assert run.config["analysers"][-1]["type"] == "python:python_gaits.BodyHeight"
    assert len(run.config["analysers"]) == 8
    cpp = gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 2},
                      plugins=[BodyHeight], out=tmp_path / "cpp")
    assert cpp.config["gait"]["type"] == "gait.ripple"
    pd.testing.assert_frame_equal(run.timeseries, cpp.timeseries)
    # Outside the run, a class defined in a function is no plugin type any more.
    with pytest.raises(gaitlab.ConfigError, match="has no"):
        gaitlab.load_config(SOURCE / "configs/default.yaml",
                            set={"controller.type": run.config["controller"]["type"]})


def test_a_simulation_with_a_python_gait_steps_to_the_one_shot_run(tmp_path):
    settings = {"task.duration": 1}
    with gaitlab.Simulation(SOURCE / "configs/default.yaml", set=settings, plugins=[Ripple()],
                            out=tmp_path / "stepped") as sim:
        while sim.step(7):
            pass
    one_shot = gaitlab.run(SOURCE / "configs/default.yaml", set=settings, plugins=[Ripple()],
                           out=tmp_path / "one_shot")
    assert sim.run.config["gait"]["type"] == "python:python_gaits.Ripple"
    assert ((tmp_path / "stepped/timeseries.csv").read_bytes()
            == (tmp_path / "one_shot/timeseries.csv").read_bytes())


def test_a_class_made_where_no_file_is_runs(tmp_path):
    """A notebook's classes live in a module without a file: inspect cannot say where."""
    notebook = types.ModuleType("notebook_without_file")
    sys.modules[notebook.__name__] = notebook
    try:
        Made = type("Made", (Ripple,), {"__module__": notebook.__name__})
        run = gaitlab.run(SOURCE / "configs/default.yaml", set={"task.duration": 0.5},
                          plugins=[Made()], out=tmp_path / "run")
    finally:
        del sys.modules[notebook.__name__]
    assert run.status == "completed"
    assert run.summary["plugins"]["gait"] == {"file": "<python>", "type": "python:notebook_without_file.Made",
                                              "version": "0.1.0"}


def test_a_study_runs_python_plugins_and_tabulates_their_summary(tmp_path):
    study_file = tmp_path / "python.yaml"
    study_file.write_text(f"base: {EXAMPLE}\nvary:\n  physics.type: [physics.ode, physics.mujoco]\n")
    study = gaitlab.study(study_file, jobs=2, out=tmp_path / "study")
    assert list(study["ending"]) == ["arrived", "arrived"]
    assert (study["python:python_gaits.BodyHeight.mean_clearance"] > 0.09).all()


def test_the_contract_checks_pass_a_python_gait_and_catch_a_broken_one():
    kit.check_gait_contract(Ripple())
    kit.check_gait_contract(Ripple(), kit.zoo_octopod())

    class LateSwing(Ripple):
        """Declares the duty factor but swings for a sixth of the cycle more."""

        def phases(self, t, measured):
            return [(cycle < 0.5, cycle, progress) for _, cycle, progress in super().phases(t, measured)]

    with pytest.raises(AssertionError, match="LateSwing breaks the gait contract: .*swing"):
        kit.check_gait_contract(LateSwing())


def test_a_python_analyser_is_driven_by_the_kit():
    hexapod = kit.reference_hexapod()
    states = [kit.standing_state(hexapod, 0.001 * k) for k in range(10)]
    out = kit.run_analyser(BodyHeight(floor=0.5), states, hexapod)
    assert out["channels"] == ["body_clearance[m]"]
    assert out["rows"].shape == (10, 1)
    np.testing.assert_array_equal(out["rows"][:, 0], [s.body_position[2] for s in states])
    assert out["summary"]["low_share"] == 1.0
    # A plugin's RobotState has the arrays gaitlab.Simulation's state has.
    state = states[0]
    assert state.q.shape == (hexapod.joint_count,) and state.foot_contact.dtype == bool
    for name in ("foot_point", "foot_normal_force", "foot_friction_force"):
        assert getattr(state, name).shape == (hexapod.leg_count, 3)
    assert state.foot_contact.all() and (state.foot_point[:, 2] <= 0.05).all()


BROKEN = '''
import gaitlab

class Divides(gaitlab.PeriodicGait):
    def offsets(self, robot):
        return [0.0, 0.5] * (robot.leg_count // 2)

    def phases(self, t, measured):
        if t > 0.2:
            return 1 / 0
        return super().phases(t, measured)

class TooMany(Divides):
    def phases(self, t, measured):
        return super().phases(t, measured) + [(False, 0.0, 0.0)]

class Interrupted(Divides):
    def phases(self, t, measured):
        if t > 0.2 and measured is not None:  # a Ctrl-C while the run steps, not validation's look
            raise KeyboardInterrupt
        return super().phases(t, measured)

class NotAPlugin:
    pass

class BadDefault(gaitlab.Gait):
    parameters = {"x": gaitlab.Param(5.0, min=0.0, max=1.0)}
'''


@pytest.fixture()
def broken(tmp_path):
    (tmp_path / "broken_gaits.py").write_text(BROKEN)
    config = tmp_path / "walk.yaml"
    config.write_text((SOURCE / "configs/default.yaml").read_text()
                      .replace("robots/hexapod.yaml", str(SOURCE / "configs/robots/hexapod.yaml"))
                      .replace("type: gait.ripple", "type: python:broken_gaits.Divides"))
    return config


def test_a_python_failure_ends_the_run_with_its_file_line_and_function(broken, tmp_path):
    out = tmp_path / "run"
    cli("run", broken, "--set", "task.duration=1", "--no-plots", "--no-replay", "--out", out,
        check=False)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "plugin_failed"
    line = BROKEN.splitlines().index("            return 1 / 0") + 1
    assert (f"{broken.parent / 'broken_gaits.py'}:{line} in phases: ZeroDivisionError: division by zero"
            in summary["run"]["error"])
    run = gaitlab.run(broken, set={"task.duration": 1, "gait.type": "python:broken_gaits.TooMany"},
                      out=tmp_path / "too_many")
    assert run.status == "plugin_failed"
    assert "phases() gave 7 legs' phases; the robot has 6 legs" in run.summary["run"]["error"]


def test_a_keyboard_interrupt_in_a_python_plugin_ends_the_run_interrupted(broken, tmp_path):
    with pytest.raises(KeyboardInterrupt) as stopped:
        gaitlab.run(broken, set={"task.duration": 1, "gait.type": "python:broken_gaits.Interrupted"},
                    out=tmp_path / "run")
    assert stopped.value.run.status == "interrupted"
    assert 0.2 < stopped.value.run.summary["run"]["status_time"] < 1.0
    assert stopped.value.run.summary["run"]["status_detail"].startswith("stopped by SIGINT")


@pytest.mark.parametrize("gait_type, message", [
    ("python:broken_gaits.NotAPlugin", "is not a gaitlab.Gait, gaitlab.Controller or gaitlab.Analyser"),
    ("python:no_such_module.Gait", "no Python module 'no_such_module' on Python's path or beside the config"),
    ("python:broken_gaits.Missing", "module 'broken_gaits' .* has no 'Missing'"),
    ("python:broken_gaits.BadDefault", "parameter 'x' has an invalid default: 5.0 is above the maximum 1.0"),
    ("python:NoModule", "must be python:MODULE.CLASS"),
])
def test_a_bad_python_type_is_a_config_error_at_its_place(broken, gait_type, message):
    text = broken.read_text().replace("python:broken_gaits.Divides", gait_type)
    broken.write_text(text)
    line = next(i for i, row in enumerate(text.splitlines(), 1) if gait_type in row)
    result = cli("validate", broken, check=False)
    assert result.returncode != 0
    assert f"{broken}:{line}:" in result.stderr
    assert re.search(message, result.stderr), result.stderr


def test_a_python_controller_in_torque_mode_and_its_summary(tmp_path):
    class Limp(gaitlab.Controller):
        """No torque at all: the robot sinks to the ground."""
        command_mode = "torque"

        def prepare(self, robot):
            self.joints = robot.joint_count
            self.calls = 0

        def compute(self, measured, desired):
            self.calls += 1
            return np.zeros(self.joints)

        def summary(self):
            return {"calls": self.calls, "limp": True}

    run = gaitlab.run(SOURCE / "configs/default.yaml", plugins=[Limp],
                      set={"task.duration": 0.5}, out=tmp_path / "run")
    assert run.status == "fell"
    section = run.summary[run.config["controller"]["type"]]
    # A command at every control step of the run (1 kHz).
    assert section["calls"] == round(run.summary["run"]["sim_time"] * 1000)
    assert section["limp"] is True


def test_only_a_config_naming_a_python_type_starts_python(tmp_path):
    """The dynamic loader's own account (LD_DEBUG=libs) of what a run maps."""
    def libraries(config, out):
        result = subprocess.run([CLI, "run", config, "--set", "task.duration=0.1", "--no-plots",
                                 "--no-replay", "--out", out],
                                env={**os.environ, "LD_DEBUG": "libs"}, capture_output=True,
                                text=True, check=True)
        return result.stderr

    assert "libpython3" not in libraries(SOURCE / "configs/default.yaml", tmp_path / "cpp")
    assert "libpython3" in libraries(EXAMPLE, tmp_path / "python")
