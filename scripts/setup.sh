#!/usr/bin/env bash
# mortonplan setup: installs missing Debian packages, builds, then runs the main job or the tests.
#   scripts/setup.sh          install + Release build + the Python module into the system Python +
#                             `mortonplan demo` (the quick start)
#   scripts/setup.sh test     install + every check (what .ci/run runs), in this order:
#     1. Release build (build/release), then ctest: every test
#     2. sanitizer build (preset asan: clang-15, Debug, AddressSanitizer + UndefinedBehaviorSanitizer,
#        with the libFuzzer targets of fuzz/, build/asan), then `ctest --preset asan`: every test
#        but the labels valgrind, long, layering and format (docs/testing.md says why), including
#        a bounded run of each fuzz target (label fuzz, docs/reliability.md)
#     3. scripts/check-format.sh (clang-format over include/ src/ tests/ bench/ fuzz/ hw/), last so that it
#        never hides a test result
#     A failed step does not stop the later ones (a failed build skips its own tests); the summary
#     names what failed and the exit status is 1.
# Environment: BUILD_DIR (Release build, default build/release), JOBS (default nproc),
#   MORTONPLAN_SANITIZE=0 skips step 2, MORTONPLAN_FORMAT_CHECK=0 skips step 3.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-demo}"
case "$mode" in demo|test) ;; *) echo "setup.sh: unknown mode '$mode' (expected demo or test)" >&2; exit 2 ;; esac

packages=(build-essential cmake pkg-config libnanoflann-dev libkdtree++-dev libpugixml-dev nlohmann-json3-dev
  libcli11-dev libfcl-dev libgtest-dev libgmock-dev libbenchmark-dev valgrind libompl-dev python3 python3-matplotlib
  libxml2-utils clang-format clang-15 libfuzzer-15-dev python3-dev pybind11-dev python3-pybind11 python3-numpy
  python3-pytest dpkg-dev verilator yosys)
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
# The Python module into the system Python's dist-packages (under /usr/local), so that
# `python3 -c "import mortonplan"` works (docs/python.md).
if compgen -G "$build/python/mortonplan.*.so" >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo cmake --install "$build" --component python >/dev/null
  echo "setup.sh: Python module installed ($(/usr/bin/python3 -c 'import mortonplan; print(mortonplan.__file__)'))"
fi

if [ "$mode" = demo ]; then
  "$build/mortonplan" demo
  exit 0
fi

failed=()
step() {  # step NAME COMMAND...: runs it, timed, and records a failure
  local name="$1" start=$SECONDS
  shift
  echo "setup.sh: == $name"
  if "$@"; then
    echo "setup.sh: == $name: passed ($((SECONDS - start)) s)"
  else
    echo "setup.sh: == $name: FAILED ($((SECONDS - start)) s)"
    failed+=("$name")
    return 1
  fi
}

step "Release tests" ctest --test-dir "$build" --output-on-failure -j "$jobs" || true
if [ "${MORTONPLAN_SANITIZE:-1}" != 0 ]; then
  if step "sanitizer build" bash -c "cmake --preset asan >/dev/null && cmake --build --preset asan -j $jobs"; then
    step "sanitizer tests" ctest --preset asan -j "$jobs" || true
  fi
else
  echo "setup.sh: sanitizer build and tests skipped (MORTONPLAN_SANITIZE=0)"
fi
if [ "${MORTONPLAN_FORMAT_CHECK:-1}" != 0 ]; then
  step "format check" scripts/check-format.sh || true
else
  echo "setup.sh: format check skipped (MORTONPLAN_FORMAT_CHECK=0)"
fi

if ((${#failed[@]})); then
  printf -v list '%s, ' "${failed[@]}"
  echo "setup.sh: FAILED: ${list%, }"
  exit 1
fi
echo "setup.sh: every step passed"
