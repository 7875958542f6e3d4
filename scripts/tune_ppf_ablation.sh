#!/usr/bin/env bash
# The project's ppf on the whole validation split (24 scenes, ppf only): the re-scoring of its
# clusters before the cut to max_clusters (benchmarks/tuning/ppf/rescore.json, one sweep), and
# what each of its differences from OpenCV's detector is worth, one switched off (or, for
# neighbour voting, on) at a time (benchmarks/tuning/ppf/ablation/<name>.json, one sweep per
# row, so that every finished row covers the whole split; `opencv` runs ppf-opencv at its
# defaults); benchmarks/tuning/ppf/combination.json, the re-scoring with the key cap off.
# Outputs under build/tuning/ppf_score/; the table (found %, instances at least 0.9
# visible found, precision, median CPU s per scene) by scripts/ppf_summary.py into
# results/tuning/ppf_score/. CPU times compare only between runs of one session.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${MODELSEG_BIN:-build/modelseg}"
grids="benchmarks/tuning/ppf"
work="build/tuning/ppf_score"
rows="${PPF_ABLATION_ROWS-opencv max_clusters_16 neighbour_margin single_vote_off symmetric_off normal_angle_off reference_fraction key_cap_off max_clusters_all}"
scripts/make_validation.sh
"$bin" sweep --config "$grids/validation.json" --grid "$grids/rescore.json" --out "$work/rescore" --resume
"$bin" sweep --config "$grids/validation.json" --grid "$grids/combination.json" --out "$work/combination" --resume
dirs=("$work/rescore" "$work/combination")
for row in $rows; do
  config="$grids/validation.json"
  [ "$row" = opencv ] && config="$grids/validation_opencv.json"
  "$bin" sweep --config "$config" --grid "$grids/ablation/$row.json" --out "$work/$row" --resume
  dirs+=("$work/$row")
done
mkdir -p results/tuning/ppf_score
scripts/ppf_summary.py --json results/tuning/ppf_score/summary.json "${dirs[@]}" | tee results/tuning/ppf_score/summary.md
