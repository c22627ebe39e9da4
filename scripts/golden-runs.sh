#!/usr/bin/env bash
# Golden runs: every planner's outcome per seed on the paper's suite and on every shared CommonRoad
# scenario, bounded by iterations (not time), so that a refactoring can show that it changes no
# path (tools/golden_compare.py A B).
#   scripts/golden-runs.sh OUT [SEEDS]
# Writes OUT/suite (the 12 configurations, scenario seed 1), then OUT/runs.jsonl: `mortonplan bench`
# of rrt, rrt-linear, rrt-morton (stores hashed, linear, cam), st-connect, rrt-star, st-rrt-star and
# ompl-rrt (when built) with seeds 1..SEEDS (default 3), --max-iterations 2000 --time-limit 86400 and
# --vehicle none (the disc the digest was recorded with; real scenarios default to the point mass), on
# the suite and on ../shared/data/commonroad/scenarios (when present), and OUT/digest.tsv: per run
# the planner, store, scenario (folder/file), seed, status, iterations, tree nodes and the path's
# SHA-256.
# Environment: MORTONPLAN (the binary, default build/release/mortonplan), JOBS (bench threads,
# default 2: the outcome does not depend on it).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: scripts/golden-runs.sh OUT [SEEDS]}"
seeds="${2:-3}"
bin="${MORTONPLAN:-build/release/mortonplan}"
mkdir -p "$out"
[ -d "$out/suite" ] || "$bin" generate --suite "$out/suite" --seeds 1 >/dev/null
inputs=("$out/suite")
[ -d ../shared/data/commonroad/scenarios ] && inputs+=(../shared/data/commonroad/scenarios/2020a ../shared/data/commonroad/scenarios/2018b)
planners=rrt,rrt-linear,st-connect,rrt-star,st-rrt-star
grep -q ompl-rrt < <("$bin" plan --help) && planners="$planners,ompl-rrt"
: >"$out/runs.jsonl"
bounded=(--seeds "$seeds" --threads "${JOBS:-2}" --max-iterations 2000 --time-limit 86400 --vehicle none)
for input in "${inputs[@]}"; do
  "$bin" bench "$input" --planners "$planners" "${bounded[@]}" --json - 2>/dev/null >>"$out/runs.jsonl"
  for store in hashed linear cam; do
    "$bin" bench "$input" --planners rrt-morton --store "$store" "${bounded[@]}" --json - 2>/dev/null >>"$out/runs.jsonl"
  done
done
python3 tools/golden_compare.py --digest "$out/runs.jsonl" >"$out/digest.tsv"
echo "golden-runs: $(wc -l <"$out/digest.tsv") runs in $out/digest.tsv"
