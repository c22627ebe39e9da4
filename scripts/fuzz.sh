#!/usr/bin/env bash
# Runs the libFuzzer targets (docs/reliability.md, "Fuzzing").
#   scripts/fuzz.sh TARGET SECONDS   TARGET: commonroad, result_json, params, plan, solution or solution_trip
#   scripts/fuzz.sh all SECONDS      each target in turn, SECONDS each
# Builds what is missing first: the asan preset (clang-15, ASan + UBSan, the fuzz targets; CI's
# sanitizer build) in build/asan, or BUILD_DIR (a build configured with MORTONPLAN_FUZZ=ON). Writes the seed corpus
# (fuzz/make-corpus.sh) into BUILD_DIR/fuzz/seeds when it is not there, then runs the target with its
# dictionary for SECONDS (fuzz/run.sh).
# Output, per target, under FUZZ_OUT (default BUILD_DIR/fuzz/out): TARGET/corpus (the growing
# corpus, kept between runs), TARGET/crashes (the inputs of findings), TARGET/fuzz.log.
# Exit status: 0 without a finding, 1 on a finding (the inputs are named), 2 on bad arguments.
# Environment: JOBS (build parallelism, default 2), FUZZ_JOBS (fuzzing processes per target,
# default 1), FUZZ_ARGS (more libFuzzer flags), ASAN_OPTIONS/UBSAN_OPTIONS (defaults below).
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(commonroad result_json params plan solution solution_trip)
usage() { echo "usage: scripts/fuzz.sh {${targets[*]// /|}|all} SECONDS" >&2; exit 2; }
[ $# -eq 2 ] || usage
target="$1"; seconds="$2"
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || usage
if [ "$target" = all ]; then
  run=("${targets[@]}")
else
  [[ " ${targets[*]} " == *" $target "* ]] || { echo "scripts/fuzz.sh: unknown target '$target'" >&2; usage; }
  run=("$target")
fi

build="${BUILD_DIR:-build/asan}"
jobs="${JOBS:-2}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  if [ "$build" = build/asan ]; then
    cmake --preset asan >/dev/null
  else
    echo "scripts/fuzz.sh: $build is not configured (configure it with MORTONPLAN_FUZZ=ON, or leave BUILD_DIR unset)" >&2
    exit 2
  fi
fi
grep -q '^MORTONPLAN_FUZZ:BOOL=ON' "$build/CMakeCache.txt" ||
  { echo "scripts/fuzz.sh: $build is not configured with MORTONPLAN_FUZZ=ON" >&2; exit 2; }
# Up to date builds are quick; missing targets are built.
cmake --build "$build" -j "$jobs" --target fuzz_all

export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}"
# OMPL SST's own leak (tests/lsan.supp says which).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
seeds="$build/fuzz/seeds"
if [ ! -d "$seeds/params" ]; then
  shared="$(sed -n 's/^MORTONPLAN_SHARED_DATA:PATH=//p' "$build/CMakeCache.txt")"
  fuzz/make-corpus.sh "$build/mortonplan" "$build/fuzz/fuzz_params" "$PWD" "$seeds" "$shared"
fi
out="${FUZZ_OUT:-$build/fuzz/out}"
dict() {
  case "$1" in
    commonroad | plan | solution_trip) echo "$PWD/fuzz/commonroad.dict" ;;
    result_json) echo "$PWD/fuzz/result_json.dict" ;;
    solution) echo "$PWD/fuzz/solution.dict" ;;
    *) echo "" ;;
  esac
}
failed=()
for t in "${run[@]}"; do
  echo "scripts/fuzz.sh: == $t for $seconds s (output $out/$t)"
  fuzz/run.sh "$build/fuzz/fuzz_$t" "$seeds/$t" "$out/$t" "$seconds" "$(dict "$t")" || failed+=("$t")
done
if ((${#failed[@]})); then
  echo "scripts/fuzz.sh: FINDINGS in: ${failed[*]} (inputs under $out/<target>/crashes)"
  exit 1
fi
echo "scripts/fuzz.sh: no finding (${run[*]})"
