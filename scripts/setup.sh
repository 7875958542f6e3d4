#!/usr/bin/env bash
# Sets up modelseg on Debian 12: installs the build dependencies from Debian's packages
# (non-interactive, idempotent) and builds a Release build into build/.
#   scripts/setup.sh            install (as root, or through sudo) and build
#   SKIP_APT=1 scripts/setup.sh build only
#   MODELSEG_FUZZ_PACKAGES=1 scripts/setup.sh   also clang and libFuzzer's runtime, for
#                                               scripts/fuzz.sh (the sanitizer build,
#                                               scripts/test_sanitize.sh, needs nothing extra)
#   MODELSEG_MEMCHECK_PACKAGES=1 scripts/setup.sh   also valgrind, for scripts/memcheck.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ccache pkg-config git
  libpcl-dev libeigen3-dev nlohmann-json3-dev libassimp-dev libcli11-dev libfmt-dev
  libssl-dev libpng-dev libglu1-mesa-dev libembree-dev libbullet-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-contrib-dev libopencv-dev
  python3 python3-matplotlib python3-yaml
)
if [[ "${MODELSEG_FUZZ_PACKAGES:-0}" == 1 ]]; then
  packages+=(clang libclang-rt-14-dev)
fi
if [[ "${MODELSEG_MEMCHECK_PACKAGES:-0}" == 1 ]]; then
  packages+=(valgrind)
fi

if [[ "${SKIP_APT:-0}" != 1 ]]; then
  missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}" >&2
    sudo_cmd=()
    if [[ $(id -u) != 0 ]]; then
      command -v sudo >/dev/null || { echo "setup: need root or sudo to install packages" >&2; exit 1; }
      sudo_cmd=(sudo)
    fi
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -q
    "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    echo "setup: all Debian packages present" >&2
  fi
fi

jobs="${JOBS:-$(nproc)}"
# ccache: paths relative to the checkout, so work trees and clones share compiled objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$here/build" -j "$jobs"
echo "setup: built $here/build/modelseg" >&2
