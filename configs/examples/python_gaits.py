"""Plugins written in Python, for configs/examples/python_ripple.yaml (docs/python.md).

A config names them as python:python_gaits.Ripple and python:python_gaits.BodyHeight: this
file is found beside the config.
"""

import gaitlab
import numpy as np


class Ripple(gaitlab.PeriodicGait):
    """The chapter's ripple: each side a wave of its legs, rear to front, the right side half a
    cycle behind. On the reference hexapod it walks as gait.ripple does, bit for bit."""

    parameters = {
        **gaitlab.PeriodicGait.parameters,
        "duty_factor": gaitlab.Param(2 / 3, min=0.05, max=0.999, doc="share of the cycle on the ground"),
        "step_height": gaitlab.Param(0.03, min=0.0, max=1.0, unit="m", doc="swing foot clearance"),
        "stride_length": gaitlab.Param(0.06, min=0.0, max=2.0, unit="m", doc="foot travel per cycle"),
    }

    def offsets(self, robot):
        mount = [robot.leg(i)["mount"] for i in range(robot.leg_count)]
        offsets = [0.0] * robot.leg_count
        for side, shift in ((1, 0), (-1, 1)):  # left (+y) first, right half a cycle behind
            legs = sorted((i for i in range(robot.leg_count) if side * mount[i][1] > 0),
                          key=lambda i: mount[i][0])  # rear to front
            n = len(legs)
            for k, i in enumerate(legs):
                offsets[i] = (2 * k + shift * n) % (2 * n) / (2 * n)
        return offsets

    def statically_stable(self):
        return True  # three legs or more a side, at most one a side in the air


class BodyHeight(gaitlab.Analyser):
    """The body's height over the ground under it, and how long it ran below a floor."""

    parameters = {"floor": gaitlab.Param(0.08, min=0.0, unit="m", doc="a body lower than this is low")}

    @classmethod
    def channels(cls, params, robot):
        return [("body_clearance", "m")]

    def prepare(self, context, sink):
        super().prepare(context, sink)
        self.terrain = context.terrain
        self.clearance = []

    def observe(self, step, sink):
        x, y, z = step.state.body_position
        clearance = z - self.terrain.height(x, y)
        sink.set(self.channel_ids[0], clearance)
        self.clearance.append(clearance)

    def finish(self, sink):
        c = np.asarray(self.clearance)
        return {"mean_clearance": float(c.mean()) if c.size else 0.0,
                "low_share": float((c < self.params["floor"]).mean()) if c.size else 0.0}
