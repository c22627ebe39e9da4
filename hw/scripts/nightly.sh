#!/usr/bin/env bash
# The long RTL checks (docs/hardware.md, "RTL"): the paper's 32-KB store (512 lines x 8 entries) in
# both memo rule sets, against the model, on real planner traces and random streams; then, with
# --synth, the synthesis of 8, 32 and 128 KB (SYNTH_ABC_FAST=1 in the environment: ABC's fast script,
# see synth.sh). Too slow for CI (the 512-line model takes minutes to compile, the 128-KB synthesis
# hours with ABC's default script, 11 minutes with the fast one); CI runs the small configurations
# (ctest -L hw).
#   nightly.sh BUILD_DIR OUT_DIR [--seeds N] [--synth]
# BUILD_DIR: a configured Release build (its mortonplan CLI and testbenches are built here).
# Fails unless every response equals the model's and the real traces total at least 1 million
# instructions. The summary is OUT_DIR/nightly.txt.
set -euo pipefail
build="$1"; out="$2"; shift 2
seeds=3; synth=0
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --synth) synth=1; shift ;;
    *) echo "nightly.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
log="$out/nightly.txt"; : >"$log"
say() { echo "$*" | tee -a "$log"; }
start=$SECONDS
cmake --build "$build" -j "$(nproc)" --target mortonplan_cli tb_morton_store_paper tb_morton_store_ours >/dev/null
say "nightly.sh: built ($((SECONDS - start)) s)"
for cfg in paper ours; do
  tb="$build/hw/tb_morton_store_$cfg"
  say "$("$tb" --random 1000000 --seed 11 | tail -1) [$cfg, random]"
  say "$("$tb" --random 200000 --seed 12 --serial | tail -1) [$cfg, random]"
  say "$("$tb" --random 200000 --seed 13 --stall 0.3 | tail -1) [$cfg, random]"
done
# Real planner traces: the paper's suite (12 configurations x SEEDS) and, when ../shared is there,
# USA_US101-20_1_T-1, each in three memo variants, on both 32-KB stores.
extra="$out/scenarios.txt"; : >"$extra"
us101="$here/../../../shared/data/commonroad/scenarios/2020a/USA_US101-20_1_T-1.xml"
[ -f "$us101" ] && echo "$(cd "$(dirname "$us101")" && pwd)/$(basename "$us101")" >"$extra"
SCENARIOS="$extra" "$here/replay-traces.sh" "$build/mortonplan" "$out/traces" "$seeds" \
  "$build/hw/tb_morton_store_paper|--store-capacity 32768 --store-entries 8 --mask-bits 18 --col-mask-bits -1 --cam-latency 2" \
  "$build/hw/tb_morton_store_ours|--store-capacity 32768 --store-entries 8 --mask-bits 18 --col-mask-bits 6 --cam-latency 2" \
  | tee "$out/replay.txt" | tail -1 | tee -a "$log"
total=$(tail -1 "$out/replay.txt" | sed -E 's/.* ([0-9]+) instructions.*/\1/')
grep "USA_US101" "$out/replay.txt" | tee -a "$log" || true
if [ "$total" -lt 1000000 ]; then
  say "nightly.sh: FAILED: the real traces hold $total instructions, fewer than 1 million (raise --seeds)"
  exit 1
fi
if [ "$synth" = 1 ]; then
  "$here/synth.sh" "$out/synth" 8 32 128 | tee -a "$log"
fi
say "nightly.sh: passed ($((SECONDS - start)) s)"
