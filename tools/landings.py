#!/usr/bin/env python3
"""How a run's feet land: for every touchdown after the first second, how long before its
planned swing ended the foot's normal force passed the touchdown force, the largest normal
force in the 50 ms after, over the robot's weight, and whether a foot the plan keeps down
through the 0.1 s around the landing carried less than 1 N in the 0.1 s after (the landing
lifted the body off it).

    tools/landings.py RUN_DIR [--touchdown-force 3]

Reads RUN_DIR/timeseries.csv (record it at 1 kHz, `--set output.record_rate=1000`, for
millisecond timings). The weight is the mean of the feet's summed normal force after 1 s.
"""
import argparse
import csv
import statistics
import sys

SETTLE = 1.0  # s: landings before this are the start's
PEAK_WINDOW = 0.05  # s after a touchdown in which its peak force is read
UNLOAD_WINDOW = 0.1  # s around a touchdown in which another foot's load is read
UNLOADED = 1.0  # N: a foot carrying less is off the ground


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--touchdown-force", type=float, default=3.0)
    args = parser.parse_args()
    try:
        with open(f"{args.run}/timeseries.csv", newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"landings: {e}", file=sys.stderr)
        return 1
    if len(rows) < 2:
        print(f"landings: {args.run}/timeseries.csv: fewer than two samples", file=sys.stderr)
        return 1
    t = [float(r["time[s]"]) for r in rows]
    dt = t[1] - t[0]
    # A foot is whatever has both channels, named by its link (FL_foot, l0_knee_link, ...).
    named = [k.removesuffix("_normal_force[N]") for k in rows[0] if k.endswith("_normal_force[N]")]
    feet = sorted(f for f in named if f"{f}_swing[bool]" in rows[0])
    force = {f: [float(r[f"{f}_normal_force[N]"]) for r in rows] for f in feet}
    swing = {f: [float(r[f"{f}_swing[bool]"]) != 0 for r in rows] for f in feet}
    settled = [k for k in range(len(rows)) if t[k] > SETTLE]
    if not settled:
        print(f"landings: {args.run}: the run is shorter than {SETTLE} s", file=sys.stderr)
        return 1
    weight = statistics.mean(sum(force[f][k] for f in feet) for k in settled)
    peak_n, around_n = int(PEAK_WINDOW / dt), int(UNLOAD_WINDOW / dt)
    early, peaks, unloading = [], [], 0
    for f in feet:
        for k in settled:
            if not (swing[f][k - 1] and not swing[f][k]):
                continue
            first = k  # the first sample of the contact that lasts to the swing's end
            while first > 0 and swing[f][first - 1] and force[f][first - 1] > args.touchdown_force:
                first -= 1
            early.append((k - first) * dt)
            peaks.append(max(force[f][first:first + peak_n]) / weight)
            down = [g for g in feet
                    if g != f and not any(swing[g][max(0, first - around_n):first + around_n])]
            unloading += any(min(force[g][first:first + around_n]) < UNLOADED for g in down)
    if not early:
        print(f"landings: {args.run}: no touchdown after {SETTLE} s")
        return 0
    print(f"weight {weight:.1f} N, {len(early)} touchdowns; before the swing's end: median "
          f"{1000 * statistics.median(early):.0f} ms, most {1000 * max(early):.0f} ms; peak over "
          f"the weight: median {statistics.median(peaks):.2f}, most {max(peaks):.2f}; another "
          f"foot down unloaded after {unloading} of {len(early)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
