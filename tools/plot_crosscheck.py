#!/usr/bin/env python3
"""Plots a crosscheck's flagged metrics, one figure each, into STUDY/plots/crosscheck_METRIC.png.

  tools/plot_crosscheck.py STUDY_FOLDER

Reads crosscheck.csv (each metric's verdict), study.json (the axes, each run's labels) and
study.csv (each run's numbers). For every metric whose engines do not agree: a column per
engine, a dot per seed, one colour per compared value (its mean a bar), so a reader sees
whether an engine differs in size or in direction. `gaitlab crosscheck` calls this after
collecting (and `gaitlab study collect` for a study with a crosscheck section).
"""
import csv
import json
import os
import sys

from plotkit import save  # first: it selects matplotlib's headless backend

import matplotlib.pyplot as plt  # noqa: E402


def flagged(folder):
    """The metrics that do not agree, with their verdicts, in crosscheck.csv's order."""
    verdicts = {}
    with open(os.path.join(folder, "crosscheck.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["verdict"] != "agree":
                verdicts.setdefault(row["metric"], row["verdict"])
    return verdicts


def main(folder):
    with open(os.path.join(folder, "study.json")) as f:
        study = json.load(f)
    check = study["crosscheck"]
    keys = [a["key"] for a in study["axes"]]
    engine_at, compare_at = keys.index(check["engines"]), (keys.index(check["compare"]) if check["compare"] else None)
    engines = study["axes"][engine_at]["labels"]
    values = study["axes"][compare_at]["labels"] if compare_at is not None else [""]
    labels = {run["name"]: run["labels"] for run in study["runs"]}
    with open(os.path.join(folder, "study.csv"), newline="") as f:
        table = list(csv.DictReader(f))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for metric, verdict in flagged(folder).items():
        fig, ax = plt.subplots(figsize=(1.6 + 1.4 * len(engines), 3.6))
        width = 0.8 / len(values)
        for k, value in enumerate(values):
            for e, engine in enumerate(engines):
                points = []
                for row in table:
                    run = labels.get(row["run"])
                    if run is None or run[engine_at] != engine or (compare_at is not None and run[compare_at] != value):
                        continue
                    try:
                        points.append(float(row[metric]))
                    except (KeyError, ValueError):
                        continue
                if not points:
                    continue
                x = e - 0.4 + width * (k + 0.5)
                ax.bar(x, sum(points) / len(points), width * 0.9, color=colours[k % len(colours)], alpha=0.3,
                       label=value if e == 0 and value else None)
                ax.plot([x] * len(points), points, "o", color=colours[k % len(colours)], ms=4)
        ax.set_xticks(range(len(engines)))
        ax.set_xticklabels([e.replace("physics.", "") for e in engines])
        ax.set_title(f"{metric}\n{verdict}", fontsize=9)
        if compare_at is not None:
            ax.legend(fontsize=8)
        fig.tight_layout()
        save(fig, folder, f"crosscheck_{metric}.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
