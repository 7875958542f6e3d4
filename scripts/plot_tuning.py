#!/usr/bin/python3
"""Stage 1 of the tuning study: validation average recognition rate against the SHOT support
radius, one line per keypoint spacing, one panel per method; settings over the time budget
(median CPU s per scene, see scripts/tune.py) are drawn hollow.

Usage: plot_tuning.py STAGE1_DIR --out PNG     (STAGE1_DIR: build/tuning/stage1)
Needs Debian's python3-matplotlib (run with /usr/bin/python3). Writes a temporary file, then
renames it.
"""
import argparse
import importlib.util
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("tune", os.path.join(HERE, "tune.py"))
tune = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tune)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("stage1")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(os.path.join(a.stage1, "sweep.json")) as f:
        sweep = json.load(f)
    methods = ["point-based", "segment-based"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for ax, method in zip(axes, methods):
        lines = {}
        for c in tune.candidates(a.stage1, sweep, method):
            lib = c["overrides"]["library"]
            lines.setdefault(lib["keypoint_spacing"], []).append(
                (lib["descriptor"]["support_radius"], c["rate"], c["median_cpu_s"]))
        for spacing, pts in sorted(lines.items()):
            pts.sort()
            x = [p[0] * 1000 for p in pts]
            line, = ax.plot(x, [p[1] for p in pts], label="keypoints %g mm" % (spacing * 1000))
            for xi, (_, rate, cpu) in zip(x, pts):
                inside = cpu <= tune.BUDGET_CPU_S
                ax.plot([xi], [rate], "o", color=line.get_color(),
                        markerfacecolor=line.get_color() if inside else "white")
        ax.set_title(method)
        ax.set_xlabel("SHOT support radius (mm)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("validation recognition rate (%)")
    axes[1].legend(title="hollow: over the time budget", fontsize=8, title_fontsize=8)
    fig.tight_layout()
    tmp = a.out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
