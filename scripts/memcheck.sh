#!/usr/bin/env bash
# Runs `modelseg bench` under valgrind's memcheck on one small scene with both methods
# (point-based and segment-based; the model-free segmentation runs inside segment-based) and
# fails on any memcheck error: an uninitialised value deciding a branch or reaching a system
# call, an invalid read or write, a bad free. Memcheck sees what the sanitizers do not: reads of
# uninitialised memory (MemorySanitizer would need every library rebuilt), e.g. the
# segment-based centroids once left uninitialised by std::map<id, Eigen::Vector3d>::operator[]
# (fixed in 37ca014), which made results depend on the heap's history.
#   scripts/memcheck.sh                      simple_01, the Release build in build/
#   SCENE=dense_01 scripts/memcheck.sh       another scene
#   METHODS=segment-based scripts/memcheck.sh   one method only (JSON list items, comma-separated)
#   MEMCHECK_ORIGINS=1 scripts/memcheck.sh   also where each uninitialised value came from
#                                            (--track-origins=yes, about twice as slow)
#   BUILD_DIR=build-debug scripts/memcheck.sh   another build (RelWithDebInfo gives line numbers)
# The model descriptor cache is warmed first by the same bench without valgrind (building the
# descriptors under memcheck would take hours), so valgrind runs the per-scene work only; the
# run under valgrind must also give the same results as the warm-up (same scores, same
# hypotheses). Takes a few minutes (memcheck is 20-50 times slower). Exit 3 on a memcheck error,
# 1 when the results differ, 2 on a usage problem. Package: valgrind
# (MODELSEG_MEMCHECK_PACKAGES=1 scripts/setup.sh installs it). Leaks are left to the sanitizer
# build (scripts/test_sanitize.sh, LeakSanitizer).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
scene="${SCENE:-simple_01}"
methods="${METHODS:-point-based,segment-based}"
methods_json="\"${methods//,/\", \"}\""
command -v valgrind >/dev/null || { echo "memcheck: valgrind not found (MODELSEG_MEMCHECK_PACKAGES=1 scripts/setup.sh)" >&2; exit 2; }
if [[ ! -x "$build/modelseg" ]]; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "${JOBS:-$(nproc)}" --target modelseg
fi
work="$(mktemp -d "${TMPDIR:-/tmp}/modelseg-memcheck.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# One thread: memcheck runs the threads one at a time anyway, and OpenMP's spinning workers only
# slow it down (results do not depend on the thread count).
cat >"$work/config.json" <<EOF
{"methods": [$methods_json], "scenes": ["$scene"], "figures": false, "threads": 1}
EOF
export OMP_WAIT_POLICY=passive

start=$(date +%s)
"$build/modelseg" bench --config "$work/config.json" --out "$work/warm" >"$work/warm.log" 2>&1 ||
  { cat "$work/warm.log" >&2; echo "memcheck: the warm-up bench failed" >&2; exit 2; }
warm=$(date +%s)

# The program starts itself again to set OMP_WAIT_POLICY when it is unset (src/apps/main.cpp);
# under valgrind that new process would run outside it, so the policy is set here.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
opts=(--tool=memcheck --error-exitcode=3 --leak-check=no --num-callers=30 --log-file="$work/valgrind.log")
[[ "${MEMCHECK_ORIGINS:-0}" == 1 ]] && opts+=(--track-origins=yes)
set +e
valgrind "${opts[@]}" "$build/modelseg" bench --config "$work/config.json" --out "$work/checked" \
  >"$work/checked.log" 2>&1
rc=$?
set -e
end=$(date +%s)
errors=$(grep -o 'ERROR SUMMARY: [0-9]*' "$work/valgrind.log" | tail -1 | grep -o '[0-9]*$' || echo "?")
echo "memcheck: $scene, warm-up $((warm - start)) s, under valgrind $((end - warm)) s, $errors errors" >&2
if ((rc != 0)); then
  [[ -n "${MEMCHECK_LOG:-}" ]] && cp "$work/valgrind.log" "$MEMCHECK_LOG"
  sed -n '/^==[0-9]*== [A-Z]/,$p' "$work/valgrind.log" | head -400 >&2
  tail -20 "$work/checked.log" >&2
  echo "memcheck: failed (exit $rc; MEMCHECK_LOG=FILE keeps valgrind's whole log)" >&2
  exit "$rc"
fi
# The per-scene records (scores, hypotheses, timings aside) must not change under valgrind.
python3 "$here/scripts/same_outputs.py" "$work/warm" "$work/checked" >&2 ||
  { echo "memcheck: results under valgrind differ from the warm-up run's" >&2; exit 1; }
echo "memcheck: no errors" >&2
