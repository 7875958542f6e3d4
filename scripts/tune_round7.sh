#!/usr/bin/env bash
# Round 7 of the tuning study (issue 27: recognition under occlusion), on the whole validation
# split: renders the split, runs the grids of benchmarks/tuning/round7/ with `modelseg sweep
# --resume` into build/tuning/round7/<grid>/, and writes results/tuning/round7/ (summary.json,
# summary.md and each grid's CSVs; scripts/tuning_summary.py). The base configuration is today's
# defaults on the segment-based method; CPU times compare only between the settings of one sweep.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round7"
work="build/tuning/round7"
scripts/make_validation.sh
for grid in remnant_patch compete; do
  "$bin" sweep --config "$grids/validation_segment_based.json" --grid "$grids/$grid.json" --out "$work/$grid" --resume
done
scripts/tuning_summary.py "$work" results/tuning/round7 "Tuning round 7 (validation split, 24 scenes)" remnant_patch compete
