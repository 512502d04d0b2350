"""The plugin test kit for plugins written in Python: the contract checks and robots that
gaitlab::testing gives a C++ plugin's unit tests, run on the C++ side through the same
interfaces a run calls.

    import gaitlab.testing as kit
    kit.check_gait_contract(MyGait(duty_factor=0.8))               # raises AssertionError
    kit.check_gait_contract(MyGait(), kit.sample_quadruped())
"""

from __future__ import annotations

from typing import Dict, List, Optional, Sequence

import numpy as np

from . import _core
from .robot import Robot

__all__ = ["check_gait_contract", "command_for", "reference_hexapod", "run_analyser",
           "sample_quadruped", "sideways_hexapod", "standing_state", "zoo_octopod"]

_kit = _core.testing


def reference_hexapod() -> Robot:
    """The chapter's reference hexapod (configs/robots/hexapod.yaml)."""
    return Robot(_kit.reference_hexapod())


def sample_quadruped() -> Robot:
    """The sample quadruped (configs/robots/quadruped.urdf, derived stance and gains)."""
    return Robot(_kit.sample_quadruped())


def sideways_hexapod() -> Robot:
    """A hexapod whose legs extend along +-y (configs/robots/hexapod_sideways.urdf)."""
    return Robot(_kit.sideways_hexapod())


def zoo_octopod() -> Robot:
    """A robot of the zoo: eight spread legs, joint frames turned at random."""
    return Robot(_kit.zoo_octopod())


def standing_state(robot: Optional[Robot] = None, t: float = 0.0):
    """A RobotState of `robot` in its nominal stance, body level at the origin, every foot in
    contact, at time t."""
    return _kit.standing_state((robot or reference_hexapod())._model, t)


def check_gait_contract(gait, robot: Optional[Robot] = None, samples_per_cycle: int = 2000,
                        cycles: int = 3) -> None:
    """Prepares `gait` for `robot` (default the reference hexapod) and checks the contract
    every gait keeps: phases and progress in [0, 1), each leg's cycle advancing at
    1 / cycle_time, swing exactly when cycle < 1 - duty factor, the stance share equal to the
    duty factor, the pattern repeating after cycle_time, and, for a gait that claims static
    stability, the centre of mass inside the stance feet's polygon. Raises AssertionError
    saying what broke."""
    robot = robot or reference_hexapod()
    gait.prepare(robot)
    kept, why = _kit.check_gait_contract(gait, robot._model, samples_per_cycle, cycles)
    if not kept:
        raise AssertionError(f"{type(gait).__name__} breaks the gait contract: {why}")


def command_for(controller, measured, desired):
    """One controller step (after prepare) on the C++ side: its JointCommand."""
    return _kit.command_for(controller, measured, desired)


def run_analyser(analyser, states: Sequence, robot: Optional[Robot] = None,
                 waypoints: Sequence[Sequence[float]] = ((0.0, 0.0), (2.0, 0.0))) -> Dict[str, object]:
    """Drives `analyser` over hand-made RobotStates (prepare, observe each, finish) as a run
    does: its channels ("name[unit]"), rows (one per state), events and summary."""
    robot = robot or reference_hexapod()
    points = [np.asarray(w, dtype=float) for w in waypoints]
    out = _kit.run_analyser(analyser, robot._model, list(states), points)
    out["rows"] = np.asarray(out["rows"], dtype=float)
    return out
