#!/usr/bin/env python3
"""Plots one gaitlab study folder: the runs of its grid compared, into STUDY/plots/*.png.

  tools/plot_study.py STUDY_FOLDER

Reads study.json (axes, metrics, runs), study.csv and each run's timeseries.csv:
  metrics.png   one panel per metric of the study: a bar per point of the grid (the mean over
                the study's repeat_over axis) with every run as a dot
  tracks.png    every run's centre-of-gravity track, and its forward speed over time
                (1 s moving average), coloured by grid point
Every file is written unnamed and named when complete (plotkit.py). `gaitlab study` calls
this after the runs unless given --no-plots.
"""
import csv
import json
import math
import os
import sys

from plotkit import read_timeseries, save  # first: it selects matplotlib's headless backend

import matplotlib.pyplot as plt  # noqa: E402


def groups_of(study):
    """Each run's grid point without the repeated axis, in the order the runs come."""
    keys = [a["key"] for a in study["axes"]]
    repeat = keys.index(study["repeat_over"]) if study.get("repeat_over") in keys else None
    order, member = [], {}
    for run in study["runs"]:
        labels = [l for i, l in enumerate(run["labels"]) if i != repeat]
        name = " / ".join(labels) if labels else run["name"]
        if name not in member:
            order.append(name)
            member[name] = []
        member[name].append(run)
    return order, member


def read_table(folder):
    with open(os.path.join(folder, "study.csv"), newline="") as f:
        return {row["run"]: row for row in csv.DictReader(f)}


def number(cell):
    try:
        return float(cell)
    except (TypeError, ValueError):
        return None


def metrics_figure(study, table, folder):
    metrics = study["metrics"]
    order, member = groups_of(study)
    cols = min(3, len(metrics))
    rows = math.ceil(len(metrics) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.2 * rows), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, metric in enumerate(metrics):
        ax = axes[k // cols][k % cols]
        for g, name in enumerate(order):
            values = [number(table.get(r["name"], {}).get(metric["key"])) for r in member[name]
                      if r["status"] == "completed"]
            values = [v for v in values if v is not None]
            if not values:
                continue
            ax.bar(g, sum(values) / len(values), color=colours[g % len(colours)], alpha=0.45)
            ax.plot([g] * len(values), values, "o", color=colours[g % len(colours)], ms=4)
        ax.set_xticks(range(len(order)))
        ax.set_xticklabels(order, rotation=30, ha="right", fontsize=7)
        unit = " [%s]" % metric["unit"] if metric.get("unit") else ""
        ax.set_title(metric["label"] + unit, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    for k in range(len(metrics), rows * cols):
        axes[k // cols][k % cols].axis("off")
    over = study.get("repeat_over")
    fig.suptitle("%s: bars are means%s, dots single runs" % (study["name"], " over " + over if over else ""))
    fig.tight_layout()
    return save(fig, folder, "metrics.png")


def moving_average(t, x, window):
    out, start, total = [], 0, 0.0
    for i in range(len(x)):
        total += x[i]
        while t[i] - t[start] > window:
            total -= x[start]
            start += 1
        out.append(total / (i - start + 1))
    return out


def tracks_figure(study, folder):
    order, member = groups_of(study)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, (track, speed) = plt.subplots(2, 1, figsize=(11, 8))
    drawn = False
    for g, name in enumerate(order):
        for n, run in enumerate(member[name]):
            d = read_timeseries(run["folder"])
            if not d or "body_x" not in d:
                continue
            c = colours[g % len(colours)]
            label = name if n == 0 else None
            track.plot(d["body_x"], d["body_y"], color=c, lw=0.9, label=label)
            if "body_vx" in d:
                # Forward speed: the velocity along the body's heading.
                yaw = d.get("yaw", [0.0] * len(d["time"]))
                v = [vx * math.cos(a) + vy * math.sin(a) for vx, vy, a in zip(d["body_vx"], d["body_vy"], yaw)]
                speed.plot(d["time"], moving_average(d["time"], v, 1.0), color=c, lw=0.9, label=label)
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    track.set_xlabel("x [m]")
    track.set_ylabel("y [m]")
    track.set_title("centre-of-gravity tracks")
    track.set_aspect("equal", adjustable="datalim")
    track.grid(alpha=0.3)
    track.legend(fontsize=7)
    speed.set_xlabel("time [s]")
    speed.set_ylabel("forward speed [m/s], 1 s mean")
    speed.grid(alpha=0.3)
    fig.suptitle(study["name"])
    fig.tight_layout()
    return save(fig, folder, "tracks.png")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_study.py STUDY_FOLDER")
    folder = sys.argv[1]
    with open(os.path.join(folder, "study.json")) as f:
        study = json.load(f)
    table = read_table(folder)
    for path in (metrics_figure(study, table, folder), tracks_figure(study, folder)):
        if path:
            print(path)


if __name__ == "__main__":
    main()
