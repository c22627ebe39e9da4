#!/usr/bin/env bash
# Writes the fuzz targets' seed corpus, one directory per target, from what the project makes
# itself: `mortonplan generate` scenarios, the test fixtures, `mortonplan plan --json` results and
# the planners' parameter tables (docs/reliability.md, "Fuzzing").
# With SHARED_DATA (../shared/data, when present), the real scenarios' traffic elements seed the
# readers and the planners too: the traffic fixture (tests/fixtures/io_traffic_2020a.xml) with its
# sign or its light replaced by each distinct real traffic sign and light of the shared 2020a
# scenarios (their ids kept, so the fixture's lanelets still refer to them): small seeds, under the
# targets' 64-KB input limit, with the real sign ids, speed values, cycles and offsets. They are
# written at fuzz time into the build tree, never copied into the repository.
#   make-corpus.sh CLI FUZZ_PARAMS SOURCE_DIR OUT_DIR [SHARED_DATA]
#     CLI          the mortonplan binary;  FUZZ_PARAMS  the fuzz_params binary (writes the parameter seeds)
#     OUT_DIR      replaced: OUT_DIR/{commonroad,plan,result_json,params,solution,solution_trip}/
set -euo pipefail
cli="$1"; fuzz_params="$2"; src="$3"; out="$4"; shared="${5:-}"
rm -rf "$out"
mkdir -p "$out"/{commonroad,plan,result_json,params,solution,solution_trip}
scratch="$out/scratch"
mkdir -p "$scratch"

# Small synthetic scenarios (map edge l, T steps, N boxes, seed): small enough that 200 planner
# iterations often solve them, so that the plan target reaches validation.
configs=("10 3 0 1" "10 3 1 2" "20 5 2 3" "20 10 3 4" "50 10 5 5" "100 10 5 1")
scen=()
for c in "${configs[@]}"; do
  read -r l t n s <<<"$c"
  f="$scratch/syn_l${l}_T${t}_N${n}_s${s}.xml"
  "$cli" generate --map-size "$l" --time-steps "$t" --obstacles "$n" --seed "$s" -o "$f" >/dev/null
  scen+=("$f")
done
for f in "${scen[@]}" "$src"/tests/fixtures/*.xml; do
  cp "$f" "$out/commonroad/"
done
traffic=()
if [ -n "$shared" ] && [ -d "$shared/commonroad/scenarios/2020a" ]; then
  python3 - "$src/tests/fixtures/io_traffic_2020a.xml" "$scratch/traffic" "$shared"/commonroad/scenarios/2020a/*.xml <<'PY'
import os, re, sys
fixture = open(sys.argv[1], encoding="utf-8").read()
out = sys.argv[2]
os.makedirs(out, exist_ok=True)
seen, n = set(), 0
for f in sys.argv[3:]:
    text = open(f, encoding="utf-8").read()
    for kind, fid in (("trafficSign", "30"), ("trafficLight", "31")):
        for body in re.findall(r"<%s id=\"[0-9]+\">(.*?)</%s>" % (kind, kind), text, flags=re.S):
            if body in seen:
                continue
            seen.add(body)
            seed = re.sub(r"<%s id=\"%s\">.*?</%s>" % (kind, fid, kind),
                          lambda m: '<%s id="%s">%s</%s>' % (kind, fid, body, kind), fixture, count=1, flags=re.S)
            open(os.path.join(out, "traffic-%03d.xml" % n), "w", encoding="utf-8").write(seed)
            n += 1
PY
  for t in "$scratch"/traffic/*.xml; do
    [ -f "$t" ] || continue
    traffic+=("$t")
    cp "$t" "$out/commonroad/"
  done
fi

# plan: a 16-byte header (fuzz_plan.cpp) before each scenario. byte() writes one byte.
byte() { printf "\\$(printf '%03o' "$1")"; }
header() {  # header PLANNER FLAGS RADIUS SPEED CHOICE: seed 1, problem 0, every choice byte CHOICE
  byte "$1"; byte 1; byte 0; byte "$2"; byte "$3"; byte "$4"; byte 0
  for _ in 1 2 3 4 5 6 7 8 9; do byte "$5"; done
}
i=0
for f in "${scen[@]}" "$src"/tests/fixtures/io_minimal_2020a.xml "$src"/tests/fixtures/io_traffic_2020a.xml; do
  for p in 0 1 2 3 4 5 6 7; do  # every built-in planner and the OMPL peers (the index wraps)
    { header "$p" $(((p % 2) * 1)) 0 0 "$p"; cat "$f"; } >"$out/plan/seed-$i"
    i=$((i + 1))
  done
  { header 2 14 8 40 1; cat "$f"; } >"$out/plan/seed-$i"  # radius 0.5, max-speed 10, off-road
  i=$((i + 1))
done
for f in "${traffic[@]}"; do  # st-connect and rrt with each real traffic element
  for p in 3 0; do
    { header "$p" 0 0 0 0; cat "$f"; } >"$out/plan/seed-$i"
    i=$((i + 1))
  done
done
# solution_trip: the plan seeds (the same header and scenarios).
cp "$out"/plan/* "$out/solution_trip/"

# result_json: solved and failed results of several planners.
i=0
for f in "${scen[@]:0:4}"; do
  for p in rrt rrt-morton st-connect rrt-star; do
    "$cli" plan "$f" --planner "$p" --json "$out/result_json/$p-$i.json" >/dev/null 2>&1 || true
    "$cli" plan "$f" --planner "$p" --max-iterations 1 --json "$out/result_json/$p-$i-failed.json" \
      >/dev/null 2>&1 || true
  done
  i=$((i + 1))
done

# solution: the solution files of solved runs (`plan --solution`).
i=0
for f in "${scen[@]}"; do
  for p in rrt st-connect; do
    "$cli" plan "$f" --planner "$p" --solution "$out/solution/$p-$i.xml" >/dev/null 2>&1 || true
  done
  i=$((i + 1))
done

# params: each parameter of each planner at its default, its bounds and every choice.
MORTONPLAN_FUZZ_WRITE_SEEDS="$out/params" "$fuzz_params"

rm -rf "$scratch"
for d in commonroad plan result_json params solution solution_trip; do
  n=$(find "$out/$d" -type f | wc -l)
  [ "$n" -gt 0 ] || { echo "make-corpus.sh: no seeds for $d" >&2; exit 1; }
  echo "make-corpus.sh: $d: $n seeds"
done
