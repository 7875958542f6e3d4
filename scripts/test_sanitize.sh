#!/usr/bin/env bash
# Builds modelseg with AddressSanitizer + UndefinedBehaviorSanitizer into build-sanitize/
# (-DMODELSEG_SANITIZE=ON, RelWithDebInfo) and runs the whole test suite under it. Any sanitizer
# report fails the test that caused it (-fno-sanitize-recover=all, halt_on_error).
#   scripts/test_sanitize.sh                 build and run every test
#   scripts/test_sanitize.sh -R Reliability  extra arguments go to ctest
#   PROGRAMS="test_core test_models" scripts/test_sanitize.sh
#       build and run one test program at a time, in this order (results come as each program
#       is built: on a busy 2-core machine the whole build takes hours); a CLI test needs
#       `modelseg`, so list it before the programs whose tests run it (test_bench); extra
#       arguments then go to each program (--gtest_filter=...)
# Packages: the default ones (scripts/setup.sh); gcc's libasan/libubsan come with build-essential.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${JOBS:-$(nproc)}"
build="${BUILD_DIR:-$here/build-sanitize}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
if [[ -z "${MODELSEG_REALDATA:-}" && -d "$here/../shared/realdata" ]]; then
  export MODELSEG_REALDATA="$(cd "$here/../shared/realdata" && pwd)"
fi
# Leak checking stays on; the suppressions name leaks inside system libraries, not the project's.
# alloc_dealloc_mismatch=0: Debian's PCL itself allocates Eigen-aligned objects with malloc
# (EIGEN_MAKE_ALIGNED_OPERATOR_NEW) and releases them through std::shared_ptr's operator delete
# (seen in GeometricConsistencyGrouping, libpcl_keypoints); not the project's code.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0:alloc_dealloc_mismatch=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/scripts/lsan.supp:print_suppressions=0}"
start=$(date +%s)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMODELSEG_SANITIZE=ON -DMODELSEG_BUILD_BENCHMARKS=OFF
if [[ -n "${PROGRAMS:-}" ]]; then
  export MODELSEG_BINARY="$build/modelseg"
  failed=0
  for p in $PROGRAMS; do
    t0=$(date +%s)
    cmake --build "$build" -j "$jobs" --target "$p"
    t1=$(date +%s)
    rc=0
    [[ "$p" == modelseg ]] || "$build/$p" "$@" || rc=$?
    ((rc == 0)) || failed=1
    echo "test_sanitize: $p: build $((t1 - t0)) s, run $(($(date +%s) - t1)) s, exit $rc" >&2
  done
  exit $failed
fi
cmake --build "$build" -j "$jobs"
built=$(date +%s)
# Tests get more time: ASan makes the suite about 2-3 times slower.
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 3000 "$@"
end=$(date +%s)
echo "test_sanitize: build $((built - start)) s, tests $((end - built)) s" >&2
