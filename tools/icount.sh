#!/bin/bash
# Instructions executed inside run_planner (callgrind), the repeatable cost figure.
# usage: tools/icount.sh PLANNER SCENARIO SEED [plan flags...]; MORTONPLAN = the binary (default build/release/mortonplan)
# The pattern is mortonplan::kRunPlannerSymbol (include/mortonplan/eval/profile.hpp), as in `mortonplan
# profile`; tests/eval/test_profile_symbols.cpp checks that the two agree.
set -euo pipefail
if [ $# -lt 3 ]; then echo "usage: tools/icount.sh PLANNER SCENARIO SEED [plan flags...]" >&2; exit 2; fi
p=$1; s=$2; seed=$3; shift 3
out=$(mktemp)
valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no "--toggle-collect=mortonplan::run_planner*" \
  "${MORTONPLAN:-build/release/mortonplan}" plan "$s" --planner "$p" --seed "$seed" "$@" >/dev/null 2>&1 || true
grep -E "^summary|^totals" "$out" | head -1 | awk '{print $2}'
rm -f "$out"
