"""gaitlab from Python: run pipelines, read runs and studies into pandas, call the robot model.

    import gaitlab
    run = gaitlab.run("configs/default.yaml", set={"gait.type": "gait.wave"})
    run.timeseries["body_x"].plot()
    study = gaitlab.study("configs/studies/quick.yaml", jobs=2)   # or load_study(folder)
    robot = gaitlab.Robot.load("configs/robots/hexapod.yaml")
    robot.jacobian("L1", robot.leg("L1")["stance"])

The C++ core does the work (gaitlab._core); this package adds the pandas side.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import tempfile
import threading
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Union

from . import _core
from . import plugins as _plugins
from ._errors import ConfigError, Diagnostic
from .plugins import Analyser, Controller, Gait, LegPhase, Param, PeriodicGait, StepShape
from .results import Run, _run_command, load_run, load_study
from .robot import Robot
from .simulation import Simulation

__version__ = _core.__version__
__all__ = [
    "Analyser",
    "ConfigError",
    "Controller",
    "Diagnostic",
    "Gait",
    "LegPhase",
    "Param",
    "PeriodicGait",
    "Robot",
    "StepShape",
    "Run",
    "Simulation",
    "load_config",
    "load_run",
    "load_study",
    "plugins",
    "run",
    "set_log_level",
    "study",
]

ConfigSource = Union[str, os.PathLike, Mapping]


def _overrides(set: Optional[Mapping[str, object]]) -> List[str]:
    """{"gait.type": "gait.wave", "task.waypoints": [[0, 0], [1, 0]]} -> --set arguments; a
    value that is not a string is written as JSON, which is YAML."""
    if not set:
        return []
    return [f"{key}={value if isinstance(value, str) else json.dumps(value)}" for key, value in set.items()]


def load_config(
    config: ConfigSource,
    set: Optional[Mapping[str, object]] = None,
    plugin_paths: Sequence[str] = (),
    base_dir: Union[str, os.PathLike, None] = None,
) -> _core.Config:
    """Loads and validates a pipeline config: a file, or a dict of the same shape (its
    relative paths taken from `base_dir`, default the current folder). `set` overrides keys
    as ``--set`` does. Raises ConfigError listing every error."""
    sets = _overrides(set)
    if isinstance(config, Mapping):
        # JSON is YAML: the dict goes to the core as text, and a message's line:column is a
        # place in json.dumps(config, indent=2).
        text = json.dumps(config, indent=2)
        return _core.load_config_text(
            text, "<dict>", str(Path(base_dir or os.getcwd()).resolve()), sets, list(plugin_paths)
        )
    return _core.load_config(os.fspath(config), sets, list(plugin_paths))


def run(
    config: ConfigSource,
    set: Optional[Mapping[str, object]] = None,
    out: Union[str, os.PathLike, None] = None,
    progress: Optional[Callable[[float, float, float], None]] = None,
    plugin_paths: Sequence[str] = (),
    base_dir: Union[str, os.PathLike, None] = None,
    plugins: Sequence[object] = (),
) -> Run:
    """Runs a pipeline in this process and returns the loaded run.

    `config` is a config file or a dict (see load_config); `out` the run folder (default: a
    new one under the config's output.folder); `progress(sim_time, duration, wall_time)` is
    called every 500 steps. The GIL is released while the run steps. Ctrl-C (or an exception
    `progress` raises) stops the run at its next step, writes its record (status
    ``interrupted``) and then raises KeyboardInterrupt (or that exception) with the loaded run
    as its ``run`` attribute. SIGTERM and SIGHUP, where Python would let them end the process
    (their handler is the default), do the same and raise SystemExit(128 + the signal), so the
    process exits 143 or 129 as ``gaitlab run`` does. Every other ending is returned:
    ``run.status`` says which (arrived, completed, fell, left_terrain, sank, diverged,
    plugin_failed). Writes the same
    files as ``gaitlab run --no-plots --no-replay``.

    `plugins` are Python plugins (gaitlab.Gait, Controller or Analyser subclasses, or
    instances of them): a gait or controller takes the config's gait or controller slot, an
    analyser is added to its analysers. A class is made with its parameters' defaults; an
    instance is used as it is (give it its parameters when you make it). A config may name
    them too, as ``python:MODULE.CLASS``.
    """
    set = {**(set or {}), **_plugin_slots(config, set, base_dir, plugins)}
    with _plugins.given(plugins):
        loaded = load_config(config, set, plugin_paths, base_dir)
        with _stop_on_termination():
            folder, _completed, _error, raised = _core.run(
                loaded, os.fspath(out) if out else "", progress)
    result = load_run(folder)
    if raised is not None:
        raised.run = result
        raise raised
    return result


def _plugin_slots(config: ConfigSource, set: Optional[Mapping[str, object]],
                  base_dir, plugins: Sequence[object]) -> Dict[str, object]:
    """The overrides that put `plugins` in their slots: the gait and the controller replaced
    (with no params: a class takes its defaults, an instance is as made), each analyser
    appended to the config's analysers (an index one past the end appends)."""
    if not plugins:
        return {}
    overrides: Dict[str, object] = {}
    if set and "analysers" in set:
        analysers = set["analysers"]
    elif isinstance(config, Mapping):
        analysers = config.get("analysers")
    else:
        analysers = _core.load_yaml_file(os.fspath(config)).get("analysers")
    added = []
    for plugin in plugins:
        kind = _plugins.kind_of(plugin)
        if kind == "analyser":
            added.append({"type": _plugins.type_name(plugin)})
        else:
            overrides[kind] = {"type": _plugins.type_name(plugin)}
    if added and not isinstance(analysers, list):
        overrides["analysers"] = added
    elif added:
        for k, entry in enumerate(added):
            overrides[f"analysers.{len(analysers) + k}"] = entry
    return overrides


@contextlib.contextmanager
def _stop_on_termination():
    """SIGTERM and SIGHUP raise SystemExit(128 + signal) while a run steps, where their handler
    is the default (which would end the process and lose the run): the run checks Python's
    signals every 500 steps, stops and writes its record. Only the main thread can hold
    handlers; a user's own handler, or an ignored signal, is left as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum, _frame):
        raise SystemExit(128 + signum)

    before = {}
    for signum in (signal.SIGTERM, signal.SIGHUP):
        if signal.getsignal(signum) == signal.SIG_DFL:
            before[signum] = signal.signal(signum, stop)
    try:
        yield
    finally:
        for signum, handler in before.items():
            signal.signal(signum, handler)


def plugins(plugin_paths: Sequence[str] = ()) -> List[Dict[str, object]]:
    """Every plugin the loader finds, as dicts: type, kind, version, summary, file and
    parameters (each parameter's name, type, default typed as its type, or None where the
    config must give it; min, max, unit, doc and choices, a list)."""
    return _core.plugins(list(plugin_paths))


def set_log_level(level: str) -> None:
    """What the core logs to stderr while it loads and runs: trace, debug, info (the default),
    warn, error or off (``gaitlab --log-level``)."""
    _core.set_log_level(level)


def study(
    study: ConfigSource,
    jobs: Optional[int] = None,
    out: Union[str, os.PathLike, None] = None,
    set: Optional[Mapping[str, object]] = None,
    plots: bool = False,
    base_dir: Union[str, os.PathLike, None] = None,
):
    """Runs a study (a study file, or a dict of the same shape) on this machine, `jobs` runs
    at a time (default one per core), and returns its table as :func:`load_study` does.

    Every run's config is checked first, in this process: a bad study raises ConfigError
    before anything runs. The runs are processes of the gaitlab command line, as ``gaitlab
    study`` makes them, their progress on stderr; `out` is the study folder (default: a new
    one under the study's output.folder), `set` overrides keys of every run, `plots` draws
    the runs' and the study's figures. Ctrl-C stops it as on the command line and raises
    KeyboardInterrupt (SIGTERM, SIGHUP: SystemExit(128 + signal)), with the table as its
    ``study`` where `out` was given. A dict is written for the run as JSON (which is YAML) to a hidden file in
    `base_dir` (default the current folder), its relative paths taken from there, and removed
    after; its messages name that file, at a line and column of json.dumps(study, indent=2)."""
    sets = _overrides(set)
    written = None
    if isinstance(study, Mapping):
        folder = Path(base_dir or os.getcwd()).resolve()
        handle = tempfile.NamedTemporaryFile("w", suffix=".study.yaml", prefix=".gaitlab-",
                                             dir=folder, delete=False)
        with handle:
            json.dump(study, handle, indent=2)
        written = Path(handle.name)
        path = str(written)
    else:
        path = os.fspath(study)
    try:
        _core.validate_study(path, sets)
        arguments = ["study", path]
        for s in sets:
            arguments += ["--set", s]
        if out is not None:
            arguments += ["--out", os.fspath(out)]
        if jobs is not None:
            arguments += ["-j", str(jobs)]
        if not plots:
            arguments.append("--no-plots")
        # Exit 1: some runs did not complete, the table says how; 128 + a signal: stopped by
        # Ctrl-C (or SIGTERM, SIGHUP), its table written.
        stopped = {128 + signal.SIGINT, 128 + signal.SIGTERM, 128 + signal.SIGHUP}
        output, code = _run_command(*arguments, ok=(0, 1, *stopped), show_progress=True)
    finally:
        if written is not None:
            written.unlink(missing_ok=True)
    if code in stopped:
        raised = KeyboardInterrupt() if code == 128 + signal.SIGINT else SystemExit(code)
        if out is not None and (Path(out) / "study.csv").is_file():
            raised.study = load_study(out)
        raise raised
    return load_study(output.strip().splitlines()[-1])
