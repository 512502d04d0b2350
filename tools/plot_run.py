#!/usr/bin/env python3
"""Plots one gaitlab run folder: the chapter's figures for that run, into RUN/plots/*.png.

  tools/plot_run.py RUN_FOLDER

Reads timeseries.csv (header cells name[unit]), events.csv and summary.json; draws what the
recorded channels allow (a figure whose channels are missing is skipped), for any robot: its
legs and joints are read from the channel names (legs_and_joints):
  joints.png        desired vs actual joint angles (Fig. 8A-C)
  torques.png       sensed vs model vs reaction torques (Fig. 8D, 12A, 16A)
  foot_forces.png   normal vs friction force per foot, slip events marked (Fig. 12B, 16B)
  attitude.png      roll, pitch, yaw and their rates (Fig. 16C-D)
  trajectory.png    centre-of-gravity track and speed profile (Fig. 14-15)
  gait.png          the gait diagram: each leg's swings over time
  power.png         mechanical power per leg; the robot's mechanical and electrical power
Every file is written unnamed and named when complete (plotkit.py): a killed run leaves no
half file.
`gaitlab run` calls this after a run unless given --no-plots.
"""
import csv
import json
import os
import sys

from plotkit import read_timeseries, save  # first: it selects matplotlib's headless backend

import matplotlib.pyplot as plt  # noqa: E402



def legs_and_joints(d):
    """The robot's legs, from their `LEG_swing` channels, and each leg's joints, from the
    `JOINT_q_desired` channels that follow it, in the time series' order: the figures are
    drawn for any robot, and no robot's names are written here."""
    legs, joints = [], {}
    for name in d:
        if name.endswith("_swing"):
            legs.append(name[: -len("_swing")])
            joints[legs[-1]] = []
        elif name.endswith("_q_desired") and legs:
            joints[legs[-1]].append(name[: -len("_q_desired")])
    return legs, joints


def load(folder):
    data = read_timeseries(folder)
    if data is None:
        sys.exit("%s: no timeseries.csv" % folder)
    events = []
    path = os.path.join(folder, "events.csv")
    if os.path.exists(path):
        with open(path, newline="") as f:
            events = list(csv.DictReader(f))
    summary = {}
    path = os.path.join(folder, "summary.json")
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    return data, events, summary


def title(summary, what):
    run = summary.get("run", {})
    return "%s: %s, %s, %s" % (what, run.get("gait", "?"), run.get("controller", "?"), run.get("backend", "?"))


def joint_grid(d, s, folder, name, what, unit, curves):
    """One panel per joint (legs down, joints across); curves: (channel suffix, label, style)."""
    legs, joints = legs_and_joints(d)
    columns = max(len(j) for j in joints.values())
    fig, axes = plt.subplots(len(legs), columns, figsize=(4.3 * columns, 2 * len(legs)),
                             sharex=True, squeeze=False)
    for i, leg in enumerate(legs):
        for j in range(columns):
            ax = axes[i][j]
            if j >= len(joints[leg]):
                ax.set_visible(False)
                continue
            n = joints[leg][j]
            for suffix, label, style in curves:
                if n + suffix in d:
                    ax.plot(d["time"], d[n + suffix], label=label, lw=1, ls=style)
            ax.set_ylabel("%s [%s]" % (n, unit), fontsize=7)
    axes[0][0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title(s, what))
    fig.tight_layout()
    return save(fig, folder, name)


def has_joint_channel(d, suffix):
    legs, joints = legs_and_joints(d)
    return bool(legs) and any(j + suffix in d for js in joints.values() for j in js)


def joints(d, s, folder):
    if not has_joint_channel(d, "_q"):
        return None
    return joint_grid(d, s, folder, "joints.png", "joint motion, desired vs actual", "rad",
                      [("_q_desired", "desired", "-"), ("_q", "actual", "--")])


def torques(d, s, folder):
    if not has_joint_channel(d, "_torque"):
        return None
    return joint_grid(d, s, folder, "torques.png", "joint torques, sensed vs model", "N m",
                      [("_torque", "sensed", "-"), ("_model_torque", "model", "--"),
                       ("_reaction_torque", "reaction", ":"),
                       ("_torque_filtered", "sensed, filtered", "-")])


def foot_forces(d, events, s, folder):
    legs, _ = legs_and_joints(d)
    if not legs or legs[0] + "_normal_force" not in d:
        return None
    fig, axes = plt.subplots(len(legs), 1, figsize=(12, 2 * len(legs)), sharex=True,
                             squeeze=False)
    axes = [row[0] for row in axes]
    for i, leg in enumerate(legs):
        ax = axes[i]
        ax.plot(d["time"], d[leg + "_normal_force"], label="normal", lw=1)
        ax.plot(d["time"], d[leg + "_friction_force"], label="friction", lw=1)
        for e in events:
            if e.get("type") == "slip" and e.get("subject") == leg:
                ax.axvline(float(e["time[s]"]), color="red", lw=0.8, alpha=0.6)
        ax.set_ylabel(leg + " [N]")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s] (red: end of a slip)")
    fig.suptitle(title(s, "foot forces"))
    fig.tight_layout()
    return save(fig, folder, "foot_forces.png")


def attitude(d, s, folder):
    if "roll" not in d:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    for n in ["roll", "pitch", "yaw"]:
        axes[0].plot(d["time"], d[n], label=n, lw=1)
    for n in ["roll_rate", "pitch_rate", "yaw_rate"]:
        axes[1].plot(d["time"], d[n], label=n, lw=1)
    axes[0].set_ylabel("[rad]")
    axes[1].set_ylabel("[rad/s]")
    axes[1].set_xlabel("time [s]")
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    fig.suptitle(title(s, "body attitude and rates"))
    fig.tight_layout()
    return save(fig, folder, "attitude.png")


def trajectory(d, s, folder):
    x, y = ("cog_x", "cog_y") if "cog_x" in d else ("body_x", "body_y")
    fig, axes = plt.subplots(2, 1, figsize=(11, 7))
    axes[0].plot(d[x], d[y], lw=1)
    axes[0].set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    axes[0].set_title("centre-of-gravity track" if x == "cog_x" else "body track")
    # A metre is a metre both ways: a square path is drawn square.
    axes[0].set_aspect("equal", adjustable="datalim")
    if "cog_speed" in d:
        axes[1].plot(d["time"], d["cog_speed"], lw=1)
        axes[1].set_ylabel("speed [m/s]")
    axes[1].set_xlabel("time [s]")
    fig.suptitle(title(s, "trajectory"))
    fig.tight_layout()
    return save(fig, folder, "trajectory.png")


def gait(d, s, folder):
    legs, _ = legs_and_joints(d)
    if not legs:
        return None
    fig, ax = plt.subplots(figsize=(12, 1.2 + 0.4 * len(legs)))
    t = d["time"]
    for i, leg in enumerate(legs):
        sw = d[leg + "_swing"]
        start = None
        for k in range(len(t)):
            if sw[k] > 0.5 and start is None:
                start = t[k]
            if (sw[k] <= 0.5 or k == len(t) - 1) and start is not None:
                ax.broken_barh([(start, t[k] - start)], (i - 0.4, 0.8), color="black")
                start = None
    ax.set_yticks(range(len(legs)))
    ax.set_yticklabels(legs)
    ax.set_xlabel("time [s] (black: in the air)")
    ax.set_title(title(s, "gait diagram"))
    fig.tight_layout()
    return save(fig, folder, "gait.png")


def power(d, s, folder):
    if "total_power" not in d:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(12, 7), sharex=True)
    for leg in legs_and_joints(d)[0]:
        if leg + "_power" in d:
            axes[0].plot(d["time"], d[leg + "_power"], label=leg, lw=0.8)
    axes[0].set_ylabel("leg power τq̇ [W]")
    axes[0].legend(fontsize=8, ncol=6)
    axes[1].plot(d["time"], d["total_power"], label="mechanical", lw=0.8)
    if "total_electrical_power" in d:
        axes[1].plot(d["time"], d["total_electrical_power"], label="electrical", lw=0.8)
    axes[1].set_ylabel("robot [W]")
    axes[1].set_xlabel("time [s]")
    axes[1].legend(fontsize=8)
    what = "power"
    cot = s.get("analyser.energetics", {}).get("cost_of_transport", {})
    if cot.get("mechanical", -1) >= 0:
        what += ", cost of transport %.3f mechanical" % cot["mechanical"]
        if cot.get("electrical", -1) >= 0:
            what += ", %.3f electrical" % cot["electrical"]
    fig.suptitle(title(s, what))
    fig.tight_layout()
    return save(fig, folder, "power.png")


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    folder = sys.argv[1]
    try:
        d, events, s = load(folder)
    except (OSError, ValueError, IndexError) as e:
        print("plot_run: %s: cannot read the run: %s" % (folder, e), file=sys.stderr)
        return 1
    made = [p for p in [joints(d, s, folder), torques(d, s, folder), foot_forces(d, events, s, folder),
                        attitude(d, s, folder), trajectory(d, s, folder), gait(d, s, folder),
                        power(d, s, folder)] if p]
    for p in made:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
