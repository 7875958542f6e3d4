#!/usr/bin/python3
"""Summarises `modelseg sweep` folders of the point pair methods (ppf, ppf-opencv) on the
validation split: per setting and method the recognition rate (all categories), the instances at
least 0.9 visible that were found (instances.csv), precision and median CPU seconds per scene,
as a Markdown table on stdout and, with --json FILE, as JSON. Rows are in grid order; a setting
without results yet is skipped.

Usage: ppf_summary.py [--json FILE] SWEEP_DIR [SWEEP_DIR ...]
"""
import csv, json, os, statistics, sys

args = sys.argv[1:]
json_out = None
if len(args) >= 2 and args[0] == "--json":
    json_out, args = args[1], args[2:]
if not args:
    sys.exit(__doc__)
rows = []
for d in args:
    for s in json.load(open(os.path.join(d, "sweep.json")))["settings"]:
        sd = os.path.join(d, s["hash"])
        if not os.path.exists(os.path.join(sd, "results.json")):
            continue
        res = json.load(open(os.path.join(sd, "results.json")))
        visible, cpu = {}, {}
        for r in csv.DictReader(open(os.path.join(sd, "instances.csv"))):
            if r["metric"] == "visible_fraction" and float(r["value"]) >= 0.9:
                f, t = visible.get(r["method"], (0, 0))
                visible[r["method"]] = (f + (r["stage"] == "found"), t + 1)
        for r in csv.DictReader(open(os.path.join(sd, "timings.csv"))):  # per scene
            if r["stage"] == "total" and r["metric"] == "cpu_s":
                cpu.setdefault(r["method"], []).append(float(r["value"]))
        for m in res["methods"]:
            if m == "model-free":
                continue
            found, total = visible.get(m, (0, 0))
            rows.append({"sweep": os.path.basename(os.path.normpath(d)), "overrides": s["overrides"], "method": m,
                         "recognition_rate": round(res["recognition_rate"][m]["average"]["all"], 2),
                         "visible_0.9_found": found, "visible_0.9_total": total,
                         "precision": round(res["detection"][m]["all"]["precision"], 3),
                         "median_cpu_s_per_scene": round(statistics.median(cpu[m]), 2)})
print("| sweep | setting | method | found % | >= 0.9 visible found | precision | median CPU s / scene |")
print("|---|---|---|---:|---:|---:|---:|")
for r in rows:
    print(f"| {r['sweep']} | `{json.dumps(r['overrides'], separators=(',', ':'))}` | {r['method']} | "
          f"{r['recognition_rate']:.2f} | {r['visible_0.9_found']} / {r['visible_0.9_total']} | "
          f"{r['precision']:.3f} | {r['median_cpu_s_per_scene']:.2f} |")
if json_out:
    with open(json_out, "w") as f:
        json.dump(rows, f, indent=1)
        f.write("\n")
