#!/usr/bin/python3
"""The speed benchmark in one command: runs `modelseg bench` on a profile config (default
benchmarks/speed/default.json: 4 validation scenes, the paper's two methods), summarises the
time per scene of every method (median over scenes of wall and CPU seconds, and each stage's mean
CPU seconds, from the scene records) and prints it against a stored baseline summary as ratios,
one line per method. Machines are noisy: compare runs made one after the other on one machine.

Usage: speed.py [--config FILE] [--out DIR] [--baseline FILE] [--save-baseline] [--summary-only DIR]
  --baseline       the stored summary to compare with (default build/speed/baseline.json)
  --save-baseline  store this run's summary as the baseline (run once before a change)
  --summary-only   summarise an existing results folder, run nothing
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def summarise(results_dir):
    """{method: {"scenes", "wall_s", "cpu_s" (medians per scene), "stages": {stage: mean CPU s}}}."""
    per = {}
    scenes = os.path.join(results_dir, "scenes")
    for name in sorted(os.listdir(scenes)):
        if not name.endswith(".json"):
            continue
        with open(os.path.join(scenes, name)) as f:
            record = json.load(f)
        if not record.get("ok", True):
            continue
        m = per.setdefault(record["method"], {"wall": [], "cpu": [], "stages": {}})
        m["wall"].append(sum(t["wall_s"] for t in record["timings"]))
        m["cpu"].append(sum(t["cpu_s"] for t in record["timings"]))
        for t in record["timings"]:
            m["stages"].setdefault(t["stage"], []).append(t["cpu_s"])
    return {method: {"scenes": len(m["wall"]),
                     "wall_s": round(statistics.median(m["wall"]), 4),
                     "cpu_s": round(statistics.median(m["cpu"]), 4),
                     "stages": {s: round(sum(v) / len(m["wall"]), 4) for s, v in sorted(m["stages"].items())}}
            for method, m in per.items()}


def ratio(new, old):
    return f"{new / old:.2f}x" if old > 0 else "-"


def report(now, base):
    """One line per method: medians per scene and, with a baseline, their ratios and the stages
    that changed most."""
    lines = []
    for method, s in sorted(now.items()):
        line = f"{method}: {s['wall_s']:.2f} s wall, {s['cpu_s']:.2f} s CPU per scene (median of {s['scenes']})"
        b = (base or {}).get(method)
        if b:
            line += f"; against the baseline {ratio(s['wall_s'], b['wall_s'])} wall, {ratio(s['cpu_s'], b['cpu_s'])} CPU"
            moved = sorted(((s["stages"].get(k, 0.0) - b["stages"].get(k, 0.0), k) for k in set(s["stages"]) | set(b["stages"])),
                           key=lambda x: -abs(x[0]))
            parts = [f"{k} {b['stages'].get(k, 0.0):.2f} -> {s['stages'].get(k, 0.0):.2f}" for d, k in moved[:3] if abs(d) >= 0.005]
            if parts:
                line += " (CPU s: " + ", ".join(parts) + ")"
        lines.append(line)
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=os.path.join(ROOT, "benchmarks", "speed", "default.json"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "speed", "latest"))
    ap.add_argument("--baseline", default=os.path.join(ROOT, "build", "speed", "baseline.json"))
    ap.add_argument("--save-baseline", action="store_true")
    ap.add_argument("--summary-only", metavar="DIR")
    ap.add_argument("--binary", default=os.environ.get("MODELSEG_BIN", os.path.join(ROOT, "build", "modelseg")))
    args = ap.parse_args()
    if args.summary_only:
        results = args.summary_only
    else:
        subprocess.run([os.path.join(ROOT, "scripts", "make_validation.sh")], check=True, cwd=ROOT)
        if os.path.exists(os.path.join(args.out, "results.json")):
            shutil.rmtree(args.out)  # the previous speed run's folder (bench refuses to write over one)
        subprocess.run([args.binary, "bench", "--config", args.config, "--out", args.out],
                       check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        results = args.out
    now = summarise(results)
    base = None
    if os.path.exists(args.baseline) and not args.save_baseline:
        with open(args.baseline) as f:
            base = json.load(f)
    print(report(now, base))
    if args.save_baseline:
        os.makedirs(os.path.dirname(os.path.abspath(args.baseline)), exist_ok=True)
        tmp = args.baseline + ".tmp"
        with open(tmp, "w") as f:
            json.dump(now, f, indent=1)
            f.write("\n")
        os.replace(tmp, args.baseline)
        print(f"baseline stored: {args.baseline}")
    elif base is None:
        print(f"no baseline at {args.baseline}: run once with --save-baseline before a change")
    return 0


if __name__ == "__main__":
    sys.exit(main())
