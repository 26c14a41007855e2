#!/usr/bin/python3
"""A sweep's report: the figure grid, the tables and index.html, from run directories.

Inputs are sweep directories (goalbench sweep run --out DIR; their sweep.json names the cells,
so cells not yet run are reported missing) or any folders holding run directories (config.json +
metrics.csv, e.g. results/<sweep>/). Runs that agree in everything but the seed and the step
budget are one configuration; configurations are grouped by task, and within a task labelled by
the options in which the configurations differ (method, her, backend ...).

Writes to --out: grid.png and grid.svg (one panel per task, one line per configuration: the mean
evaluation success over seeds with a 95% Student-t band, x in environment steps, each evaluation at
its scheduled step: plot_learning.read_run), curves.csv (the grid's numbers), summary.md and
summary.csv (per task and configuration: seeds, success at the budget and at --at steps, the first
step reaching --reach, the area under the curve, each as mean ± 95% half-width), comparisons.md
and comparisons.csv (the paper's pairs, where both exist for a task: VDIFF-R against HER (random),
each -R method against the same method without resampling; and each backend against bullet where
the configurations differ in the backend alone: the difference of success at the budget with a 95%
Welch interval), and index.html (the figures and tables in one self-contained page).
The same numbers go to every format. With --anchors (a JSON file goalbench report writes from
configs/anchors.yaml), the summary of a report with anchored tasks also gives the zero-action
policy's success under the runs' evaluation and the published anchors at the budget, with their
sources.
"""

import argparse
import base64
import csv
import html
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_learning  # noqa: E402  (the run reader and the t quantiles, kept in one place)
from plot_learning import T95, flatten, read_run  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The pairs the paper compares (with HER): (treatment, baseline).
PAIRS = [("vdiff-r", "random"), ("random-r", "random"), ("vdiff-r", "vdiff"), ("vds-r", "vds")]
# The backend every other is compared with, where configurations differ only in the backend.
BASELINE_BACKEND = "bullet"


def t95(df):
    return T95[df - 1] if 1 <= df <= len(T95) else 1.96


def mean_half(values):
    """Mean and the half-width of its 95% Student-t interval (0 for one value)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, t95(n - 1) * sd / math.sqrt(n)


def welch(a, b):
    """Difference of means a - b with its 95% Welch interval (half-width), or None for < 2 each."""
    if len(a) < 2 or len(b) < 2:
        return None
    ma, ha = mean_half(a)
    mb, hb = mean_half(b)
    va = sum((x - ma) ** 2 for x in a) / (len(a) - 1) / len(a)
    vb = sum((x - mb) ** 2 for x in b) / (len(b) - 1) / len(b)
    se = math.sqrt(va + vb)
    if se == 0:
        return ma - mb, 0.0
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return ma - mb, t95(max(1, int(df))) * se


def find_runs(root):
    """Run directories under root, and the cells sweep.json lists that have no metrics yet."""
    runs, missing = [], []
    sweep_json = os.path.join(root, "sweep.json")
    if os.path.isfile(sweep_json):
        with open(sweep_json) as f:
            sweep = json.load(f)
        for cell in sweep["cells"]:
            path = os.path.join(root, cell["name"])
            if os.path.isfile(os.path.join(path, "metrics.csv")) and os.path.isfile(os.path.join(path, "config.json")):
                runs.append(path)
                if cell.get("state") != "done":
                    missing.append((cell["name"], f"{cell.get('state', '?')} at {cell.get('env_steps', 0):,} of "
                                                  f"{cell.get('total_steps', 0):,} steps (partial curve shown)"))
            else:
                missing.append((cell["name"], cell.get("state", "pending") + ", not started"))
        return runs, missing
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
        if "config.json" in filenames and "metrics.csv" in filenames:
            runs.append(dirpath)
            dirnames[:] = []
    return runs, missing


def method_of(config):
    return (config.get("curriculum") or {}).get("method", "random")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="folder to write")
    parser.add_argument("--at", default="", help="comma-separated environment steps for extra table columns")
    parser.add_argument("--reach", type=float, default=0.9, help="success whose first step the table gives")
    parser.add_argument("--title", default="")
    parser.add_argument("--source", default="", help="what made the runs (the sweep file), for the page")
    parser.add_argument("--anchors", default="", help="JSON: the anchors and the runs' zero-action success")
    parser.add_argument("dirs", nargs="+")
    args = parser.parse_args()
    at = [int(a) for a in args.at.split(",") if a]

    paths, missing = [], []
    for d in args.dirs:
        r, m = find_runs(d)
        paths += r
        missing += m
    groups = {}
    for path in paths:
        config, steps, success = read_run(path)
        if not steps:
            missing.append((path, "no evaluation yet"))
            continue
        key = json.dumps({k: v for k, v in config.items() if k not in ("seed", "steps")}, sort_keys=True)
        groups.setdefault(key, []).append((config, steps, success, path))
    if not groups:
        sys.exit("no run with metrics under " + ", ".join(args.dirs))

    # Labels: within all the configurations, the options that differ, the task apart.
    flats = {key: flatten(runs[0][0]) for key, runs in groups.items()}
    keys = sorted(set().union(*flats.values()) - {"seed", "steps", "task", "algorithm"})
    differing = [k for k in keys if len({f.get(k) for f in flats.values()}) > 1]

    def label(key):
        flat = flats[key]
        config = groups[key][0][0]
        parts = []
        if "curriculum.method" in differing or not differing:
            parts.append(method_of(config))
        if "her" in differing:
            parts.append("HER" if config.get("her") else "no HER")
        parts += [f"{k.split('.')[-1]}={flat.get(k)}" for k in differing if k not in ("curriculum.method", "her")]
        return " ".join(parts) or method_of(config)

    tasks = sorted({runs[0][0]["task"] for runs in groups.values()})
    anchor_data = {"anchors": [], "sources": {}, "zero_action": {}, "file": ""}
    if args.anchors:
        with open(args.anchors) as f:
            anchor_data = json.load(f)
    anchored = {a["task"] for a in anchor_data["anchors"]}
    show_anchors = any(t in anchored for t in tasks)
    by_task = {t: sorted((k for k, r in groups.items() if r[0][0]["task"] == t), key=label) for t in tasks}

    rows = []  # summary rows
    curves = {}
    for task in tasks:
        for key in by_task[task]:
            runs = groups[key]
            budget = max(r[0]["steps"] for r in runs)
            common = sorted(set.intersection(*(set(s) for _, s, _, _ in runs)))
            means, lows, highs = [], [], []
            for step in common:
                m, h = mean_half([succ[s.index(step)] for _, s, succ, _ in runs])
                means.append(m)
                lows.append(max(0.0, m - h))
                highs.append(min(1.0, m + h))
            curves[key] = (common, means, lows, highs)
            final = [succ[-1] for _, _, succ, _ in runs]
            reached_budget = all(s[-1] >= r["steps"] for r, s, _, _ in runs)
            firsts = [next((st for st, v in zip(s, succ) if v >= args.reach), None) for _, s, succ, _ in runs]
            aucs = []
            for _, s, succ, _ in runs:
                xs, ys = [0] + s, [0.0] + succ
                area = sum((xs[i + 1] - xs[i]) * (ys[i + 1] + ys[i]) / 2 for i in range(len(xs) - 1))
                aucs.append(area / max(1, xs[-1]))
            row = {"task": task, "configuration": label(key), "seeds": len(runs), "budget": budget,
                   "complete": reached_budget, "final": mean_half(final), "final_values": final,
                   "auc": mean_half(aucs), "first": firsts, "at": {},
                   "zero": sorted({anchor_data["zero_action"][os.path.realpath(p)] for _, _, _, p in runs
                                   if os.path.realpath(p) in anchor_data["zero_action"]}),
                   "anchors": [a for a in anchor_data["anchors"] if a["task"] == task and a["steps"] == budget]}
            for step in at:
                vals = [succ[s.index(step)] for _, s, succ, _ in runs if step in s]
                row["at"][step] = mean_half(vals) if len(vals) == len(runs) else None
            rows.append(row)

    def pm(mh, seeds=2):
        if mh is None:
            return "n/a"
        # One seed has no interval: its value alone.
        return f"{mh[0]:.2f}" if seeds < 2 else f"{mh[0]:.2f} ± {mh[1]:.2f}"

    def zero_text(r):
        return ", ".join(f"{z:.2f}" for z in r["zero"]) or "—"

    def anchor_text(r):
        return "; ".join(("none" if a["success"] is None else f"{a['success']:.2f}") + f" [{a['source']}]"
                         for a in r["anchors"]) or "—"

    os.makedirs(args.out, exist_ok=True)
    header = (["task", "configuration", "seeds", "budget", "success at budget"]
              + (["zero-action", "anchor [source]"] if show_anchors else []) + [f"success at {s:,}" for s in at]
              + ["per seed", f"first step ≥ {args.reach:g}", "AUC"])
    md_rows = []
    for r in rows:
        first = ", ".join(f"{f:,}" if f is not None else "—" for f in r["first"])
        md_rows.append([r["task"], r["configuration"], str(r["seeds"]),
                        f"{r['budget']:,}" + ("" if r["complete"] else " (partial)"), pm(r["final"], r["seeds"])]
                       + ([zero_text(r), anchor_text(r)] if show_anchors else [])
                       + [pm(r["at"][s], r["seeds"]) for s in at]
                       + [", ".join(f"{v:.2f}" for v in r["final_values"]), first, pm(r["auc"], r["seeds"])])
    with open(os.path.join(args.out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")  # as metrics.csv
        w.writerow(["task", "configuration", "seeds", "budget", "complete", "success_mean", "success_ci95",
                    *(["zero_action_success", "anchors"] if show_anchors else []),
                    *[f"success_at_{s}_mean" for s in at], "auc_mean", "auc_ci95", "first_step_reach"])
        for r in rows:
            anchors = ";".join(f"{a['source']}:{'none' if a['success'] is None else a['success']}" for a in r["anchors"])
            w.writerow([r["task"], r["configuration"], r["seeds"], r["budget"], int(r["complete"]),
                        f"{r['final'][0]:.4f}", f"{r['final'][1]:.4f}",
                        *([";".join(f"{z:.4f}" for z in r["zero"]), anchors] if show_anchors else []),
                        *[("" if r["at"][s] is None else f"{r['at'][s][0]:.4f}") for s in at],
                        f"{r['auc'][0]:.4f}", f"{r['auc'][1]:.4f}",
                        ";".join("" if x is None else str(x) for x in r["first"])])

    # The numbers behind the figure grid, a row per configuration and scheduled evaluation.
    with open(os.path.join(args.out, "curves.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")  # as metrics.csv
        w.writerow(["task", "configuration", "seeds", "env_steps", "success_mean", "ci95_low", "ci95_high"])
        for task in tasks:
            for key in by_task[task]:
                steps, means, lows, highs = curves[key]
                for step, m, lo, hi in zip(steps, means, lows, highs):
                    w.writerow([task, label(key), len(groups[key]), step, f"{m:.4f}", f"{lo:.4f}", f"{hi:.4f}"])

    # The paper's comparisons, within a task, between configurations that differ only in the method,
    # and the backends' (BASELINE_BACKEND).
    comparisons = []

    def compare(task, key, twin_key):
        a = [succ[-1] for _, _, succ, _ in groups[key]]
        b = [succ[-1] for _, _, succ, _ in groups[twin_key]]
        comparisons.append({"task": task, "treatment": label(key), "baseline": label(twin_key),
                            "difference": welch(a, b), "n": (len(a), len(b))})

    for task in tasks:
        for key in by_task[task]:
            config = groups[key][0][0]
            for treat, base in PAIRS:
                if method_of(config) != treat:
                    continue
                twin = json.loads(key)
                twin["curriculum"] = {**(twin.get("curriculum") or {}), "method": base}
                twin_key = json.dumps(twin, sort_keys=True)
                if twin_key not in groups:
                    continue
                compare(task, key, twin_key)
            # Backend parity (issue 22, item 3): each other backend against goalbench's Bullet.
            if config.get("backend", BASELINE_BACKEND) != BASELINE_BACKEND:
                twin_key = json.dumps({**json.loads(key), "backend": BASELINE_BACKEND}, sort_keys=True)
                if twin_key in groups:
                    compare(task, key, twin_key)
    with open(os.path.join(args.out, "comparisons.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")  # as metrics.csv
        w.writerow(["task", "treatment", "baseline", "difference", "ci95", "seeds_treatment", "seeds_baseline"])
        for c in comparisons:
            d = c["difference"]
            w.writerow([c["task"], c["treatment"], c["baseline"], "" if d is None else f"{d[0]:.4f}",
                        "" if d is None else f"{d[1]:.4f}", *c["n"]])

    def md_table(head, body):
        return "\n".join(["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
                         + ["| " + " | ".join(cells) + " |" for cells in body]) + "\n"

    cmp_head = ["task", "treatment", "baseline", "difference at budget (95% Welch)", "seeds"]
    cmp_rows = []
    for c in comparisons:
        d = c["difference"]
        text = "n/a (needs 2+ seeds each)" if d is None else (
            f"{d[0]:+.2f} ± {d[1]:.2f}" + (" *" if abs(d[0]) > d[1] else ""))
        cmp_rows.append([c["task"], c["treatment"], c["baseline"], text, f"{c['n'][0]} vs {c['n'][1]}"])
    # The sources of the anchors shown, each once, below the table.
    used = sorted({a["source"] for r in rows for a in r["anchors"]})
    legend = [(f"[{s}]", anchor_data["sources"][s]["cite"], anchor_data["sources"][s].get("note", "")) for s in used]
    legend_head = (f"success at budget: the mean over seeds of the last evaluation's success ± the half-width of its "
                   f"95% Student-t interval (one seed: its value alone). zero-action: the zero-action policy's success "
                   f"under the runs' own evaluation (the same episodes and seeds), measured by the report. anchor: "
                   f"published success at the row's budget ({anchor_data['file']}); none: no value could be had from "
                   f"the source at that budget (its note says why).")
    summary_md = md_table(header, md_rows)
    # The sweep files that made the runs (each sweep.json names its own), so the table says what it reports.
    sweep_files = []
    for d in args.dirs:
        if os.path.isfile(os.path.join(d, "sweep.json")):
            with open(os.path.join(d, "sweep.json")) as f:
                sweep_files.append(f"{d} of {json.load(f).get('file', '?')}")
    if sweep_files:
        summary_md += "\nRuns: " + "; ".join(sweep_files) + ".\n"
    if show_anchors:
        summary_md += "\n" + legend_head + "\n" + "".join(f"- {k} {c}. {n}\n" for k, c, n in legend)
    comparisons_md = md_table(cmp_head, cmp_rows) if cmp_rows else "No pair of the paper's comparisons is in these runs.\n"
    missing_md = "".join(f"- {name}: {why}\n" for name, why in missing) or "None.\n"
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(summary_md)
    with open(os.path.join(args.out, "comparisons.md"), "w") as f:
        f.write(comparisons_md + ("\n* the interval excludes 0.\n" if cmp_rows else ""))

    # The figure grid: a small panel per task, a line per configuration, one legend for all.
    n = len(tasks)
    cols = min(4, n)
    nrows = math.ceil(n / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 2.8 * nrows + 0.6), squeeze=False)
    labels = sorted({label(k) for k in groups})
    colors = {lab: plt.cm.tab10(i % 10) for i, lab in enumerate(labels)}
    shown = set()  # which references the panels drew, for the legend
    for i, task in enumerate(tasks):
        ax = axes[i // cols][i % cols]
        for key in by_task[task]:
            steps, means, lows, highs = curves[key]
            c = colors[label(key)]
            ax.plot(steps, means, color=c, linewidth=1.4)
            ax.fill_between(steps, lows, highs, color=c, alpha=0.2, linewidth=0)
        # The table's references in the panel: the zero-action level and the anchors with a value.
        task_rows = [r for r in rows if r["task"] == task]
        for z in sorted({z for r in task_rows for z in r["zero"]}):
            ax.axhline(z, color="0.35", linestyle="--", linewidth=1.0)
            shown.add("zero")
        for a in {(a["steps"], a["success"], a["source"]) for r in task_rows for a in r["anchors"]}:
            if a[1] is not None:
                ax.plot([a[0]], [a[1]], marker="D", color="black", markersize=4, linestyle="none")
                ax.annotate(a[2], (a[0], a[1]), textcoords="offset points", xytext=(-4, 4), ha="right", fontsize=6)
                shown.add("anchor")
        ax.set_title(task, fontsize=9)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
        ax.xaxis.get_offset_text().set_fontsize(7)
    for j in range(n, nrows * cols):
        axes[j // cols][j % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("environment steps", fontsize=8)
    for row in axes:
        row[0].set_ylabel("success", fontsize=8)
    handles = [plt.Line2D([], [], color=colors[lab], linewidth=2) for lab in labels]
    if "zero" in shown:
        handles.append(plt.Line2D([], [], color="0.35", linestyle="--", linewidth=1.0))
        labels = labels + ["zero-action policy"]
    if "anchor" in shown:
        handles.append(plt.Line2D([], [], color="black", marker="D", markersize=4, linestyle="none"))
        labels = labels + ["published anchor [source]"]
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 6), fontsize=8, frameon=False)
    if args.title:
        fig.suptitle(args.title, fontsize=11)
    fig.tight_layout(rect=(0, 0.06 if len(labels) <= 6 else 0.1, 1, 0.97 if args.title else 1))
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.out, "grid." + ext), dpi=110)

    with open(os.path.join(args.out, "grid.png"), "rb") as f:
        png = base64.b64encode(f.read()).decode()

    def html_table(head, body):
        return ("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"
                + "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>" for cells in body)
                + "</table>")

    title = args.title or "goalbench report"
    page = f"""<!doctype html>
<html><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1400px}} table{{border-collapse:collapse;font-size:13px}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}} td:first-child,td:nth-child(2){{text-align:left}}
img{{max-width:100%}}</style></head><body>
<h1>{html.escape(title)}</h1>
<p>{html.escape(args.source)} — {len(paths)} runs, {len(groups)} configurations, {len(tasks)} tasks.
Mean evaluation success over seeds with a 95% Student-t band.</p>
<img alt="success against environment steps, a panel per task" src="data:image/png;base64,{png}">
<h2>Success</h2>{html_table(header, md_rows)}
{f"<p>{html.escape(legend_head)}</p><ul>" + "".join(f"<li>{html.escape(k)} {html.escape(c)}. {html.escape(n)}</li>" for k, c, n in legend) + "</ul>" if show_anchors else ""}
<h2>Comparisons</h2>{html_table(cmp_head, cmp_rows) if cmp_rows else "<p>No pair of the paper's comparisons is in these runs.</p>"}
<h2>Missing or partial cells</h2><ul>{"".join(f"<li>{html.escape(a)}: {html.escape(b)}</li>" for a, b in missing) or "<li>None.</li>"}</ul>
</body></html>
"""
    with open(os.path.join(args.out, "index.html"), "w") as f:
        f.write(page)

    print(summary_md)
    print(comparisons_md)
    print("Missing or partial cells:\n" + missing_md)


if __name__ == "__main__":
    main()
