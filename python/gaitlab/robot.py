"""gaitlab.Robot: a robot model (gaitlab YAML, or URDF with its overlay) and its kernels.

Each kernel works on one leg (by index or by name) in the leg's frame, on numpy arrays, and
takes one posture or many: ``q`` of shape (joints,) or (N, joints) gives one answer or N
stacked along the first axis. The C++ core computes every value (gaitlab._core).
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional, Tuple, Union

import numpy as np

from . import _core

Leg = Union[int, str]

__all__ = ["Robot"]


def _stacked(kernel, *arrays):
    """kernel(*rows) for one posture (1-D arrays), or stacked over the first axis for N
    (2-D arrays of the same length; a 1-D argument is used for every row)."""
    arrays = [None if a is None else np.asarray(a, dtype=float) for a in arrays]
    batched = [a for a in arrays if a is not None and a.ndim == 2]
    if not batched:
        return kernel(*arrays)
    n = batched[0].shape[0]
    if any(a.shape[0] != n for a in batched):
        raise ValueError(f"stacked arguments have {sorted({a.shape[0] for a in batched})} rows; give one count")
    rows = [kernel(*[a[k] if a is not None and a.ndim == 2 else a for a in arrays]) for k in range(n)]
    return np.stack(rows)


class Robot:
    """A robot model. ``Robot.load(path)`` reads a gaitlab YAML robot or a URDF (with the
    ``NAME.overlay.yaml`` beside it); the model is immutable. It pickles as its file's path,
    so it can be handed to ``multiprocessing`` workers (each reads the file again)."""

    def __init__(self, model: _core.RobotModel):
        self._model = model

    @classmethod
    def load(cls, path: Union[str, os.PathLike]) -> "Robot":
        """Reads a robot file; raises ConfigError naming the file and place of what is wrong."""
        return cls(_core.RobotModel.load(os.fspath(path)))

    # -- what it is --------------------------------------------------------------------------

    @property
    def name(self) -> str:
        """The robot's name (the URDF's <robot name>, or the YAML's)."""
        return self._model.name

    @property
    def source_file(self) -> str:
        """The file it was read from."""
        return self._model.source_file

    @property
    def total_mass(self) -> float:
        """Body and legs, kg."""
        return self._model.total_mass

    @property
    def standing_q(self) -> np.ndarray:
        """Every joint's standing angle in joint order, rad."""
        return self._model.standing_q

    @property
    def warnings(self) -> List[str]:
        """What the loader warned of (repaired inertias, missing meshes, ...)."""
        return self._model.warnings

    @property
    def leg_count(self) -> int:
        return self._model.leg_count

    @property
    def joint_count(self) -> int:
        return self._model.joint_count

    @property
    def leg_names(self) -> List[str]:
        return [self._model.leg(i)["name"] for i in range(self.leg_count)]

    def leg(self, leg: Leg) -> Dict[str, object]:
        """One leg: name, joints (names), mount (m) and mount_rotation (leg frame to body frame),
        stance, lower and upper (rad), foot_radius (m), first_joint (its first index in the
        robot's joint vectors)."""
        return self._model.leg(leg)

    # -- kernels -----------------------------------------------------------------------------

    def forward_kinematics(self, leg: Leg, q: np.ndarray) -> np.ndarray:
        """The foot centre in the leg frame, m: shape (3,), or (N, 3) for N postures."""
        return _stacked(lambda q: self._model.forward_kinematics(leg, q), q)

    def inverse_kinematics(
        self, leg: Leg, foot: np.ndarray, seed: Optional[np.ndarray] = None
    ) -> Tuple[np.ndarray, str, int]:
        """(q, status, joint) for a foot target in the leg frame: status "ok" or why not (q then
        the nearest posture within the limits), joint the limiting joint's index for "joint
        limit", else -1. One target (3,) only: a batch of targets is a loop of warm starts,
        which the caller should order."""
        return self._model.inverse_kinematics(leg, np.asarray(foot, dtype=float),
                                              None if seed is None else np.asarray(seed, dtype=float))

    def jacobian(self, leg: Leg, q: np.ndarray) -> np.ndarray:
        """d(foot)/dq in the leg frame: (3, joints), or (N, 3, joints)."""
        return _stacked(lambda q: self._model.jacobian(leg, q), q)

    def jacobian_dot(self, leg: Leg, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The Jacobian's time derivative along qd: (3, joints), or (N, 3, joints)."""
        return _stacked(lambda q, qd: self._model.jacobian_dot(leg, q, qd), q, qd)

    def mass_matrix(self, leg: Leg, q: np.ndarray) -> np.ndarray:
        """M(q), kg m^2: (joints, joints), or (N, joints, joints)."""
        return _stacked(lambda q: self._model.mass_matrix(leg, q), q)

    def coriolis_torque(self, leg: Leg, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """H(q, qd), N m: (joints,), or (N, joints)."""
        return _stacked(lambda q, qd: self._model.coriolis_torque(leg, q, qd), q, qd)

    def gravity_torque(self, leg: Leg, q: np.ndarray, gravity: Optional[np.ndarray] = None) -> np.ndarray:
        """G(q) for gravity in the leg frame (default: a level body's), N m."""
        return _stacked(lambda q, g: self._model.gravity_torque(leg, q, g), q, gravity)

    def inverse_dynamics(
        self,
        leg: Leg,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        gravity: Optional[np.ndarray] = None,
        foot_force: Optional[np.ndarray] = None,
    ) -> np.ndarray:
        """tau = M qdd + H + G - J^T F, N m (F the force on the foot in the leg frame, default
        none; gravity in the leg frame, default a level body's)."""
        force = np.zeros(3) if foot_force is None else foot_force
        return _stacked(lambda q, qd, qdd, g, f: self._model.inverse_dynamics(leg, q, qd, qdd, g, f),
                        q, qd, qdd, gravity, force)

    def gravity_in_leg_frame(self, leg: Leg, body_to_world: Optional[np.ndarray] = None) -> np.ndarray:
        """Standard gravity in the leg frame for a body turned by body_to_world (default level)."""
        rotation = np.eye(3) if body_to_world is None else np.asarray(body_to_world, dtype=float)
        return self._model.gravity_in_leg_frame(leg, rotation)

    def leg_to_body(self, leg: Leg, point: np.ndarray) -> np.ndarray:
        """A point in the leg frame, in the body frame: (3,) or (N, 3)."""
        return _stacked(lambda p: self._model.leg_to_body(leg, p), point)

    def body_to_leg(self, leg: Leg, point: np.ndarray) -> np.ndarray:
        """A point in the body frame, in the leg frame: (3,) or (N, 3)."""
        return _stacked(lambda p: self._model.body_to_leg(leg, p), point)

    # -- Python's protocols ------------------------------------------------------------------

    def __reduce__(self):
        return (Robot.load, (self.source_file,))

    def __repr__(self) -> str:
        return (f"<gaitlab.Robot {self.name}: {self.leg_count} legs, {self.joint_count} joints, "
                f"{self.total_mass:.3f} kg, from {os.path.basename(self.source_file)}>")
