#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, -DMODELSEG_FUZZ=ON, ASan + UBSan) into build-fuzz/
# and runs each for a bounded time.
#   scripts/fuzz.sh            60 s per target
#   scripts/fuzz.sh 3600       an hour per target
#   TARGETS="fuzz_config fuzz_results" scripts/fuzz.sh 30   only these targets
#   FUZZ_TIMEOUT=600 scripts/fuzz.sh 3600   seconds one input may take (default 25; libFuzzer
#                                           counts wall time, so raise it under nice -n 19 on a
#                                           busy machine, where a 7 ms input can wait 30 s)
#   FUZZ_SEED=1 FUZZ_RUNS=2000 scripts/fuzz.sh 60   a reproducible run (CI): libFuzzer's seed
#                                           fixed and at most 2000 inputs per target, so a run
#                                           is the same sequence of inputs on any machine (a slow
#                                           machine may stop early at the time limit: a prefix)
# Seed corpora are made at run time from the repository's files (scenes, models, ground truth,
# configs, results) plus the small hand-made seeds in fuzz/seeds/, into build-fuzz/corpus/
# (git-ignored), where libFuzzer also keeps what it finds. A crash is saved as
# build-fuzz/crashes/<target>/crash-*; make it a regression test (README "Reliability").
# Exit code 1 when any target found a crash. Packages: clang libclang-rt-14-dev
# (MODELSEG_FUZZ_PACKAGES=1 scripts/setup.sh installs them).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
jobs="${JOBS:-$(nproc)}"
build="${BUILD_DIR:-$here/build-fuzz}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (MODELSEG_FUZZ_PACKAGES=1 scripts/setup.sh)" >&2; exit 2; }

all_targets=(fuzz_pcd_scene fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_obj fuzz_models_json fuzz_groundtruth
             fuzz_config fuzz_results fuzz_label_png fuzz_bop_import fuzz_sweep_grid)
read -r -a targets <<< "${TARGETS:-${all_targets[*]}}"

CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMODELSEG_FUZZ=ON \
  -DMODELSEG_BUILD_TESTS=OFF -DMODELSEG_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

# Seed corpora from the repository's own files.
seeds() {
  case "$1" in
    fuzz_pcd_scene) ls "$here"/scenes/simple/simple_01.pcd "$here"/scenes/clutter/clutter_01.pcd ;;
    fuzz_mesh_ply) ls "$here"/models/*.ply "$here"/fuzz/known_crashes/*.ply ;;
    fuzz_mesh_stl) ls "$here"/fuzz/known_crashes/*.stl ;;
    fuzz_models_json) ls "$here"/models/models.json ;;
    fuzz_groundtruth) ls "$here"/groundtruth/*.json ;;
    fuzz_config) ls "$here"/benchmarks/*.json ;;
    fuzz_results) ls "$here"/results/reference-ci/results.json "$here"/results/reference-ci/scenes/*.json | head -8 ;;
    fuzz_label_png) ls "$here"/groundtruth/*.labels.png | head -6 ;;
    fuzz_sweep_grid) ls "$here"/benchmarks/sweeps/*.json ;;
  esac
  [[ -d "$here/fuzz/seeds/$1" ]] && find "$here/fuzz/seeds/$1" -type f
  true
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
failed=0
printf "%-18s %10s %12s %8s\n" target seconds executions crashes >&2
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  crashes="$build/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  while read -r f; do [[ -n "$f" ]] && cp -n "$f" "$corpus/" ; done < <(seeds "$t")
  log="$build/crashes/$t.log"
  # Only this run's artifacts count: older ones (already regression tests) stay for reference.
  marker="$crashes/.run-start"
  touch "$marker"
  # -rss_limit_mb: an input that makes a reader allocate gigabytes is a finding too.
  set +e
  t0=$(date +%s)
  extra=()
  [[ -n "${FUZZ_SEED:-}" ]] && extra+=(-seed="$FUZZ_SEED")
  [[ -n "${FUZZ_RUNS:-}" ]] && extra+=(-runs="$FUZZ_RUNS")
  "$build/$t" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-25}" -rss_limit_mb=2560 -print_final_stats=1 \
    "${extra[@]}" -artifact_prefix="$crashes/" "$corpus" >"$log" 2>&1
  rc=$?
  ran=$(($(date +%s) - t0))  # less than asked when the target stopped at a finding
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  # Findings only: libFuzzer also saves slow-unit-* (an input over 10 s, e.g. a large scene on a
  # loaded machine), which is not one.
  n=$(find "$crashes" -type f -newer "$marker" \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf "%-18s %10s %12s %8s\n" "$t" "$ran" "$execs" "$n" >&2
  if ((rc != 0 || n > 0)); then failed=1; echo "fuzz: $t: see $log and $crashes/" >&2; fi
done
exit $failed
