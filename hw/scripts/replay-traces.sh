#!/usr/bin/env bash
# Records store traces of real planner runs and replays each through the RTL testbench built for
# the same store (docs/hardware.md, "RTL: verification").
#   replay-traces.sh CLI OUT_DIR SEEDS SPEC...
#     CLI      the mortonplan binary;  OUT_DIR  scratch (replaced);  SEEDS  scenarios per configuration
#     SPEC     "TB|FLAGS": a tb_morton_store_<config> binary and the rrt-morton flags that give its store
#              (--store-capacity, --store-entries, --mask-bits, --col-mask-bits, --cam-latency)
#   SCENARIOS  optional: a file of extra scenario paths (one per line), e.g. USA_US101-20_1_T-1.xml
# For each spec, scenario and memo variant (memo-nn newest: morton_nn; best: morton_line; memo-key
# sample and verify goal: more updates and collision reads), plans with `--store cam --trace-store`,
# then replays the trace back to back, and the first one also serially and with stalls.
# Prints one line per trace and the instruction total; exits 1 on the first difference.
set -euo pipefail
cli="$1"; out="$2"; seeds="$3"; shift 3
rm -rf "$out"; mkdir -p "$out/scenarios"
"$cli" generate --suite "$out/scenarios" --seeds "$seeds" >/dev/null
scenarios=("$out"/scenarios/*.xml)
if [ -n "${SCENARIOS:-}" ]; then
  while read -r f; do [ -n "$f" ] && scenarios+=("$f"); done <"$SCENARIOS"
fi
variants=("--memo-nn newest" "--memo-nn best" "--memo-key sample --verify goal")
total=0; n=0
for spec in "$@"; do
  tb="${spec%%|*}"; flags="${spec#*|}"
  for f in "${scenarios[@]}"; do
    for v in "${variants[@]}"; do
      trace="$out/trace-$n.txt"
      # shellcheck disable=SC2086
      "$cli" plan "$f" --planner rrt-morton --store cam $flags $v --seed $((n % 5 + 1)) --ignore-traffic-rules \
        --time-limit 60 --trace-store "$trace" >/dev/null || [ $? -eq 1 ]  # exit 1: not solved, still a trace
      count=$(($(wc -l <"$trace") - 1))
      modes=("")
      [ "$n" -eq 0 ] && modes=("" "--serial" "--stall 0.25")
      for m in "${modes[@]}"; do
        # shellcheck disable=SC2086
        if ! res=$("$tb" --trace "$trace" $m 2>&1); then
          echo "replay-traces.sh: FAILED: $(basename "$f") $v $m ($tb): $res" >&2
          exit 1
        fi
      done
      echo "replay-traces.sh: $(basename "$tb") $(basename "$f") $v: $count instructions equal"
      total=$((total + count)); n=$((n + 1))
      rm -f "$trace"
    done
  done
done
echo "replay-traces.sh: $n traces, $total instructions, every response equal at its cycle"
