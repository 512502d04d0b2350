#!/usr/bin/env python3
"""Walks the robot zoo (tools/make_zoo_robots.py): every robot, with nothing but the URDF
(and `forward: +y` for those that walk along their own y), asked to walk 1 m (--distance) in
a straight line on flat and on rough ground in each engine, with derived stance, gains and
stride.

    tools/zoo_walk.py [--count N] [--seed S] [--engines ode,mujoco] [--terrains flat,rough]
                      [--distance M] [--gaitlab build/release/bin/gaitlab] [--require-all]
                      [--out DIR]

With --stand, no gait: each robot stands 3 s and must end as `completed`.

Prints a line per run (robot, engine, terrain, how it ended (summary.json's run.status), the
simulated time, the distance travelled and the largest lateral deviation) and the share that
walked: ended as `arrived`. A summary that contradicts itself (tools/summary_checks.py) counts
as a run that did not. With
--require-all it exits 1 when any run did not (tools/test runs it so, on 20 robots); without,
it is the zoo bench (`tools/zoo_walk.py --count 100`). Gaits: trot on four legs (or
--quadruped-gait), ripple on six, wave on eight, each on its defaults.
"""
import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from make_zoo_robots import offset_share, speed_range
from summary_checks import contradictions

ROOT = Path(__file__).resolve().parent.parent
GAITS = {4: "gait.trot", 6: "gait.ripple", 8: "gait.wave"}
TERRAINS = {
    "flat": "{type: terrain.flat, params: {friction: 0.8}}",
    # 2 cm bumps and pits, features of 25 cm: the chapter's rough ground, lower.
    "rough": "{type: terrain.rough, params: {size: 8, resolution: 0.02, amplitude: 0.02, "
             "feature_size: 0.25, coverage: 0.6, friction: 0.8}}",
}


def read_zoo(folder):
    """zoo.yaml's lines, each a flow map of plain scalars."""
    robots = []
    for line in (folder / "zoo.yaml").read_text().splitlines():
        if not line.startswith("- {"):
            continue
        facts = {}
        for item in line[3:-1].split(", "):
            key, value = item.split(": ", 1)
            facts[key] = value
        robots.append(facts)
    return robots


def run_one(gaitlab, folder, robot, engine, terrain, duration, stand, sets=(), distance=1.0):
    name = robot["file"][:-len(".urdf")]
    out = folder / "runs" / f"{name}_{engine}_{terrain}"
    config = folder / f"{name}_{engine}_{terrain}.yaml"
    gait = "" if stand else f"gait: {{type: {GAITS[int(robot['legs'])]}}}\n"
    config.write_text(
        f"robot: {robot['file']}\n"
        f"terrain: {TERRAINS[terrain]}\n"
        f"physics: {{type: physics.{engine}}}\n"
        f"{gait}"
        "controller: {type: controller.joint_servo}\n"
        "analysers: [{type: analyser.trajectory}]\n"
        f"task: {{waypoints: [[0, 0], [{distance}, 0]], duration: {duration}, seed: 1, "
        "stop_on_arrival: true}\n"
        "output: {record_rate: 20}\n")
    overrides = [arg for s in sets for arg in ("--set", s)]
    # A run never writes into a folder that holds another's: with --out reused, the last
    # time's folder would make this run refuse to start, and its summary be read as this one's.
    shutil.rmtree(out, ignore_errors=True)
    proc = subprocess.run([str(gaitlab), "run", str(config), "--out", str(out), "--no-plots",
                           "--no-replay", *overrides], capture_output=True, text=True)
    summary_file = out / "summary.json"
    if not summary_file.exists():
        why = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return {"robot": name, "engine": engine, "terrain": terrain, "walked": False,
                "ending": f"failed ({why})"}
    summary = json.loads(summary_file.read_text())
    problems = contradictions(summary)
    if problems:
        return {"robot": name, "engine": engine, "terrain": terrain, "walked": False,
                "ending": f"contradicts itself ({'; '.join(problems)})"}
    run = summary.get("run", {})
    trajectory = summary.get("analyser.trajectory", {})
    status = run.get("status", "?")
    done = status in ("completed", "arrived") if stand else status == "arrived"
    return {"robot": name, "engine": engine, "terrain": terrain, "walked": done,
            "ending": status, "time": run.get("sim_time"),
            "distance": trajectory.get("distance_travelled"),
            "lateral": trajectory.get("max_lateral_deviation")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engines", default="ode,mujoco")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="an override for every run (gaitlab run --set), e.g. "
                             "physics.params.servo=implicit with --engines ode")
    parser.add_argument("--terrains", default="flat,rough")
    parser.add_argument("--gaitlab", type=Path, default=ROOT / "build/release/bin/gaitlab")
    parser.add_argument("--duration", type=float)
    parser.add_argument("--distance", type=float, default=1.0,
                        help="how far each robot walks, m (default 1)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--require-all", action="store_true")
    parser.add_argument("--quadruped-gait", default="gait.trot",
                        help="the gait of the four-legged robots (gait.trot, or gait.wave: the crawl)")
    parser.add_argument("--stand", action="store_true",
                        help="no gait: each robot stands for --duration (default 3 s) and must "
                             "end as completed (not fallen, sunk or diverged)")
    parser.add_argument("--com-offset", type=offset_share, default=0.0,
                        help="tools/make_zoo_robots.py --com-offset: the trunks' centres of mass "
                             "up to this share of their length off their middle")
    parser.add_argument("--joint-speeds", default="1.5,4", type=speed_range,
                        help="tools/make_zoo_robots.py --joint-speeds: LO,HI in units of "
                             "sqrt(g / l)")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    GAITS[4] = args.quadruped_gait
    if args.duration is None:
        args.duration = 3.0 if args.stand else 40.0
    with tempfile.TemporaryDirectory(prefix="gaitlab_zoo_") as temp:
        folder = args.out or Path(temp)
        subprocess.run([sys.executable, str(ROOT / "tools/make_zoo_robots.py"), "--out",
                        str(folder), "--seed", str(args.seed), "--count", str(args.count),
                        "--com-offset", str(args.com_offset), "--joint-speeds",
                        ",".join(str(v) for v in args.joint_speeds)],
                       check=True)
        robots = read_zoo(folder)
        jobs = [(r, e, t) for r in robots for e in args.engines.split(",")
                for t in args.terrains.split(",")]
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            results = list(pool.map(
                lambda j: run_one(args.gaitlab, folder, *j, args.duration, args.stand, args.set,
                                  args.distance), jobs))
        facts = {r["file"][:-len(".urdf")]: r for r in robots}
        for r in results:
            f = facts[r["robot"]]
            time = f"{r['time']:.1f} s" if isinstance(r.get("time"), (int, float)) else "-"
            dist = f"{r['distance']:.2f} m" if isinstance(r.get("distance"), (int, float)) else "-"
            lateral = f"{r['lateral']:.2f} m" if isinstance(r.get("lateral"), (int, float)) else "-"
            print(f"{r['robot']:<12} {f['legs']} legs {float(f['mass']):6.2f} kg "
                  f"{float(f['leg_length']):.3f} m {f['layout']:<8} {r['engine']:<7} "
                  f"{r['terrain']:<6} {r['ending']:<12} {time:>8} {dist:>8} {lateral:>7}")
        walked = sum(r["walked"] for r in results)
        what = f"stood {args.duration:g} s" if args.stand else f"walked {args.distance:g} m"
        print(f"zoo (seed {args.seed}, {len(robots)} robots): {walked} of {len(results)} runs "
              f"{what} ({100 * walked / max(1, len(results)):.0f} %)")
    if args.require_all and walked < len(results):
        sys.exit(1)


if __name__ == "__main__":
    main()
