#!/usr/bin/python3
"""Figure-6-style grouped bar chart of a modelseg benchmark run.

Reads DIR/figure6.csv (method,model,category,measured[,paper,difference],unit; percent) and
writes a PNG: one panel per category, one group of bars per model, one bar per method, with the
paper's numbers as hatched bars beside each measured one when the CSV has them.

Usage: plot_figure6.py FIGURE6_CSV OUT_PNG
Needs Debian's python3-matplotlib (run with /usr/bin/python3). Output bytes are reproducible
(no timestamps in the PNG metadata).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"point-based": "#4477aa", "segment-based": "#ee6677", "ppf": "#228833", "ppf-opencv": "#ccbb44"}
FALLBACK = ["#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb"]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and "measured" not in rows[0]:
        raise SystemExit(f"{path}: not a figure6.csv (no 'measured' column)")
    return rows


def ordered(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def number(s):
    return float(s) if s not in ("", None) else None


def main(argv):
    if len(argv) != 3:
        raise SystemExit(__doc__)
    rows = read(argv[1])
    has_paper = bool(rows) and "paper" in rows[0]
    methods = ordered(r["method"] for r in rows)
    models = ordered(r["model"] for r in rows)
    categories = ordered(r["category"] for r in rows)
    value = {(r["method"], r["model"], r["category"]): r for r in rows}

    fig, axes = plt.subplots(len(categories) or 1, 1, figsize=(10, 2.6 * max(1, len(categories))),
                             sharex=True, squeeze=False)
    series = [(m, False) for m in methods]
    if has_paper:
        # Hatched paper bars only for the methods the paper reports (not ppf).
        in_paper = {r["method"] for r in rows if number(r.get("paper")) is not None}
        series = [s for m in methods for s in ((m, False), (m, True)) if not s[1] or m in in_paper]
    width = 0.8 / max(1, len(series))
    for ax, cat in zip(axes[:, 0], categories):
        for k, (method, paper) in enumerate(series):
            colour = COLOURS.get(method, FALLBACK[methods.index(method) % len(FALLBACK)])
            xs, hs = [], []
            for i, model in enumerate(models):
                r = value.get((method, model, cat))
                v = number(r["paper" if paper else "measured"]) if r else None
                if v is not None:
                    xs.append(i - 0.4 + width * (k + 0.5))
                    hs.append(v)
            label = f"{method} (paper)" if paper else method
            ax.bar(xs, hs, width, color="white" if paper else colour, edgecolor=colour,
                   hatch="///" if paper else None, label=label, linewidth=1.0)
        ax.set_ylim(0, 105)
        ax.set_ylabel("recognition %")
        ax.set_title(cat, loc="left", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[-1, 0].set_xticks(range(len(models)))
    axes[-1, 0].set_xticklabels(models, rotation=20)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, ncol=max(1, len(series)), fontsize=8, loc="upper center",
               bbox_to_anchor=(0.5, 0.965), frameon=False)
    fig.suptitle("Recognition rate per model and category (paper Figure 6)"
                 + ("" if has_paper else " - paper numbers not available"))
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(argv[2], format="png", dpi=100, metadata={"Software": None})


if __name__ == "__main__":
    main(sys.argv)
