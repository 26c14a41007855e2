#!/usr/bin/python3
"""Plot the open-loop divergence of `goalbench compare --out DIR` against time.

Reads DIR/divergence_<task>.csv files (columns: t, then <backend>_mean,<backend>_max per backend)
and draws one small panel per task (four to a row), one colour per backend in every panel: the
mean over episodes solid, the max dashed; one legend for all the panels. Needs matplotlib (Debian: python3-matplotlib, so run it with /usr/bin/python3).

    /usr/bin/python3 scripts/plot_divergence.py --out DIR/divergence.png DIR/divergence_*.csv
"""

import argparse
import csv
import os
import sys


def task_of(path):
    name = os.path.basename(path)
    if name.startswith("divergence_"):
        name = name[len("divergence_"):]
    if name.endswith(".csv"):
        name = name[:-len(".csv")]
    return name


def read_series(path):
    """Returns [(backend label, ts_mean, mean, ts_max, max)] of one CSV."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0] or rows[0][0] != "t":
        raise ValueError(f"{path}: expected a header starting with 't'")
    header = rows[0]
    if len(header) < 3 or (len(header) - 1) % 2 != 0:
        raise ValueError(f"{path}: expected t, then <backend>_mean,<backend>_max columns")
    series = []
    for c in range(1, len(header), 2):
        mean_name, max_name = header[c], header[c + 1]
        if not mean_name.endswith("_mean") or not max_name.endswith("_max"):
            raise ValueError(f"{path}: columns {mean_name},{max_name} are not <backend>_mean,<backend>_max")
        label = mean_name[:-len("_mean")]
        tm, vm, tx, vx = [], [], [], []
        for line, row in enumerate(rows[1:], start=2):
            if len(row) != len(header):
                raise ValueError(f"{path}:{line}: {len(row)} fields, the header has {len(header)}")
            t = float(row[0])
            if row[c] != "":
                tm.append(t)
                vm.append(float(row[c]))
            if row[c + 1] != "":
                tx.append(t)
                vx.append(float(row[c + 1]))
        series.append((label, tm, vm, tx, vx))
    return series


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="PNG file to write (always PNG, whatever its extension)")
    parser.add_argument("--title", default="Open-loop divergence from the reference backend")
    parser.add_argument("csv", nargs="+", help="divergence_<task>.csv files")
    args = parser.parse_args(argv)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_divergence.py: error: matplotlib is not available to {sys.executable}: {e}", file=sys.stderr)
        return 1

    try:
        data = [(task_of(p), read_series(p)) for p in args.csv]
    except (OSError, ValueError) as e:
        print(f"plot_divergence.py: error: {e}", file=sys.stderr)
        return 1

    import math

    from matplotlib.lines import Line2D

    n = len(data)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.6 * rows + 0.8), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    labels = []
    for _, series in data:
        for label, *_ in series:
            if label not in labels:
                labels.append(label)
    colour_of = {label: colours[i % len(colours)] for i, label in enumerate(labels)}
    for i, (task, series) in enumerate(data):
        ax = axes[i // cols][i % cols]
        for label, tm, vm, tx, vx in series:
            ax.plot(tm, vm, color=colour_of[label], linestyle="-", linewidth=1.4)
            ax.plot(tx, vx, color=colour_of[label], linestyle="--", linewidth=1.0)
        ax.set_title(task, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0.0)
        ax.tick_params(labelsize=7)
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("env step t (0 = at reset)", fontsize=8)
    for row in axes:
        row[0].set_ylabel("goal distance (m)", fontsize=8)
    handles = [Line2D([], [], color=colour_of[label], linewidth=2, label=label) for label in labels]
    handles += [Line2D([], [], color="black", linestyle="-", label="mean over episodes"),
                Line2D([], [], color="black", linestyle="--", label="max over episodes")]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=8, frameon=False)
    fig.suptitle(args.title, fontsize=11)
    fig.tight_layout(rect=(0, 0.07 if rows > 1 else 0.12, 1, 0.96))
    try:
        fig.savefig(args.out, format="png", dpi=110)
    except OSError as e:
        print(f"plot_divergence.py: error: cannot write {args.out}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
