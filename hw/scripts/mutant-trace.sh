#!/usr/bin/env bash
# The testbench can fail: a store trace with one answer changed (a C record's state, an N record's
# address, an L record's count) must be refused, exit 1, naming the instruction.
#   mutant-trace.sh CLI TB OUT_DIR FLAGS   (FLAGS: the rrt-morton store flags of TB's configuration)
set -euo pipefail
cli="$1"; tb="$2"; out="$3"; flags="$4"
rm -rf "$out"; mkdir -p "$out"
"$cli" generate --map-size 100 --time-steps 100 --obstacles 10 --seed 4 -o "$out/s.xml" >/dev/null
for nn in newest best; do  # newest: morton_nn (N records); best: morton_line (L records)
  # shellcheck disable=SC2086
  "$cli" plan "$out/s.xml" --planner rrt-morton --store cam $flags --memo-nn $nn --trace-store "$out/$nn.txt" \
    >/dev/null || true
  "$tb" --trace "$out/$nn.txt" >/dev/null  # the original replays
done
for op in C N L; do
  trace="$out/newest.txt"; [ "$op" = L ] && trace="$out/best.txt"
  cp "$trace" "$out/t.txt"
  line=$(grep -n "^$op " "$out/t.txt" | sed -n 5p | cut -d: -f1)
  [ -n "$line" ] || { echo "mutant-trace.sh: the trace has fewer than 5 $op records" >&2; exit 1; }
  case "$op" in
    C) awk -v n="$line" 'NR == n { $4 = ($4 == "2") ? "1" : "2" } { print }' "$out/t.txt" >"$out/m.txt" ;;
    N) awk -v n="$line" 'NR == n { $4 = ($4 == "ffffffffffffff") ? "0" : "ffffffffffffff" } { print }' "$out/t.txt" >"$out/m.txt" ;;
    L) awk -v n="$line" 'NR == n { if ($4 == "0") { $4 = "1"; $5 = "7" } else { $4 = "0"; NF = 4 } } { print }' "$out/t.txt" >"$out/m.txt" ;;
  esac
  if res=$("$tb" --trace "$out/m.txt" 2>&1); then
    echo "mutant-trace.sh: FAILED: a changed $op answer (line $line) replayed as equal" >&2; exit 1
  fi
  grep -q "instruction $((line - 3))" <<<"$res" || { echo "mutant-trace.sh: FAILED: unexpected report: $res" >&2; exit 1; }
  echo "mutant-trace.sh: changed $op answer at trace line $line: refused ($res)"
done
