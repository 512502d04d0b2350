"""What a plugin written in Python costs per call, against the same run on C++ plugins.

    PYTHONPATH=build/release/python /usr/bin/python3 benchmarks/python_plugins_bench.py [SECONDS]

Runs configs/examples/python_ripple.yaml's walk (SECONDS simulated, default 10) in this
process three ways, the best of three rounds each: all C++ (gait.ripple, no Python
analyser), the Python ripple (python_gaits.Ripple, bit for bit the same walk), and the Python
ripple with a Python analyser (python_gaits.BodyHeight). The extra wall time over the C++
run, divided by the calls the Python plugin took (counted), is its cost per call; the time
its own Python code takes (its methods called from Python, without the run) is split from
what the bridge adds (the GIL, the copies of the state, the conversions).
"""

import sys
import tempfile
import time
from pathlib import Path

import gaitlab

SOURCE = Path(__file__).resolve().parents[1]
EXAMPLE = SOURCE / "configs/examples/python_ripple.yaml"
sys.path.insert(0, str(EXAMPLE.parent))
import python_gaits  # noqa: E402


class CountedRipple(python_gaits.Ripple):
    calls = 0

    def phases(self, t, measured):
        CountedRipple.calls += 1
        return super().phases(t, measured)


class CountedHeight(python_gaits.BodyHeight):
    calls = 0

    def observe(self, step, sink):
        CountedHeight.calls += 1
        super().observe(step, sink)


def loop_seconds(run) -> float:
    return run.summary["run"]["wall_time"]


def main() -> None:
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
    gaitlab.set_log_level("warn")
    config = gaitlab._core.load_yaml_file(str(EXAMPLE))
    cpp_analysers = [a for a in config["analysers"] if not a["type"].startswith("python:")]
    base = {"task.duration": seconds, "analysers": cpp_analysers}
    variants = {
        "C++ gait.ripple": ({**base, "gait.type": "gait.ripple"}, []),
        "Python ripple": (base, [CountedRipple]),
        "Python ripple + analyser": (base, [CountedRipple, CountedHeight]),
    }
    best = {name: float("inf") for name in variants}
    calls = {}
    with tempfile.TemporaryDirectory() as folder:
        for round_ in range(3):
            for name, (overrides, plugins) in variants.items():
                CountedRipple.calls = CountedHeight.calls = 0
                run = gaitlab.run(EXAMPLE, set=overrides, plugins=plugins,
                                  out=Path(folder) / f"{round_}_{len(calls)}_{name.replace(' ', '_')}")
                calls[name] = (CountedRipple.calls, CountedHeight.calls)
                best[name] = min(best[name], loop_seconds(run))

    # The Python code alone: the same calls made from Python, no run around them.
    robot = gaitlab.Robot.load(SOURCE / "configs/robots/hexapod.yaml")
    gait = python_gaits.Ripple()
    gait.prepare(robot)
    n = 20000
    start = time.perf_counter()
    for k in range(n):
        gait.phases(k * 0.001, None)
    python_phases = (time.perf_counter() - start) / n

    baseline = best["C++ gait.ripple"]
    print(f"the walk, {seconds:g} s simulated, best of 3 (run wall time):")
    for name, wall in best.items():
        print(f"  {name:26s} {wall * 1e3:8.1f} ms  {wall / baseline:5.3f} x C++")
    gait_calls, _ = calls["Python ripple"]
    per_gait_call = (best["Python ripple"] - baseline) / gait_calls
    print(f"Python gait: {gait_calls} calls of phases(), {per_gait_call * 1e6:.1f} us a call "
          f"over gait.ripple's; its own Python code {python_phases * 1e6:.1f} us, the bridge "
          f"{(per_gait_call - python_phases) * 1e6:.1f} us")
    _, observe_calls = calls["Python ripple + analyser"]
    per_observe = (best["Python ripple + analyser"] - best["Python ripple"]) / observe_calls
    print(f"Python analyser: {observe_calls} calls of observe(), {per_observe * 1e6:.1f} us a call")


if __name__ == "__main__":
    main()
