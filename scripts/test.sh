#!/usr/bin/env bash
# Builds (incrementally) and runs the test suite. Tests on real Kinect data read
# $MODELSEG_REALDATA (the shared realdata folder) and skip with a message where it is unset.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${JOBS:-$(nproc)}"
# ccache: paths relative to the checkout, so work trees and clones share compiled objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
# Real Kinect data for tests: the shared folder beside the checkout, unless set already.
if [[ -z "${MODELSEG_REALDATA:-}" && -d "$here/../shared/realdata" ]]; then
  export MODELSEG_REALDATA="$(cd "$here/../shared/realdata" && pwd)"
fi
[[ -d "$here/build" ]] || cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$here/build" -j "$jobs"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" "$@"
