#!/usr/bin/python3
"""Prints the README's results tables from a reference run: recognition rate per model beside the
paper's Table 1, and per method the categories, BOP AR, boundary F and CPU seconds per scene.
tests/scripts/test_readme_results.py checks that README.md holds exactly this output.

Usage: readme_results.py [RESULTS_DIR (results/reference)] [PAPER_JSON (../shared/paper/paper_results.json)]
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CATEGORIES = ("simple", "dense", "clutter", "assembled")


def tables(results, paper):
    rate = results["recognition_rate"]
    methods = [m for m in results["methods"] if m in rate]
    in_paper = [m for m in methods if m in paper.get("table1", {})]
    head = ["model"]
    for m in methods:
        head += [m] + (["paper"] if m in in_paper else [])
    lines = ["| " + " | ".join(head) + " |", "| --- |" + " ---: |" * (len(head) - 1)]
    for model in results["models"] + ["average"]:
        cells = [model]
        for m in methods:
            cells.append("%.2f" % rate[m][model]["all"])
            if m in in_paper:
                cells.append("%.2f" % paper["table1"][m][model])
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "| method | " + " | ".join(CATEGORIES) + " | average | BOP AR | boundary F | CPU s / scene |",
              "| --- |" + " ---: |" * (len(CATEGORIES) + 4)]
    for m in methods:
        avg = rate[m]["average"]
        bop = results["bop"][m]["all"]["ar"]
        cells = [m] + ["%.2f" % avg[c] for c in CATEGORIES] + [
            "%.2f" % avg["all"], "%.2f" % (100 * bop) if bop is not None else "",
            "%.3f" % results["segmentation"][m]["all"]["boundary_f"],
            "%.2f" % results["timing"][m]["total"]["cpu_s"]]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main():
    res = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "results", "reference")
    pap = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "..", "shared", "paper", "paper_results.json")
    with open(os.path.join(res, "results.json")) as f:
        results = json.load(f)
    paper = {}
    if os.path.exists(pap):
        with open(pap) as f:
            paper = json.load(f)
    sys.stdout.write(tables(results, paper))


if __name__ == "__main__":
    main()
