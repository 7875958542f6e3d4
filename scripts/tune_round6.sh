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
scripts/tuning_summary.py "$work" results/tuning/round6 "Tuning round 6 (validation split)" \
  patch_restriction free_space free_space_point_based combined validation_patch_restriction validation_combined
