#!/usr/bin/env bash
# Round 9 of the tuning study (recognition under occlusion: occlusion-aware ICP for every method,
# a point pair fallback for the segment-based method's small patches), on the whole validation
# split: renders the split, runs the grids of benchmarks/tuning/round9/ with `modelseg sweep
# --resume` into build/tuning/round9/<grid>/ and writes results/tuning/round9/ (summary.json,
# summary.md and the grids' CSVs; scripts/tuning_summary.py). The settings are the defaults of
# the round before, so a grid's first setting is the reference; CPU times compare only between
# the settings of one sweep.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round9"
work="build/tuning/round9"
scripts/make_validation.sh
"$bin" sweep --config "$grids/validation.json" --grid "$grids/patch_point_pairs.json" --out "$work/patch_point_pairs" --resume
for grid in icp_occlusion icp_variants; do
  "$bin" sweep --config "$grids/validation_all.json" --grid "$grids/$grid.json" --out "$work/$grid" --resume
done
scripts/tuning_summary.py "$work" results/tuning/round9 "Tuning round 9 (validation split, 24 scenes)" \
  patch_point_pairs icp_occlusion icp_variants
