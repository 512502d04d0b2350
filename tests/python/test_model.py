"""gaitlab.Robot: the bindings give the C++ kernels' values exactly (tests/python/
kernel_values.cpp prints them from the core), and the values are the physics they claim."""

import json
import os
import subprocess

import numpy as np
import pytest

import gaitlab
from conftest import SOURCE

ROBOTS = [SOURCE / "configs/robots/hexapod.yaml", SOURCE / "configs/robots/quadruped.urdf"]


def cpp_kernels(robot_file, leg, q, qd, qdd):
    text = subprocess.run(
        [os.environ["GAITLAB_KERNEL_VALUES"], str(robot_file), leg,
         ",".join(repr(float(x)) for x in q), ",".join(repr(float(x)) for x in qd),
         ",".join(repr(float(x)) for x in qdd)],
        capture_output=True, text=True, check=True).stdout
    return json.loads(text)


def postures(robot, leg, count, rng):
    """Random postures inside the leg's joint limits."""
    info = robot.leg(leg)
    return [rng.uniform(info["lower"], info["upper"]) for _ in range(count)]


@pytest.mark.parametrize("robot_file", ROBOTS, ids=lambda p: p.name)
def test_every_kernel_is_the_cores_exactly(robot_file):
    robot = gaitlab.Robot.load(str(robot_file))
    rng = np.random.default_rng(7)
    for leg_index in range(robot.leg_count):
        name = robot.leg(leg_index)["name"]
        q = postures(robot, name, 1, rng)[0]
        qd = rng.uniform(-2, 2, size=q.size)
        qdd = rng.uniform(-20, 20, size=q.size)
        c = cpp_kernels(robot_file, name, q, qd, qdd)
        force = np.array(c["foot_force"])
        assert np.array_equal(robot.forward_kinematics(name, q), c["forward_kinematics"])
        assert np.array_equal(robot.jacobian(name, q), c["jacobian"])
        assert np.array_equal(robot.jacobian_dot(name, q, qd), c["jacobian_dot"])
        assert np.array_equal(robot.mass_matrix(name, q), c["mass_matrix"])
        assert np.array_equal(robot.coriolis_torque(name, q, qd), c["coriolis_torque"])
        assert np.array_equal(robot.gravity_torque(name, q), c["gravity_torque"])
        assert np.array_equal(robot.inverse_dynamics(name, q, qd, qdd, foot_force=force),
                              c["inverse_dynamics"])
        ik_q, status, _ = robot.inverse_kinematics(name, robot.forward_kinematics(name, q),
                                                   seed=robot.leg(name)["stance"])
        assert status == c["inverse_kinematics_status"]
        assert np.array_equal(ik_q, c["inverse_kinematics"])
        # A leg by index is the leg by name.
        assert np.array_equal(robot.jacobian(leg_index, q), c["jacobian"])


@pytest.mark.parametrize("robot_file", ROBOTS, ids=lambda p: p.name)
def test_the_kernels_are_the_physics(robot_file):
    robot = gaitlab.Robot.load(str(robot_file))
    rng = np.random.default_rng(11)
    for leg in range(robot.leg_count):
        for q in postures(robot, leg, 5, rng):
            # J is d(foot)/dq: central differences of forward kinematics.
            h = 1e-6
            numeric = np.column_stack([
                (robot.forward_kinematics(leg, q + h * e) - robot.forward_kinematics(leg, q - h * e)) / (2 * h)
                for e in np.eye(q.size)])
            assert np.allclose(robot.jacobian(leg, q), numeric, atol=1e-8)
            m = robot.mass_matrix(leg, q)
            assert np.allclose(m, m.T, atol=1e-15) and np.all(np.linalg.eigvalsh(m) > 0)
            # At rest with no foot force the inverse dynamics is gravity alone; at rest it
            # needs no Coriolis torque.
            zero = np.zeros(q.size)
            assert np.allclose(robot.inverse_dynamics(leg, q, zero, zero), robot.gravity_torque(leg, q),
                               atol=1e-12)
            assert np.allclose(robot.coriolis_torque(leg, q, zero), 0, atol=1e-15)
        # Inverse kinematics of a foot the leg reaches near its stance comes back to it (the
        # chapter's legs solve on the knee-up branch only, the stance's).
        info = robot.leg(leg)
        for _ in range(5):
            q = np.clip(info["stance"] + rng.uniform(-0.2, 0.2, size=info["stance"].size),
                        info["lower"], info["upper"])
            foot = robot.forward_kinematics(leg, q)
            ik_q, status, _ = robot.inverse_kinematics(leg, foot, seed=info["stance"])
            assert status == "ok", (info["name"], q)
            assert np.allclose(robot.forward_kinematics(leg, ik_q), foot, atol=1e-6)


def test_names_masses_and_clear_errors():
    robot = gaitlab.Robot.load(str(SOURCE / "configs/robots/hexapod.yaml"))
    assert [robot.leg(i)["name"] for i in range(robot.leg_count)] == ["L1", "L2", "L3", "R1", "R2", "R3"]
    assert robot.leg("L1")["joints"] == ["L1_coxa", "L1_femur", "L1_tibia"]
    assert robot.joint_count == 18 and robot.standing_q.shape == (18,)
    assert robot.total_mass > 0
    with pytest.raises(KeyError, match="no leg 'L9'"):
        robot.jacobian("L9", [0, 0, 0])
    with pytest.raises(IndexError):
        robot.jacobian(6, [0, 0, 0])
    with pytest.raises(ValueError, match="q has 2 values; leg 'L1' has 3 joints"):
        robot.forward_kinematics("L1", [0.1, 0.2])
    with pytest.raises(gaitlab.ConfigError, match="nan.urdf:"):
        gaitlab.Robot.load(str(SOURCE / "tests/robots/nan.urdf"))


def test_plugins_are_the_command_lines_with_their_schemas():
    from conftest import cli

    listed = gaitlab.plugins()
    types = [p["type"] for p in listed]
    printed = cli("plugins").stdout
    assert types and all(t in printed for t in types)
    ode = next(p for p in listed if p["type"] == "physics.ode")
    assert ode["kind"] == "physics"
    timestep = next(p for p in ode["parameters"] if p["name"] == "timestep")
    # Defaults typed as their parameter, choices a list.
    assert timestep["type"] == "real" and isinstance(timestep["default"], float)
    assert timestep["default"] > 0 and timestep["unit"] == "s" and timestep["choices"] == []
    servo = next(p for p in ode["parameters"] if p["name"] == "servo")
    assert servo["type"] == "choice" and servo["default"] == "auto"
    assert servo["choices"] == ["auto", "explicit", "implicit"]
    every = {(p["type"], q["name"]): q for p in listed for q in p["parameters"]}
    assert every[("analyser.energetics", "electrical")]["default"] is True
    assert every[("analyser.energetics", "gear_ratio")]["default"] == [200.0]
    assert all(isinstance(x, float) for x in every[("analyser.energetics", "gear_ratio")]["default"])
    assert every[("physics.ode", "timestep")]["default"] == timestep["default"]


def test_plugins_finds_the_modules_of_the_folders_it_is_given():
    from pathlib import Path

    from conftest import TEST_MODULES
    fixtures = TEST_MODULES / "throwing"
    assert "gait.throwing" not in {p["type"] for p in gaitlab.plugins()}
    found = {p["type"]: p for p in gaitlab.plugins([str(fixtures)])}
    assert found["gait.throwing"]["file"] == str(fixtures / "gaitlab-gait-throwing_gait.so")
    assert "fault" in {param["name"] for param in found["gait.throwing"]["parameters"]}
