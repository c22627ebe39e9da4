#!/usr/bin/env bash
# Synthesizes hw/rtl/morton_store.sv with yosys for several store sizes and reports cells, flip-flops,
# memory bits and the logic depth of each pipeline stage (docs/hardware.md, "Synthesis").
#   synth.sh OUT_DIR [KB...]      sizes in KB of data (64-byte lines of 8 entries; default 8 32 128)
# Flow: read_verilog -sv; chparam LINES (the other parameters at their defaults: 8 entries, k = 18,
# shared collision cells, latency 2); proc; flatten; opt; memory -nomap (the data array, one
# line-wide read and write port, stays a memory: an SRAM macro, not gates); techmap; abc -g cmos2
# (ABC's built-in gate library "cmos2": 2-input NAND and NOR, and NOT: every gate one inverting CMOS
# stage); stat; write_json. Then depth.py counts gate levels per stage on the mapped netlist.
# Writes OUT_DIR/<KB>kb.{log,json,depth.json} and OUT_DIR/synth.json (all sizes). Needs yosys (Debian's
# 0.23) and python3. A 128-KB run takes well over an hour and several GB on a 2-core VM: most of it
# is ABC's default script (&fraig -x; scorr; dc2; dretime; &dch -f; &nf).
# SYNTH_ABC_FAST=1 runs `abc -fast -g cmos2` instead (ABC's script strash; dretime; map: faster, a
# worse mapping); synth.json's rows name the abc command they ran. Compare sizes within one flow.
set -euo pipefail
out="$1"; shift
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(8 32 128)
here="$(cd "$(dirname "$0")" && pwd)"
rtl="$here/../rtl/morton_store.sv"
mkdir -p "$out"
for kb in "${sizes[@]}"; do
  lines=$((kb * 1024 / 64))
  abc_cmd="abc -g cmos2"; [ -n "${SYNTH_ABC_FAST:-}" ] && abc_cmd="abc -fast -g cmos2"
  cat >"$out/${kb}kb.ys" <<YS
read_verilog -sv $rtl
chparam -set LINES $lines morton_store
hierarchy -top morton_store
proc
flatten
opt -full
memory -nomap
opt -full
techmap
opt -fast
$abc_cmd
opt_clean
tee -o $out/${kb}kb.stat stat
write_json $out/${kb}kb.json
YS
  start=$SECONDS
  /usr/bin/time -v yosys -q -l "$out/${kb}kb.log" "$out/${kb}kb.ys" >/dev/null 2>"$out/${kb}kb.time"
  secs=$((SECONDS - start))
  rss=$(awk '/Maximum resident/{print $6}' "$out/${kb}kb.time")
  python3 "$here/depth.py" "$out/${kb}kb.json" --json "$out/${kb}kb.depth.json" >"$out/${kb}kb.depth.txt"
  python3 - "$out" "$kb" "$lines" "$secs" "$rss" "$abc_cmd" <<'PY'
import json, re, sys
out, kb, lines, secs, rss = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
abc_cmd = sys.argv[6]
stat = open(f"{out}/{kb}kb.stat").read()
cells = {m.group(1): int(m.group(2)) for m in re.finditer(r"^\s+(\$\S+)\s+(\d+)$", stat, re.M)}
total = int(re.search(r"Number of cells:\s+(\d+)", stat).group(1))
ffs = sum(v for k, v in cells.items() if "DFF" in k)
gates = sum(v for k, v in cells.items() if k in ("$_NAND_", "$_NOR_", "$_NOT_"))
mems = cells.get("$mem_v2", 0)
depth = json.load(open(f"{out}/{kb}kb.depth.json"))
row = {"kb": kb, "lines": lines, "cells": total, "gates": gates, "flip_flops": ffs, "memories": mems,
       "memory_bits": lines * (8 * 64 + 4 + 3), "nand": cells.get("$_NAND_", 0), "nor": cells.get("$_NOR_", 0),
       "not": cells.get("$_NOT_", 0), "match_depth": depth["match_depth"], "stage1_depth": depth["stage1_depth"],
       "stage2_depth": depth["stage2_depth"], "seconds": secs, "max_rss_kb": rss, "abc": abc_cmd}
path = f"{out}/synth.json"
try:
    rows = json.load(open(path))
except FileNotFoundError:
    rows = []
rows = [r for r in rows if r["kb"] != kb] + [row]
json.dump(sorted(rows, key=lambda r: r["kb"]), open(path, "w"), indent=1)
print(f"synth.sh: {kb} KB ({lines} lines): {gates} gates, {ffs} flip-flops, {mems} memories; depth: match "
      f"{row['match_depth']}, stage 1 {row['stage1_depth']}, stage 2 {row['stage2_depth']} gate levels; "
      f"{secs} s, {rss // 1024} MB")
PY
  [ -n "${KEEP_NETLIST:-}" ] || rm -f "$out/${kb}kb.json"  # the netlist is large (hundreds of MB at 128 KB)
done
