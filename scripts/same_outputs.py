#!/usr/bin/python3
"""Checks that two modelseg output folders hold the same results (e.g. a merged sharded run and
a single-process one): every CSV and PNG byte for byte, every JSON equal once the blocks that
differ between runs (run, timing, timings, scoring, scoring_share) are dropped. report.md and
the timing tables are skipped. Exit 0 when equal, 1 with the differences listed.

Usage: same_outputs.py EXPECTED_DIR ACTUAL_DIR
"""
import json
import os
import sys

SKIP = {"report.md", "timings.csv", "sweep_timings.csv", "shard.json"}
VOLATILE = ("run", "timing", "timings", "scoring", "scoring_share")


def stable(j):
    if isinstance(j, dict):
        return {k: stable(v) for k, v in j.items() if k not in VOLATILE}
    if isinstance(j, list):
        return [stable(v) for v in j]
    return j


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    expected, actual = sys.argv[1:]
    problems, compared = [], 0
    for folder, _, files in os.walk(expected):
        for name in files:
            if name in SKIP or name.startswith("."):
                continue
            rel = os.path.relpath(os.path.join(folder, name), expected)
            other = os.path.join(actual, rel)
            if not os.path.exists(other):
                problems.append(f"{rel}: missing in {actual}")
                continue
            compared += 1
            if name.endswith(".json"):
                with open(os.path.join(expected, rel)) as a, open(other) as b:
                    same = stable(json.load(a)) == stable(json.load(b))
            else:
                with open(os.path.join(expected, rel), "rb") as a, open(other, "rb") as b:
                    same = a.read() == b.read()
            if not same:
                problems.append(f"{rel}: differs")
    if compared == 0:
        problems.append(f"{expected}: no files to compare")
    for p in problems:
        print(p)
    print(f"{compared} files compared, {len(problems)} problems")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
