"""gaitlab.Simulation: a run stepped from Python, its state read and its joints commanded
between steps, written as gaitlab.run writes it when closed."""

from __future__ import annotations

import os
from typing import Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from .results import Run, load_run

__all__ = ["Simulation"]


class Simulation:
    """A run of a pipeline config, stepped by its caller::

        with gaitlab.Simulation("configs/default.yaml", out="runs/stepped") as sim:
            while sim.step(10):
                s = sim.state                     # numpy arrays: the body, joints, feet
                if s["time"] > 1.0:
                    sim.command(target_position=s["q"])   # hold the posture from here on
        run = sim.run                             # the run folder, loaded

    Built, its folder claimed and its config written as :func:`gaitlab.run` does; each
    :meth:`step` takes physics steps of the config's engine (or kinematic steps, without one)
    with the GIL released. Stepped to its end with no command of its own, it is the one-shot
    run of the same config, bit for bit. One run at a time in a process: while a Simulation
    is open, another Simulation or a gaitlab.run raises RuntimeError. `plugins` are Python
    plugins put in the config's slots as :func:`gaitlab.run` puts them.
    """

    def __init__(
        self,
        config,
        set: Optional[Mapping[str, object]] = None,
        out: Union[str, os.PathLike, None] = None,
        plugin_paths: Sequence[str] = (),
        base_dir: Union[str, os.PathLike, None] = None,
        plugins: Sequence[object] = (),
    ):
        from . import _plugin_slots, load_config
        from .plugins import given

        # Python plugins in their slots, as gaitlab.run puts them.
        set = {**(set or {}), **_plugin_slots(config, set, base_dir, plugins)}
        with given(plugins):
            loaded = load_config(config, set, plugin_paths, base_dir)
        self._session = _core.Session(loaded, os.fspath(out) if out else "")
        self._folder = self._session.folder
        self._run: Optional[Run] = None

    def step(self, steps: int = 1) -> bool:
        """Takes up to `steps` more steps; whether the run goes on (False once it ended: its
        duration, an arrival that stops it, a fall, a divergence, a plugin's failure). Ctrl-C
        while it steps stops the run, writes it (``interrupted``) and raises
        KeyboardInterrupt with the loaded run as its ``run``."""
        from . import _stop_on_termination

        if steps < 0:
            raise ValueError(f"steps must be 0 or more, not {steps}")
        with _stop_on_termination():
            running, raised = self._session.advance(steps)
        if raised is not None:
            raised.run = self.close()
            raise raised
        return running

    @property
    def running(self) -> bool:
        """Whether the run goes on (it has not ended, and is not closed)."""
        return self._session.running

    @property
    def steps_taken(self) -> int:
        """Steps taken so far (the next step's index)."""
        return self._session.steps_taken

    @property
    def folder(self) -> str:
        """The run folder being written."""
        return self._folder

    @property
    def state(self) -> Dict[str, np.ndarray]:
        """What the last step sensed, as numpy arrays: ``time`` (s; the physics is a step
        ahead of it), ``body_position`` (m, world), ``body_orientation`` (w, x, y, z: body to
        world), ``body_linear_velocity``, ``body_angular_velocity``, ``q``, ``qd`` and
        ``torque`` (joint order, as Robot.standing_q), ``foot_contact`` (bool per leg) and
        ``foot_point``, ``foot_normal_force``, ``foot_friction_force`` (legs x 3, world)."""
        return self._session.state

    def command(
        self,
        target_position: Optional[Sequence[float]] = None,
        target_velocity: Optional[Sequence[float]] = None,
        torque: Optional[Sequence[float]] = None,
    ) -> None:
        """From the next control step on, these joint commands instead of the controller's
        (a command computed from :attr:`state` acts one step after the state it saw): servo
        targets (rad, and rad/s, default 0) or torques (N m), one per joint. Kept until
        :meth:`release`. ValueError for the wrong sizes, a NaN, or a kinematic run."""
        if torque is not None:
            if target_position is not None or target_velocity is not None:
                raise ValueError("give servo targets or torques, not both")
            self._session.set_command("torque", np.asarray(torque, dtype=float), None)
        elif target_position is not None:
            rates = None if target_velocity is None else np.asarray(target_velocity, dtype=float)
            self._session.set_command("servo", np.asarray(target_position, dtype=float), rates)
        else:
            raise ValueError("give target_position (and target_velocity) or torque")

    def release(self) -> None:
        """The controller's commands again, from the next control step."""
        self._session.set_command("none", None, None)

    def close(self) -> Run:
        """Ends the run where it is (one that had not ended is ``interrupted``, "stopped by
        its caller"), writes its folder as gaitlab.run does and returns it loaded. Again: the
        same run."""
        if self._run is None:
            folder, _completed, _error = self._session.close()
            self._run = load_run(folder)
        return self._run

    @property
    def run(self) -> Run:
        """The written run (after :meth:`close`)."""
        if self._run is None:
            raise RuntimeError("the simulation is still open: close() writes the run")
        return self._run

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        where = "closed" if self._run is not None else f"{self.steps_taken} steps taken"
        return f"<gaitlab.Simulation {os.path.basename(self._folder)}: {where}>"
