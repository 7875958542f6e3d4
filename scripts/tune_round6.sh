#!/usr/bin/env bash
# Round 6 of the tuning study (issue 27: recognition under occlusion), on the validation split:
# renders the split, runs the grids of benchmarks/tuning/round6/ with `modelseg sweep --resume`
# into build/tuning/round6/<grid>/, and writes results/tuning/round6/: each grid's tables and
# summary.json / summary.md, every setting's rates per category, precision, wrong accepted poses
# in the assembled scenes, the failure attribution by stage and the median CPU a scene.
#   scripts/tune_round6.sh            the 12 tuning scenes: patch_restriction (segment-based),
#                                     free_space (both methods), free_space_point_based, combined
#                                     (segment-based: ICP partners with the free-space test)
#   scripts/tune_round6.sh validation the chosen settings on all 24 validation scenes (the
#                                     tuning scenes' records are reused: copy the tuning folders
#                                     first, as below)
# The base configurations pin the keys round 6 added to their values before it (ICP on the
# whole scene, no free-space test), so that the grids measure against the round-5 defaults.
# CPU times compare only between the settings of one sweep (they ran in turn, scene by scene).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
case "${1:-tuning}" in tuning|validation) ;; *) echo "usage: scripts/tune_round6.sh [tuning|validation]" >&2; exit 2 ;; esac
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round6"
work="build/tuning/round6"
scripts/make_validation.sh
sweep() {  # base grid [output name]
  "$bin" sweep --config "$grids/$1.json" --grid "$grids/$2.json" --out "$work/${3:-$2}" --resume
}
case "${1:-tuning}" in
  tuning)
    sweep base_segment_based patch_restriction
    sweep base free_space
    sweep base_point_based free_space_point_based
    sweep base_segment_based combined ;;
  validation)
    for pair in patch_restriction:validation_patch_restriction combined:validation_combined; do
      mkdir -p "$work/${pair#*:}"
      for d in "$work/${pair%%:*}"/*/; do [ -d "$work/${pair#*:}/$(basename "$d")" ] || cp -r "$d" "$work/${pair#*:}/"; done
    done
    sweep validation_segment_based patch_restriction_chosen validation_patch_restriction
    sweep validation_segment_based combined validation_combined ;;
esac
/usr/bin/python3 - "$work" results/tuning/round6 <<'PY'
import csv, json, os, shutil, statistics, sys
work, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
order = ["patch_restriction", "free_space", "free_space_point_based", "combined",
         "validation_patch_restriction", "validation_combined"]
cats = ["simple", "dense", "clutter", "assembled"]
summary, md = [], ["# Tuning round 6 (validation split)", ""]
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
print(f"tune_round6: {len(summary)} rows, {out}/summary.json, {out}/summary.md")
PY
