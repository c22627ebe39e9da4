#!/usr/bin/env bash
# mortonplan setup: installs missing Debian packages, builds, then runs the main job or the tests.
#   scripts/setup.sh          install + Release build + `mortonplan demo` (the quick start)
#   scripts/setup.sh test     install + Release build + every test (ctest); what .ci/run runs
# Environment: BUILD_DIR (default build/release), JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-demo}"
case "$mode" in demo|test) ;; *) echo "setup.sh: unknown mode '$mode' (expected demo or test)" >&2; exit 2 ;; esac

packages=(build-essential cmake pkg-config libnanoflann-dev libpugixml-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev valgrind libompl-dev python3 python3-matplotlib libxml2-utils)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup.sh: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build="${BUILD_DIR:-build/release}"
jobs="${JOBS:-$(nproc)}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$jobs"

if [ "$mode" = demo ]; then
  "$build/mortonplan" demo
else
  ctest --test-dir "$build" --output-on-failure -j "$jobs"
fi
