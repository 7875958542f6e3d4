#!/usr/bin/env bash
# Round 5 of the tuning study (README "Round 5"), on the validation split: renders the split,
# runs the grids of benchmarks/tuning/round5/ with `modelseg sweep --resume` into
# build/tuning/round5/<grid>/, and writes results/tuning/round5/ (each grid's tables and
# summary.json: every setting's validation average recognition rate and median CPU a scene).
#   scripts/tune_round5.sh point-based     the shared grids (both methods alike) + the baseline's own
#   scripts/tune_round5.sh segment-based   the shared grids + the segment-based method's own
#   scripts/tune_round5.sh                 both
# The shared grids (matching, descriptors, fine) run both methods, since every setting applies
# to both alike; a second call reuses them (--resume).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
case "${1:-all}" in point-based|segment-based|all) ;; *) echo "usage: scripts/tune_round5.sh [point-based|segment-based]" >&2; exit 2 ;; esac
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round5"
work="build/tuning/round5"
scripts/make_validation.sh
sweep() {  # base grid
  "$bin" sweep --config "$grids/$1.json" --grid "$grids/$2.json" --out "$work/$2" --resume
}
sweep base matching
sweep base descriptors
sweep base fine
case "${1:-all}" in
  point-based|all)
    sweep base_point_based own_point_based
    sweep base_point_based own_fine_point_based
    sweep base_point_based edge_point_based ;;&
  segment-based|all)
    sweep base_segment_based shared_library
    sweep base_segment_based own_segment_based
    sweep base_segment_based own_fine_segment_based
    sweep base_segment_based edge_segment_based ;;
  *) ;;
esac
/usr/bin/python3 - "$work" results/tuning/round5 <<'PY'
import csv, json, os, shutil, statistics, sys
work, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
order = ["matching", "descriptors", "fine", "shared_library", "own_point_based", "own_segment_based",
         "own_fine_point_based", "own_fine_segment_based", "edge_point_based", "edge_segment_based"]
summary = []
for grid in order:
    d = os.path.join(work, grid)
    if not os.path.exists(os.path.join(d, "sweep.json")):
        continue
    sweep = json.load(open(os.path.join(d, "sweep.json")))
    cpu = {}
    for r in csv.DictReader(open(os.path.join(d, "sweep_timings.csv"))):
        if r["stage"] == "total" and r["metric"] == "cpu_s":
            cpu.setdefault((r["setting"], r["method"]), []).append(float(r["value"]))
    for s in sweep["settings"]:
        rates = s["average_recognition_rate"]
        summary.append({"sweep": grid, "overrides": s["overrides"], "average_recognition_rate": rates,
                        "median_cpu_s_per_scene": {m: round(statistics.median(cpu[(s["hash"], m)]), 2) for m in rates}})
    for f in ("sweep_recognition.csv", "sweep_timings.csv"):
        shutil.copy(os.path.join(d, f), os.path.join(out, f"{grid}_{f}"))
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
    f.write("\n")
print(f"tune_round5: {len(summary)} settings, {out}/summary.json")
PY
