#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time (what CTest's fuzz_<name>_run and scripts/fuzz.sh run).
#   run.sh BINARY SEEDS_DIR WORK_DIR SECONDS [DICT]
# WORK_DIR/corpus: the working corpus (new inputs go here; the seeds and fuzz/regressions/<target>/,
# the inputs of past findings, are read, never written);
# WORK_DIR/crashes: crash-*, leak-*, timeout-*, oom-* inputs of findings, and slow-unit-* inputs (kept,
# reported, not findings); WORK_DIR/fuzz.log: the log.
# Exit 0 when the time ran out without a finding, non-zero (naming the saved inputs) on a finding.
# FUZZ_JOBS (default 1): parallel fuzzing processes sharing the corpus (-fork); FUZZ_ARGS: more flags.
set -uo pipefail
bin="$1"; seeds="$2"; work="$3"; seconds="$4"; dict="${5:-}"
mkdir -p "$work/corpus" "$work/crashes"
marker="$work/.started"  # inputs saved before this run (earlier findings) stay but do not count
touch "$marker"
args=(-max_total_time="$seconds" -timeout=30 -rss_limit_mb=2560 -max_len=65536 -print_final_stats=1
  -artifact_prefix="$work/crashes/")
[ -n "$dict" ] && args+=(-dict="$dict")
[ "${FUZZ_JOBS:-1}" -gt 1 ] && args+=(-fork="$FUZZ_JOBS" -ignore_crashes=0)
# shellcheck disable=SC2206
args+=(${FUZZ_ARGS:-})
# Symbolized sanitizer reports (any llvm-symbolizer reads clang-15's debug information).
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && command -v llvm-symbolizer >/dev/null; then
  export ASAN_SYMBOLIZER_PATH="$(command -v llvm-symbolizer)"
fi
# The inputs of past findings (fuzz/regressions/<target>/) are read with the seeds, so every run
# replays them first.
name="$(basename "$bin")"
kind="${name#fuzz_}"
[ "$kind" = solution_trip ] && kind=plan  # the same input format: it replays plan's findings
regressions="$(cd "$(dirname "$0")" && pwd)/regressions/$kind"
dirs=("$work/corpus" "$seeds")
[ -d "$regressions" ] && dirs+=("$regressions")
echo "run.sh: $bin ${args[*]} ${dirs[*]}"
"$bin" "${args[@]}" "${dirs[@]}" >"$work/fuzz.log" 2>&1
rc=$?
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb' \
  "$work/fuzz.log" || true
# slow-unit-* inputs (one run over libFuzzer's -report_slow_units, 10 s) are not findings: on a
# loaded machine they are usually the fuzzer waiting for a CPU. They are listed, kept, and left to
# the -timeout (30 s) to judge.
mapfile -t found < <(find "$work/crashes" -type f -newer "$marker" ! -name 'slow-unit-*')
mapfile -t slow < <(find "$work/crashes" -type f -newer "$marker" -name 'slow-unit-*')
((${#slow[@]})) && echo "run.sh: $(basename "$bin"): slow inputs (over 10 s once; not findings): ${slow[*]}"
if [ "$rc" -ne 0 ] || ((${#found[@]})); then
  echo "run.sh: FINDING (exit $rc) in $(basename "$bin"); inputs kept: ${found[*]:-none}"
  echo "run.sh: reproduce with: $bin INPUT   (log: $work/fuzz.log, last lines follow)"
  tail -n 60 "$work/fuzz.log"
  exit 1
fi
echo "run.sh: $(basename "$bin"): no finding in $seconds s (corpus $(find "$work/corpus" -type f | wc -l) inputs)"
