#!/usr/bin/env bash
# Round 10 of the tuning study (the verification's inlier distance, for every method; the
# segment-based method's free-space test, ICP iterations, seeds, relaxed thresholds and the
# interpenetration test beside it),
# on the whole validation split: renders the split, runs the grids of benchmarks/tuning/round10/
# with `modelseg sweep --resume` into build/tuning/round10/<grid>/ and writes results/tuning/round10/
# (summary.json, summary.md and the grids' CSVs; scripts/tuning_summary.py). Every setting states
# the round's keys, so the grids give the same configurations at any later default; CPU times
# compare only between the settings of one sweep.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round10"
work="build/tuning/round10"
scripts/make_validation.sh
for grid in seg_verification seg_patches seg_interpenetration; do
  "$bin" sweep --config "$grids/validation.json" --grid "$grids/$grid.json" --out "$work/$grid" --resume
done
"$bin" sweep --config "$grids/point_based_ppf.json" --grid "$grids/point_based_ppf_inlier.json" \
  --out "$work/point_based_ppf_inlier" --resume
scripts/tuning_summary.py "$work" results/tuning/round10 "Tuning round 10 (validation split, 24 scenes)" \
  seg_verification seg_patches seg_interpenetration point_based_ppf_inlier
