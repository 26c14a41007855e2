#!/usr/bin/python3
"""Plot the open-loop divergence of `goalbench compare --out DIR` against time.

Reads DIR/divergence_<task>.csv files (columns: t, then <backend>_mean,<backend>_max per backend)
and draws one line pair per task/backend: the mean over episodes solid, the max dashed, in the
same colour. Needs matplotlib (Debian: python3-matplotlib, so run it with /usr/bin/python3).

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

    from matplotlib.lines import Line2D

    fig, ax = plt.subplots(figsize=(11, 5.5))
    colours = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    handles = []
    k = 0
    for task, series in data:
        for label, tm, vm, tx, vx in series:
            colour = colours[k % len(colours)]
            k += 1
            zero = all(v == 0.0 for v in vm + vx)
            name = f"{task} / {label}" + (" (0 throughout)" if zero else "")
            (line,) = ax.plot(tm, vm, color=colour, linestyle="-", linewidth=1.6, label=name)
            ax.plot(tx, vx, color=colour, linestyle="--", linewidth=1.2)
            handles.append(line)
    handles += [Line2D([], [], color="black", linestyle="-", label="mean over episodes"),
                Line2D([], [], color="black", linestyle="--", label="max over episodes")]
    ax.set_xlabel("env step t (0 = at reset)")
    ax.set_ylabel("achieved-goal distance to the reference (m)")
    ax.set_title(args.title)
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=0.0)
    ax.legend(handles=handles, fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    try:
        fig.savefig(args.out, format="png", dpi=110)
    except OSError as e:
        print(f"plot_divergence.py: error: cannot write {args.out}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
