#!/usr/bin/python3
"""A metric of a modelseg sweep against one swept parameter, one line per method.

Reads DIR/sweep_recognition.csv or DIR/sweep_segmentation.csv (the tidy tables `modelseg sweep`
writes: setting, one column per swept parameter, then the bench table's columns) and writes a
PNG (to a temporary file beside it, then renamed).

Usage:
  plot_sweep.py SWEEP_CSV --x PARAMETER --out PNG [--metric recognition_rate]
                [--model average] [--category all] [--scene-mean]

  recognition table: rows with the given model and category (default: the average over models,
                     the mean over categories, i.e. the bench's headline number)
  segmentation table: the per-scene values of --metric (e.g. mean_iou) averaged over scenes
Settings that differ in other parameters than --x give one line per method and combination.
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"point-based": "#4477aa", "segment-based": "#ee6677", "model-free": "#228833"}
BENCH_COLUMNS = {"method", "model", "category", "scene", "metric", "value", "unit", "stage"}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--x", required=True, help="swept parameter (dotted path, a column of the CSV)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--metric", default="recognition_rate")
    ap.add_argument("--model", default="average")
    ap.add_argument("--category", default="all")
    args = ap.parse_args()

    with open(args.csv, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = reader.fieldnames or []
    if not header or header[0] != "setting":
        sys.exit(f"{args.csv}: not a sweep table (first column is not 'setting')")
    params = [h for h in header[1:] if h not in BENCH_COLUMNS]
    if args.x not in params:
        sys.exit(f"{args.csv}: no parameter column '{args.x}' (it has: {', '.join(params)})")
    others = [p for p in params if p != args.x]

    # (method, other parameter values) -> x -> values
    lines = defaultdict(lambda: defaultdict(list))
    unit = ""
    for r in rows:
        if r["metric"] != args.metric:
            continue
        if "model" in r and (r["model"] != args.model or r["category"] != args.category):
            continue
        v = number(r["value"])
        if v is None:
            continue
        unit = r.get("unit", "")
        key = (r["method"],) + tuple(f"{p}={r[p]}" for p in others)
        lines[key][r[args.x]].append(v)
    if not lines:
        sys.exit(f"{args.csv}: no rows with metric '{args.metric}'"
                 + (f", model '{args.model}', category '{args.category}'" if "model" in header else ""))

    numeric = all(number(x) is not None for ln in lines.values() for x in ln)
    fig, ax = plt.subplots(figsize=(5.0, 3.4), dpi=100)
    for key in sorted(lines):
        xs = sorted(lines[key], key=(lambda s: number(s)) if numeric else str)
        ys = [sum(lines[key][x]) / len(lines[key][x]) for x in xs]
        label = ", ".join(key)
        ax.plot([number(x) for x in xs] if numeric else xs, ys, marker="o", label=label,
                color=COLOURS.get(key[0]) if len(key) == 1 else None)
    ax.set_xlabel(args.x)
    ax.set_ylabel(f"{args.metric} ({unit})" if unit else args.metric)
    if "model" in header:
        ax.set_title(f"{args.model}, {args.category}", fontsize=9)
    else:
        ax.set_title("mean over scenes", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp = args.out + ".tmp.png"
    fig.savefig(tmp, metadata={"Software": None})
    plt.close(fig)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
