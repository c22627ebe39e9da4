#!/usr/bin/env bash
# Measures how far planning runs overrun their --time-limit (docs/reliability.md, "Deadlines").
#   scripts/measure-deadlines.sh OUT [SEEDS] [LOAD]
# Writes three maps into OUT/maps (a dense synthetic map: 1000 boxes over 100 steps, 100 000
# collision pieces, whose set-up alone outlasts a 10 ms limit; a gate map whose search runs to the
# limit; and an occupancy map: one obstacle whose occupancy interval spans 3 million steps), then
# runs `mortonplan bench --threads 1` on them with st-connect, rrt, rrt-morton, rrt-star and
# st-rrt-star, seeds 1..SEEDS (default 140: 3 x 5 x 140 = 2100 runs per limit), at each of the
# limits 10, 20 and 100 ms, with LOAD (default 0) busy processes beside it, and summarises the
# overruns (time_ms - limit of the runs that stopped at their limit) with tools/deadline_report.py
# into OUT/report.md. time_ms is the wall time of the whole planning call (run_planner), set-up,
# refinement and teardown included; reading the scenario file is not in it.
# Environment: MORTONPLAN (the binary, default build/release/mortonplan).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: scripts/measure-deadlines.sh OUT [SEEDS] [LOAD]}"
seeds="${2:-140}"
load="${3:-0}"
bin="${MORTONPLAN:-build/release/mortonplan}"
mkdir -p "$out/maps"
maps="$out/maps"
[ -f "$maps/dense.xml" ] || "$bin" generate --map-size 100 --time-steps 100 --obstacles 1000 --seed 1 -o "$maps/dense.xml" >/dev/null
[ -f "$maps/gate.xml" ] || "$bin" generate --map-size 100 --time-steps 100 --obstacles 20 --style gate --seed 1 -o "$maps/gate.xml" >/dev/null
if [ ! -f "$maps/occupancy.xml" ]; then
  # The test fixture's pedestrian, its first occupancy (grown to a disc of radius 10 that closes the
  # road, so that every search runs to its limit) given for the steps 1..3000000.
  python3 - tests/fixtures/io_minimal_2020a.xml "$maps/occupancy.xml" <<'PY'
import sys
s = open(sys.argv[1]).read()
s = s.replace('<circle><radius>0.6</radius><center><x>60</x>', '<circle><radius>10</radius><center><x>30</x>')
s = s.replace('<time><exact>2</exact></time>\n      </occupancy>', '<time><exact>3000001</exact></time>\n      </occupancy>')
s = s.replace('<time><exact>1</exact></time>\n      </occupancy>',
              '<time><intervalStart>1</intervalStart><intervalEnd>3000000</intervalEnd></time>\n      </occupancy>')
open(sys.argv[2], 'w').write(s)
PY
fi
pids=()
stop_load() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap stop_load EXIT
for ((i = 0; i < load; i++)); do
  sh -c 'while :; do :; done' &
  pids+=($!)
done
for ms in 10 20 100; do
  limit=$(python3 -c "print($ms / 1000)")
  echo "measure-deadlines: limit $ms ms, seeds 1..$seeds, load $load" >&2
  "$bin" bench "$maps" --planners st-connect,rrt,rrt-morton,rrt-star,st-rrt-star --seeds "$seeds" --threads 1 \
    --time-limit "$limit" --json "$out/limit-$ms.jsonl" >/dev/null
done
stop_load
python3 tools/deadline_report.py "$out" "$load" > "$out/report.md"
cat "$out/report.md"
