"""gaitlab.Simulation: a run stepped from Python is the one-shot run bit for bit; its state
is the sensed one; commands from Python drive the joints; it ends honestly when closed early;
one run at a time in a process."""

import numpy as np
import pytest

import gaitlab
from conftest import SOURCE, assert_consistent

CONFIG = SOURCE / "configs/default.yaml"


def timings_removed(summary):
    run = dict(summary["run"])
    run.pop("wall_time", None)
    run.pop("real_time_factor", None)
    return {**summary, "run": run}


@pytest.mark.parametrize("engine", ["physics.ode", "physics.mujoco"])
def test_a_stepped_run_is_the_one_shot_run_bit_for_bit(tmp_path, engine):
    settings = {"task.duration": 1.0, "physics.type": engine}
    once = gaitlab.run(CONFIG, set=settings, out=tmp_path / "once")
    chunks = iter([1, 7, 250, 3, 0, 499])
    with gaitlab.Simulation(CONFIG, set=settings, out=tmp_path / "stepped") as sim:
        while sim.step(next(chunks, 100)):
            pass
        assert not sim.running and sim.steps_taken == 1001  # steps 0 .. 1000
    stepped = sim.run
    for name in ("timeseries.csv", "events.csv", "config.resolved.yaml"):
        assert (once.folder / name).read_bytes() == (stepped.folder / name).read_bytes(), name
    assert timings_removed(once.summary) == timings_removed(stepped.summary)
    assert stepped.status == "completed"


def test_the_state_is_what_the_last_step_sensed(tmp_path):
    robot = gaitlab.Robot.load(SOURCE / "configs/robots/hexapod.yaml")
    with gaitlab.Simulation(CONFIG, set={"task.duration": 2}, out=tmp_path / "s") as sim:
        assert sim.step(481)
        s = sim.state  # step 480's sense, at t = 0.48 s: a recorded row (50 Hz of 1 kHz)
        assert s["time"] == pytest.approx(0.48)
        assert s["q"].shape == s["qd"].shape == s["torque"].shape == (robot.joint_count,)
        assert s["foot_contact"].dtype == bool and s["foot_contact"].shape == (robot.leg_count,)
        assert s["foot_normal_force"].shape == (robot.leg_count, 3)
        # Walking, the loaded feet carry the robot's weight.
        assert s["foot_normal_force"][:, 2].sum() == pytest.approx(robot.total_mass * 9.80665, rel=0.25)
        assert np.linalg.norm(s["body_orientation"]) == pytest.approx(1.0)
        assert repr(sim).endswith(": 481 steps taken>")
    # The row the run recorded at that step holds the same numbers, exactly.
    row = sim.run.timeseries.iloc[24]
    assert row.name == pytest.approx(0.48)
    assert row["body_z"] == s["body_position"][2] and row["body_x"] == s["body_position"][0]
    assert row["L1_femur_q"] == s["q"][1] and row["L1_contact"] == s["foot_contact"][0]


def test_commands_from_python_drive_the_joints_and_release_gives_the_controller_back(tmp_path):
    with gaitlab.Simulation(CONFIG, set={"task.duration": 3}, out=tmp_path / "held") as sim:
        sim.step(1000)
        held = sim.state["q"].copy()
        sim.command(target_position=held)
        worst = 0.0
        for _ in range(50):
            sim.step(10)
            worst = max(worst, float(np.abs(sim.state["q"] - held).max()))
        # Held within the servo's sag; the gait alone moves its joints by far more in 0.5 s.
        assert worst < 0.05
        sim.release()
        sim.step(500)
        assert float(np.abs(sim.state["q"] - held).max()) > 0.1
        # Torque mode: no torque at all, and the body sinks.
        z = sim.state["body_position"][2]
        sim.command(torque=np.zeros(len(held)))
        sim.step(300)
        assert sim.state["body_position"][2] < z - 0.01
        with pytest.raises(ValueError, match="one value per joint"):
            sim.command(target_position=[0.0, 1.0])
        with pytest.raises(ValueError, match="numbers"):
            sim.command(torque=np.full(len(held), np.nan))


def test_a_simulation_closed_early_is_interrupted_where_it_is(tmp_path):
    sim = gaitlab.Simulation(CONFIG, set={"task.duration": 5}, out=tmp_path / "early")
    sim.step(700)
    run = sim.close()
    assert run.status == "interrupted"
    assert "stopped by its caller at t = 0.7 s" in run.status_detail
    assert run.summary["run"]["sim_time"] == pytest.approx(0.7)
    assert_consistent(run.folder)
    assert sim.close() is run and not sim.running
    with pytest.raises(RuntimeError, match="closed"):
        sim.step(1)


def test_one_run_at_a_time_in_a_process(tmp_path):
    with gaitlab.Simulation(CONFIG, set={"task.duration": 1}, out=tmp_path / "a") as sim:
        sim.step(10)
        with pytest.raises(RuntimeError, match="Simulation is open"):
            gaitlab.run(CONFIG, set={"task.duration": 0.1}, out=tmp_path / "b")
        with pytest.raises(RuntimeError, match="Simulation is open"):
            gaitlab.Simulation(CONFIG, set={"task.duration": 0.1}, out=tmp_path / "c")
    assert gaitlab.run(CONFIG, set={"task.duration": 0.1}, out=tmp_path / "d").status == "completed"
    # A bad config is refused as gaitlab.run refuses it, and leaves the engines free.
    with pytest.raises(gaitlab.ConfigError):
        gaitlab.Simulation(CONFIG, set={"gait.type": "gait.none"})
    gaitlab.Simulation(CONFIG, set={"task.duration": 0.1}, out=tmp_path / "e").close()
