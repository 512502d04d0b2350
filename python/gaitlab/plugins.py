"""Gaits, controllers and analysers written in Python.

Subclass :class:`Gait`, :class:`Controller` or :class:`Analyser`: the same contract as the C++
interfaces (docs/python.md, "Plugins in Python"). Declare the parameters in ``parameters``;
the core validates a config's values against them as it does a C++ plugin's, and makes the
object with them as keyword arguments. Then either name the class in a config::

    gait: {type: python:my_gaits.Crawl, params: {duty_factor: 0.8}}

(``my_gaits`` found on Python's path or beside the config; the command line and studies start
an interpreter for it), or hand the class or an instance to ``gaitlab.run(..., plugins=[...])``.
Each call from the run takes the GIL; what a plugin raises ends the run as ``plugin_failed``
with the file, line and function.
"""

from __future__ import annotations

import contextlib
import importlib
import inspect
import json
import math
import sys
from typing import Dict, Iterator, List, Mapping, Optional, Sequence, Tuple

from . import _core

__all__ = ["Analyser", "Controller", "Gait", "LegPhase", "Param", "PeriodicGait", "StepShape"]

LegPhase = _core.LegPhase
StepShape = _core.StepShape
PYTHON_PREFIX = "python:"


class Param:
    """A declared parameter: its default (None: the config must give it), bounds, unit, doc.
    The type follows the default (float: real, int: integer, bool: boolean, str: string, list:
    list of reals) unless ``type`` says it, as gaitlab.plugins() names types ("real", "integer",
    "boolean", "string", "choice", "real list" (or "real_list"), "path"); ``choices`` makes a
    choice."""

    _TYPES = ("real", "integer", "boolean", "string", "choice", "real list", "path")

    def __init__(self, default=None, *, type: Optional[str] = None, min: float = -math.inf,
                 max: float = math.inf, unit: str = "", doc: str = "",
                 choices: Optional[Sequence[str]] = None):
        if type is None:
            if choices is not None:
                type = "choice"
            elif isinstance(default, bool):
                type = "boolean"
            elif isinstance(default, int):
                type = "integer"
            elif isinstance(default, float):
                type = "real"
            elif isinstance(default, str):
                type = "string"
            elif isinstance(default, (list, tuple)):
                type = "real list"
            else:
                raise TypeError("Param: give a default or a type")
        type = type.replace("_", " ")
        if type not in self._TYPES:
            raise ValueError(f"Param type {type!r} is not one of {', '.join(self._TYPES)}")
        self.default, self.type, self.min, self.max = default, type, float(min), float(max)
        self.unit, self.doc, self.choices = unit, doc, list(choices or [])

    def yaml_default(self) -> Optional[str]:
        """The default as YAML text, as a C++ descriptor gives it (None: required)."""
        if self.default is None:
            return None
        if self.type == "boolean":
            return "true" if self.default else "false"
        if self.type == "real":
            return repr(float(self.default))
        if self.type == "real list":
            return json.dumps([float(v) for v in self.default])
        return json.dumps(self.default) if isinstance(self.default, str) else str(self.default)


def _declared(cls) -> Dict[str, Param]:
    """The class's parameters, each a Param (a bare value is the default of one)."""
    return {name: p if isinstance(p, Param) else Param(p) for name, p in cls.parameters.items()}


def _init(plugin, params: Mapping[str, object]) -> None:
    """self.params: the declared defaults, then what was given (names checked)."""
    declared = _declared(type(plugin))
    unknown = sorted(set(params) - set(declared))
    if unknown:
        raise TypeError(f"{type(plugin).__name__} has no parameter {', '.join(unknown)} "
                        f"(it declares: {', '.join(declared) or 'none'})")
    plugin.params = {name: p.default for name, p in declared.items()}
    plugin.params.update(params)


class Gait(_core.Gait):
    """Which legs swing, and how far through its swing or stance each leg is, at a time.

    Define cycle_time(), duty_factor(), phases(t, measured) and, unless the gait declares
    ``step_height`` and ``stride_length`` parameters, step_shape(). ``phases`` returns, per leg
    in the robot's order, a LegPhase or (swing, cycle, progress): cycle in [0, 1) advancing at
    1 / cycle_time, swing exactly when cycle < 1 - duty_factor, progress in [0, 1) through the
    swing or stance. ``measured`` is the sensed RobotState (None in a kinematics-only run)."""

    parameters: Mapping[str, object] = {}
    version = "0.1.0"

    def __init__(self, **params):
        _core.Gait.__init__(self)
        _init(self, params)

    def prepare(self, robot) -> None:
        """Binds the gait to a robot (a gaitlab.Robot); raise ValueError if it cannot drive it."""

    def cycle_time(self) -> float:
        raise NotImplementedError(f"{type(self).__name__} must define cycle_time()")

    def duty_factor(self) -> float:
        raise NotImplementedError(f"{type(self).__name__} must define duty_factor()")

    def step_shape(self) -> StepShape:
        if "step_height" in self.params and "stride_length" in self.params:
            return StepShape(self.params["step_height"], self.params["stride_length"])
        raise NotImplementedError(f"{type(self).__name__} must define step_shape()")

    def statically_stable(self) -> bool:
        """True only if the legs on the ground always keep the robot statically stable."""
        return False

    def phases(self, t: float, measured):
        raise NotImplementedError(f"{type(self).__name__} must define phases(t, measured)")


class PeriodicGait(Gait):
    """A cyclic gait from one duty factor and a phase offset per leg: define offsets(robot).
    The phases are computed as the built-in periodic gaits compute theirs, so a PeriodicGait
    with gait.wave's offsets runs bit for bit as gait.wave does."""

    parameters = {
        "cycle_time": Param(1.2, min=0.05, max=100.0, unit="s", doc="duration of one gait cycle"),
        "duty_factor": Param(0.75, min=0.05, max=0.999,
                             doc="share of the cycle each leg is on the ground"),
        "step_height": Param(0.04, min=0.0, max=1.0, unit="m", doc="swing foot clearance"),
        "stride_length": Param(0.08, min=0.0, max=2.0, unit="m",
                               doc="foot travel relative to the body per cycle"),
    }

    def offsets(self, robot) -> Sequence[float]:
        """Each leg's phase offset, in cycles [0, 1), in the robot's leg order."""
        raise NotImplementedError(f"{type(self).__name__} must define offsets(robot)")

    def prepare(self, robot) -> None:
        offsets = [float(o) for o in self.offsets(robot)]
        if len(offsets) != robot.leg_count:
            raise ValueError(f"offsets() gave {len(offsets)} offsets for {robot.leg_count} legs")
        if any(not 0.0 <= o < 1.0 for o in offsets):
            raise ValueError(f"offsets must lie in [0, 1): {offsets}")
        self._offsets = offsets
        self._cycle, self._duty = float(self.params["cycle_time"]), float(self.params["duty_factor"])
        self._last_progress = math.nextafter(1.0, 0.0)

    def cycle_time(self) -> float:
        return self._cycle

    def duty_factor(self) -> float:
        return self._duty

    def phases(self, t: float, measured):
        swing_share = 1.0 - self._duty
        out = []
        for offset in self._offsets:
            cycle = t / self._cycle - offset
            cycle -= math.floor(cycle)
            if cycle >= 1.0:  # floor of a value just below an integer
                cycle = 0.0
            swing = cycle < swing_share
            progress = cycle / swing_share if swing else (cycle - swing_share) / self._duty
            out.append((swing, cycle, min(progress, self._last_progress)))
        return out


class Controller(_core.Controller):
    """Turns desired joint motion and the measured state into joint commands.

    ``command_mode`` says what compute(measured, desired) returns: "torque" (the joint
    torques, N m) or "position" (target positions, rad, or (positions, rates), or (positions,
    rates, feed-forward torques), run through each joint's servo at the physics rate).
    ``desired`` has q, qd, qdd and tau (the torque each joint is planned to carry, N m);
    ``measured`` is the sensed RobotState. summary() gives the controller's section of summary.json."""

    parameters: Mapping[str, object] = {}
    version = "0.1.0"
    command_mode = "torque"

    def __init__(self, **params):
        _core.Controller.__init__(self)
        _init(self, params)

    def prepare(self, robot) -> None:
        """Binds the controller to a robot (a gaitlab.Robot)."""

    def compute(self, measured, desired):
        raise NotImplementedError(f"{type(self).__name__} must define compute(measured, desired)")

    def summary(self) -> Mapping[str, object]:
        return {}


class Analyser(_core.Analyser):
    """Observes each step: records channels, raises events, gives a section of summary.json.

    ``channels(params, robot)`` (a classmethod) lists (name, unit) for the params and robot,
    so a config's filters are checked before the run; prepare(context, sink) declares exactly
    those, in order (``sink.declare_channel(name, unit)`` returns each id).
    observe(step, sink) sees a StepView (state, desired, command, step, phases, arrived, feet,
    centre_of_mass) and sets this step's values (``sink.set(id, value)``) or raises events
    (``sink.raise_event(time, type, subject, detail, values={name: (value, unit)})``);
    finish(sink) returns the summary section (a dict; nested dicts become dotted keys)."""

    parameters: Mapping[str, object] = {}
    version = "0.1.0"

    def __init__(self, **params):
        _core.Analyser.__init__(self)
        _init(self, params)

    @classmethod
    def channels(cls, params: Mapping[str, object], robot) -> List[Tuple[str, str]]:
        return []

    def prepare(self, context, sink) -> None:
        self.channel_ids = [sink.declare_channel(name, unit)
                            for name, unit in self.channels(self.params, context.robot)]

    def observe(self, step, sink) -> None:
        raise NotImplementedError(f"{type(self).__name__} must define observe(step, sink)")

    def finish(self, sink) -> Mapping[str, object]:
        return {}


_KINDS = ((Gait, "gait"), (Controller, "controller"), (Analyser, "analyser"))

# Classes and instances handed to gaitlab.run(plugins=...), by type, while that run lasts.
_given: Dict[str, object] = {}


def type_name(plugin) -> str:
    """The config's name of a plugin class or instance: python:MODULE.QUALNAME."""
    cls = plugin if isinstance(plugin, type) else type(plugin)
    # A class inside a class is MODULE:OUTER.INNER (the module's name has dots of its own).
    return f"{PYTHON_PREFIX}{cls.__module__}{':' if '.' in cls.__qualname__ else '.'}{cls.__qualname__}"


def kind_of(plugin) -> str:
    cls = plugin if isinstance(plugin, type) else type(plugin)
    for base, kind in _KINDS:
        if isinstance(cls, type) and issubclass(cls, base):
            return kind
    raise TypeError(f"{cls!r} is not a gaitlab.Gait, gaitlab.Controller or gaitlab.Analyser")


@contextlib.contextmanager
def given(plugins: Sequence[object]) -> Iterator[None]:
    """Makes `plugins` (classes or instances) what their types resolve to while it lasts."""
    before = dict(_given)
    try:
        for p in plugins:
            kind_of(p)
            _given[type_name(p)] = p
        yield
    finally:
        _given.clear()
        _given.update(before)


def _find_class(spec: str, folders: Sequence[str]):
    path = spec[len(PYTHON_PREFIX):]
    module_name, _, class_path = path.partition(":") if ":" in path else path.rpartition(".")
    if not module_name or not class_path:
        raise ValueError(f"'{spec}' must be python:MODULE.CLASS")
    for folder in folders:
        if folder not in sys.path:
            sys.path.append(folder)
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as e:
        if e.name != module_name and not module_name.startswith(f"{e.name}."):
            raise  # the module was found and itself imports what is missing
        searched = ", ".join(folders) if folders else "none"
        raise ValueError(f"no Python module '{module_name}' on Python's path or beside the "
                         f"config (folders: {searched})") from None
    found = module
    for part in class_path.split("."):
        if not hasattr(found, part):
            raise ValueError(f"module '{module_name}' ({getattr(module, '__file__', '?')}) has no "
                             f"'{class_path}'")
        found = getattr(found, part)
    return found


def _definition(spec: str, folders: Sequence[str]) -> dict:
    """What the core needs to define the plugin of a `python:` type (python_plugins.cpp)."""
    given_plugin = _given.get(spec)
    found = given_plugin if given_plugin is not None else _find_class(spec, folders)
    cls = found if isinstance(found, type) else type(found)
    kind = kind_of(cls)
    instance = None if isinstance(found, type) else found
    try:
        origin = inspect.getsourcefile(cls) or "<python>"
    except (TypeError, OSError):  # a built-in, or a class made where no file is (a notebook)
        origin = "<python>"
    parameters = []
    for name, p in _declared(cls).items():
        parameters.append({"name": name, "type": p.type, "default": p.yaml_default(),
                           "min": p.min, "max": p.max, "unit": p.unit, "doc": p.doc,
                           "choices": "|".join(p.choices)})
    doc = inspect.getdoc(cls) or ""

    def factory(params):
        return instance if instance is not None else cls(**params)

    return {
        "origin": origin,
        "kind": kind,
        "version": str(getattr(cls, "version", "0")),
        "summary": doc.splitlines()[0] if doc else cls.__qualname__,
        "parameters": parameters,
        "command_mode": cls.command_mode if kind == "controller" else None,
        "factory": factory,
        "channels": cls.channels if kind == "analyser" else None,
    }


def _raised_here(trace) -> bool:
    """True when a traceback ends in this module: a check of a plugin class, not its code."""
    while trace.tb_next is not None:
        trace = trace.tb_next
    return trace.tb_frame.f_code.co_filename == __file__


def _summary(section, prefix: str = "") -> List[Tuple[str, object]]:
    """A summary dict as (dotted key, bool/int/float/str) pairs (numpy scalars unwrapped)."""
    if section is None:
        return []
    if not isinstance(section, Mapping):
        raise TypeError(f"a summary is a dict, not {type(section).__name__}")
    pairs = []
    for key, value in section.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            pairs += _summary(value, f"{name}.")
            continue
        if hasattr(value, "item") and callable(value.item):  # a numpy scalar
            value = value.item()
        if not isinstance(value, (bool, int, float, str)):
            raise TypeError(f"summary value '{name}' is a {type(value).__name__}; give a number, "
                            "a bool or text")
        pairs.append((name, value))
    return pairs
