#!/usr/bin/python3
"""Success rate against environment steps, from goalbench run directories.

Runs whose config.json agree in everything but the seed (and the step budget) are one
configuration: drawn as the mean over seeds with a 95% confidence band (Student t on the
seeds, at each evaluation step all the runs reached). A configuration of one run is its curve.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Two-sided 95% Student t quantiles for 1..30 degrees of freedom; 1.96 beyond.
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
       2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
       2.045, 2.042]


def read_run(path):
    with open(os.path.join(path, "config.json")) as f:
        config = json.load(f)
    steps, success = [], []
    with open(os.path.join(path, "metrics.csv")) as f:
        for row in csv.DictReader(f):
            steps.append(int(row["env_steps"]))
            success.append(float(row["success_rate"]))
    return config, steps, success


def label_of(config):
    method = (config.get("curriculum") or {}).get("method", "random")
    algorithm = "SAC+HER" if config.get("her") else "SAC"
    return f'{config["task"]} {algorithm} {method} ({config["backend"]})'


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="image to write; the format follows the extension")
    parser.add_argument("--title", default=None)
    parser.add_argument("runs", nargs="+", help="run directories")
    args = parser.parse_args()

    groups = {}
    for path in args.runs:
        config, steps, success = read_run(path)
        if not steps:
            sys.exit(f"{path}: metrics.csv has no rows yet")
        key = {k: v for k, v in config.items() if k not in ("seed", "steps")}
        groups.setdefault(json.dumps(key, sort_keys=True), []).append((config, steps, success))

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for runs in groups.values():
        label = label_of(runs[0][0])
        if len(runs) == 1:
            _, steps, success = runs[0]
            ax.plot(steps, success, marker="o", markersize=3, label=f"{label}, seed {runs[0][0]['seed']}")
            continue
        # The evaluation steps every run reached (runs of one configuration evaluate at the same steps).
        common = sorted(set.intersection(*(set(s) for _, s, _ in runs)))
        means, lows, highs = [], [], []
        for step in common:
            values = [succ[s.index(step)] for _, s, succ in runs]
            n = len(values)
            mean = sum(values) / n
            sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
            half = (T95[n - 2] if n - 1 <= len(T95) else 1.96) * sd / math.sqrt(n)
            means.append(mean)
            lows.append(max(0.0, mean - half))
            highs.append(min(1.0, mean + half))
        line, = ax.plot(common, means, label=f"{label}, mean of {len(runs)} seeds")
        ax.fill_between(common, lows, highs, color=line.get_color(), alpha=0.25, linewidth=0)

    ax.set_xlabel("environment steps")
    ax.set_ylabel("success rate (evaluation)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.set_title(args.title or ", ".join(sorted({r[0][0]["task"] for r in groups.values()})))
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
