"""Types of gaitlab._core, the C++ extension (for editors and type checkers)."""

from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Leg = Union[int, str]  # a leg by index or by name

class Config:
    """A loaded, validated pipeline config."""

    @property
    def file(self) -> str: ...
    @property
    def resolved_yaml(self) -> str: ...
    @property
    def resolved(self) -> Dict[str, object]: ...

def load_config(path: str, set: Sequence[str] = ..., plugin_paths: Sequence[str] = ...) -> Config: ...
def load_config_text(
    text: str, source_name: str, base_dir: str, set: Sequence[str] = ..., plugin_paths: Sequence[str] = ...
) -> Config: ...
def run(
    config: Config, out_dir: str = ..., progress: Optional[Callable[[float, float, float], None]] = ...
) -> Tuple[str, bool, str, Optional[BaseException]]: ...

class RobotModel:
    @staticmethod
    def load(path: str) -> "RobotModel": ...
    @property
    def name(self) -> str: ...
    @property
    def source_file(self) -> str: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def standing_q(self) -> np.ndarray: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def leg_count(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    def leg(self, leg: Leg) -> Dict[str, object]:
        """name, joints, mount, mount_rotation, stance, lower, upper, foot_radius, first_joint"""
    def forward_kinematics(self, leg: Leg, q: ArrayLike) -> np.ndarray:
        """The foot centre in the leg frame, m."""
    def inverse_kinematics(
        self, leg: Leg, foot: ArrayLike, seed: Optional[ArrayLike] = ...
    ) -> Tuple[np.ndarray, str, int]:
        """(q, status, joint): status "ok" or why not (q then the nearest posture within limits);
        joint the limiting joint's index for "joint limit", else -1."""
    def jacobian(self, leg: Leg, q: ArrayLike) -> np.ndarray:
        """d(foot)/dq, 3 x joints, leg frame."""
    def jacobian_dot(self, leg: Leg, q: ArrayLike, qd: ArrayLike) -> np.ndarray: ...
    def mass_matrix(self, leg: Leg, q: ArrayLike) -> np.ndarray:
        """M(q), joints x joints, kg m^2."""
    def coriolis_torque(self, leg: Leg, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
        """H(q, qd), N m."""
    def gravity_torque(self, leg: Leg, q: ArrayLike, gravity: Optional[ArrayLike] = ...) -> np.ndarray:
        """G(q) for gravity in the leg frame (default: a level body's), N m."""
    def inverse_dynamics(
        self,
        leg: Leg,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        gravity: Optional[ArrayLike] = ...,
        foot_force: ArrayLike = ...,
    ) -> np.ndarray:
        """tau = M qdd + H + G - J^T F (F the force on the foot, leg frame), N m."""
    def gravity_in_leg_frame(self, leg: Leg, body_to_world: ArrayLike = ...) -> np.ndarray: ...
    def leg_to_body(self, leg: Leg, point: ArrayLike) -> np.ndarray: ...
    def body_to_leg(self, leg: Leg, point: ArrayLike) -> np.ndarray: ...

def plugins(plugin_paths: Sequence[str] = ...) -> List[Dict[str, object]]: ...
def default_plugin_folders() -> List[str]: ...
def load_yaml_file(path: str) -> object: ...
def validate_study(path: str, set: Sequence[str] = ...) -> None: ...
def set_log_level(level: str) -> None: ...
def plot_scripts_folder() -> str: ...
def command_line() -> str: ...

# -- plugins written in Python (python_plugins.cpp; gaitlab.plugins subclasses the bases) ---

class LegPhase:
    swing: bool
    cycle: float
    progress: float
    def __init__(self, swing: bool, cycle: float, progress: float) -> None: ...

class StepShape:
    step_height: float
    stride_length: float
    def __init__(self, step_height: float, stride_length: float) -> None: ...

class RobotState:
    """The sensed state at one step; each array a copy."""
    time: float
    body_position: np.ndarray
    body_orientation: np.ndarray  # (w, x, y, z)
    body_linear_velocity: np.ndarray
    body_angular_velocity: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    torque: np.ndarray
    foot_contact: np.ndarray
    foot_point: np.ndarray
    foot_normal_force: np.ndarray
    foot_friction_force: np.ndarray

class JointTargets:
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    def __init__(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> None: ...

class JointCommand:
    mode: str
    torque: np.ndarray
    target_position: np.ndarray
    target_velocity: np.ndarray

class StepView:
    state: RobotState
    desired: JointTargets
    command: JointCommand
    step: int
    phases: List[LegPhase]
    arrived: bool
    feet: np.ndarray
    centre_of_mass: np.ndarray

class Terrain:
    def height(self, x: float, y: float) -> float: ...

class AnalysisContext:
    robot: object
    waypoints: np.ndarray
    terrain: Terrain

class AnalysisSink:
    def declare_channel(self, name: str, unit: str) -> int: ...
    def set(self, channel: int, value: float) -> None: ...
    def raise_event(self, time: float, type: str, subject: str, detail: str = ...,
                    values: Dict[str, object] = ...) -> None: ...

class Gait:
    def __init__(self) -> None: ...

class Controller:
    def __init__(self) -> None: ...

class Analyser:
    def __init__(self) -> None: ...
