#!/usr/bin/env bash
# Runs one libFuzzer target under valgrind: built without ASan/UBSan (-DMODELSEG_FUZZ_SANITIZE=OFF,
# into build-fuzz-valgrind/), so that memcheck sees every read and write, also inside the
# libraries ASan does not instrument (PCL's PCD/PLY readers, assimp). libFuzzer's coverage still
# guides the mutation through the project's own readers. It starts from scripts/fuzz.sh's corpus
# (build-fuzz/corpus/<target>, run that first) and stops at the first valgrind error, which it
# prints, and copies the input that caused it to build-fuzz-valgrind/crashes/<target>/ (valgrind
# stops the process before libFuzzer can save it; the target's own copy of the input, in its
# scratch folder $MODELSEG_FUZZ_SCRATCH = build-fuzz-valgrind/scratch/<target>/, is still there).
#   scripts/fuzz_valgrind.sh fuzz_pcd_scene 3600     an hour (about 250 inputs a second)
#   ONLY_PLY=1 scripts/fuzz_valgrind.sh fuzz_pcd_scene 600   start from the corpus's PLY inputs only
# Exit code 1 when valgrind reported an error. Packages: MODELSEG_FUZZ_PACKAGES=1 and
# MODELSEG_MEMCHECK_PACKAGES=1 scripts/setup.sh (clang, libclang-rt-14-dev, valgrind).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
target="${1:?usage: scripts/fuzz_valgrind.sh TARGET [SECONDS]}"
seconds="${2:-600}"
build="${BUILD_DIR:-$here/build-fuzz-valgrind}"
command -v valgrind >/dev/null || { echo "fuzz_valgrind: valgrind not found (MODELSEG_MEMCHECK_PACKAGES=1 scripts/setup.sh)" >&2; exit 2; }
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMODELSEG_FUZZ=ON \
  -DMODELSEG_FUZZ_SANITIZE=OFF -DMODELSEG_BUILD_TESTS=OFF -DMODELSEG_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target "$target"

seed="$build/seed/$target"
rm -rf "$seed" && mkdir -p "$seed" "$build/corpus/$target" "$build/crashes/$target"
for f in "$here/build-fuzz/corpus/$target"/*; do
  [[ -f "$f" ]] || continue
  [[ -n "${ONLY_PLY:-}" ]] && ! head -c 3 "$f" | grep -qi '^ply' && continue
  cp "$f" "$seed/"
done
log="$build/crashes/$target.log"
scratch="$build/scratch/$target"
rm -rf "$scratch" && mkdir -p "$scratch"
export MODELSEG_FUZZ_SCRATCH="$scratch"
rc=0
timeout --signal=INT "$((seconds + 120))" valgrind -q --error-exitcode=3 --exit-on-first-error=yes \
  "$build/$target" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -rss_limit_mb=0 -timeout=120 \
  -artifact_prefix="$build/crashes/$target/" "$build/corpus/$target" "$seed" >"$log" 2>&1 || rc=$?
runs=$(grep -oE '^Done [0-9]+ runs' "$log" | grep -oE '[0-9]+' || true)
[[ -n "$runs" ]] || runs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
echo "fuzz_valgrind: $target: ${runs:-0} executions, exit $rc (log $log)" >&2
if ((rc == 3)); then
  grep -B2 -A30 -m1 -E 'Invalid (read|write)|uninitialised|Invalid free|Mismatched free' "$log" >&2 || true
  for input in "$scratch"/*; do
    [[ -f "$input" ]] || continue
    kept="$build/crashes/$target/valgrind-$(sha1sum "$input" | cut -c1-40)"
    cp "$input" "$kept"
    echo "fuzz_valgrind: the input: $kept" >&2
  done
  exit 1
fi
exit 0
