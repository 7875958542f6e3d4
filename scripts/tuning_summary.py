#!/usr/bin/python3
"""Summarises the sweeps of a tuning round: for each grid folder WORK/GRID (a `modelseg sweep`
output), every setting's recognition rate per category, precision, wrong accepted poses in the
assembled scenes, median CPU seconds per scene and the failure attribution, into OUT/summary.json
and OUT/summary.md, and copies each grid's sweep CSVs to OUT/GRID_*.csv. Grids not yet run are
skipped.

Usage: tuning_summary.py WORK OUT TITLE GRID [GRID ...]
"""
import csv, json, os, shutil, statistics, sys
if len(sys.argv) < 5:
    sys.exit(__doc__)
work, out, title, order = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
os.makedirs(out, exist_ok=True)
cats = ["simple", "dense", "clutter", "assembled"]
summary, md = [], [f"# {title}", ""]
for grid in order:
    d = os.path.join(work, grid)
    if not os.path.exists(os.path.join(d, "sweep.json")):
        continue
    sweep = json.load(open(os.path.join(d, "sweep.json")))
    cpu = {}
    for r in csv.DictReader(open(os.path.join(d, "sweep_timings.csv"))):
        if r["stage"] == "total" and r["metric"] == "cpu_s":
            cpu.setdefault((r["setting"], r["method"]), []).append(float(r["value"]))
    md += [f"## {grid}", "",
           "| setting | method | " + " | ".join(cats) + " | all | precision | wrong poses (assembled) | CPU median s | attribution (all categories) |",
           "|---|---|" + "---:|" * (len(cats) + 4) + "---|"]
    for s in sweep["settings"]:
        res = json.load(open(os.path.join(d, s["hash"], "results.json")))
        for m in res["methods"]:
            if m == "model-free":
                continue
            rate = res["recognition_rate"][m]["average"]
            att = res["attribution"][m]["all"]
            row = {"sweep": grid, "overrides": s["overrides"], "method": m,
                   "recognition_rate": {c: round(rate.get(c, 0.0), 2) for c in cats + ["all"]},
                   "precision": round(res["detection"][m]["all"]["precision"], 3),
                   "wrong_pose_accepted_assembled": att.get("assembled", {}).get("wrong_pose_accepted", 0),
                   "attribution": att.get("all", {}),
                   "attribution_by_category": {c: att.get(c, {}) for c in cats},
                   "wrong_pose_criteria": res.get("attribution_wrong_pose_criteria", {}).get(m, {}).get("all", {}),
                   "rejected_criteria": res.get("attribution_criteria", {}).get(m, {}).get("all", {}),
                   "median_cpu_s_per_scene": round(statistics.median(cpu[(s["hash"], m)]), 2)}
            summary.append(row)
            stages = ", ".join(f"{k} {v}" for k, v in sorted(row["attribution"].items()))
            md.append(f"| `{json.dumps(s['overrides'], separators=(',', ':'))}` | {m} | "
                      + " | ".join(f"{row['recognition_rate'][c]:.2f}" for c in cats + ["all"])
                      + f" | {row['precision']:.3f} | {row['wrong_pose_accepted_assembled']} | "
                      f"{row['median_cpu_s_per_scene']:.2f} | {stages} |")
    md.append("")
    for f in ("sweep_recognition.csv", "sweep_timings.csv"):
        shutil.copy(os.path.join(d, f), os.path.join(out, f"{grid}_{f}"))
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
    f.write("\n")
with open(os.path.join(out, "summary.md"), "w") as f:
    f.write("\n".join(md) + "\n")
print(f"tuning_summary: {len(summary)} rows, {out}/summary.json, {out}/summary.md")
