#!/usr/bin/env bash
# Round 8 of the tuning study (recognition under occlusion: a second descriptor scale for the
# small parts), on the whole validation split: renders the split, runs the grid of
# benchmarks/tuning/round8/ with `modelseg sweep --resume` into build/tuning/round8/<grid>/ for
# both SHOT methods (they share the model library, so the setting is theirs together), and
# writes results/tuning/round8/ (summary.json, summary.md and the grid's CSVs;
# scripts/tuning_summary.py). CPU times compare only between the settings of one sweep.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/round8"
work="build/tuning/round8"
scripts/make_validation.sh
for grid in descriptor_scale; do
  "$bin" sweep --config "$grids/validation_both.json" --grid "$grids/$grid.json" --out "$work/$grid" --resume
done
scripts/tuning_summary.py "$work" results/tuning/round8 "Tuning round 8 (validation split, 24 scenes)" descriptor_scale
