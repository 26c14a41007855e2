#!/usr/bin/python3
"""Success rate against environment steps, from goalbench run directories.

Runs whose config.json agree in everything but the seed (and the step budget) are one
configuration: drawn as the mean over seeds with a 95% confidence band (Student t on the
seeds, at each scheduled evaluation all the runs reached: read_run). A configuration of one run
is its curve.
Configurations are labelled by task, algorithm and method, and by every option in which they
differ from one another. A Markdown table of the same numbers goes to standard output.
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


# Options that run directories written before they existed lack, at the value those runs used
# (as learner::train_options_from_json reads them), so such runs group with their like.
LATER_OPTIONS = {"target_update_every": 0, "replay_priority": "uniform", "energy_clip": 0.5}
LATER_SAC_OPTIONS = {"action_l2": 0.0}


def scheduled_step(env_steps, eval_every, budget):
    """The evaluation point a metrics row belongs to: the trainer evaluates at the end of the
    collection cycle that crosses the next multiple of eval_every, and at the budget
    (learner/src/trainer.cpp), so a row at 310,089 env steps is the evaluation due at 310,000.
    With episodes ending on success the rows of different seeds fall at different env steps; on
    this schedule they line up, and a mean over seeds is taken at every evaluation."""
    if env_steps >= budget:
        return budget
    return env_steps // eval_every * eval_every if eval_every > 0 else env_steps


def read_run(path):
    """config.json, and metrics.csv's evaluations: their scheduled steps and success rates."""
    with open(os.path.join(path, "config.json")) as f:
        config = json.load(f)
    config = {**LATER_OPTIONS, **config}
    config["sac"] = {**LATER_SAC_OPTIONS, **config.get("sac", {})}
    if "parallel_critics" in config["sac"]:  # the option's earlier name
        config["sac"]["parallel_update"] = config["sac"].pop("parallel_critics")
    by_step = {}  # a later row due at the same point (a budget not a multiple of eval_every) wins
    with open(os.path.join(path, "metrics.csv")) as f:
        for row in csv.DictReader(f):
            step = scheduled_step(int(row["env_steps"]), int(config.get("eval_every", 0)), int(config["steps"]))
            by_step[step] = float(row["success_rate"])
    steps = sorted(by_step)
    return config, steps, [by_step[s] for s in steps]


def flatten(config, prefix=""):
    flat = {}
    for key, value in config.items():
        if isinstance(value, dict):
            flat.update(flatten(value, prefix + key + "."))
        else:
            flat[prefix + key] = value if isinstance(value, str) else json.dumps(value)
    return flat


def label_of(config, differing):
    method = (config.get("curriculum") or {}).get("method", "random")
    algorithm = "SAC+HER" if config.get("her") else "SAC"
    label = f'{config["task"]} {algorithm} {method} ({config["backend"]})'
    flat = flatten(config)
    named = {"task", "her", "algorithm", "backend", "curriculum.method"}
    extra = [f"{key.split('.')[-1]}={flat.get(key, 'unset')}" for key in differing if key not in named]
    return label + (", " + ", ".join(extra) if extra else "")


def mean_sd(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return mean, sd


def print_table(groups, labels, at, reach):
    """One row per configuration: mean ± sd over seeds at each step of `at` (default: the last
    step all its runs reached), the seeds' values at the last of them, and, with `reach`, the
    first evaluation step at which each seed reached it."""
    rows = []
    for key, runs in groups.items():
        common = sorted(set.intersection(*(set(s) for _, s, _ in runs)))
        steps = at or common[-1:]
        cells = [labels[key], str(len(runs))]
        for step in steps:
            if step not in common:
                cells.append("n/a")
                continue
            mean, sd = mean_sd([succ[s.index(step)] for _, s, succ in runs])
            cells.append(f"{mean:.2f}" + (f" ± {sd:.2f}" if len(runs) > 1 else ""))
        last = steps[-1]
        cells.append(", ".join(f"{succ[s.index(last)]:.2f}" if last in s else "n/a" for _, s, succ in runs))
        if reach is not None:
            first = [next((st for st, v in zip(s, succ) if v >= reach), None) for _, s, succ in runs]
            cells.append(", ".join(f"{f:,}" if f is not None else "not reached" for f in first))
        rows.append(cells)
    steps_shown = at or ["last"]
    header = ["configuration", "seeds"] + [f"{s:,}" if isinstance(s, int) else s for s in steps_shown]
    header.append(f"per seed at {steps_shown[-1]:,}" if isinstance(steps_shown[-1], int) else "per seed at the last")
    if reach is not None:
        header.append(f"first step >= {reach:g}")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for cells in rows:
        print("| " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="image to write; the format follows the extension")
    parser.add_argument("--title", default=None)
    parser.add_argument("--at", default="", help="comma-separated environment steps for the table")
    parser.add_argument("--reach", type=float, default=None, help="success rate whose first step the table gives")
    parser.add_argument("runs", nargs="+", help="run directories")
    args = parser.parse_args()

    groups = {}
    for path in args.runs:
        config, steps, success = read_run(path)
        if not steps:
            sys.exit(f"{path}: metrics.csv has no rows yet")
        key = {k: v for k, v in config.items() if k not in ("seed", "steps")}
        groups.setdefault(json.dumps(key, sort_keys=True), []).append((config, steps, success))
    at = [int(a) for a in args.at.split(",") if a]

    flats = [flatten(runs[0][0]) for runs in groups.values()]
    keys = sorted(set().union(*flats) - {"seed", "steps"})
    differing = [k for k in keys if len({f.get(k) for f in flats}) > 1]
    labels = {key: label_of(runs[0][0], differing) for key, runs in groups.items()}
    print_table(groups, labels, at, args.reach)

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for key, runs in groups.items():
        label = labels[key]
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
