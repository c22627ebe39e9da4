#!/usr/bin/env python3
"""The vehicle-dynamics targets (docs/performance.md, "Vehicle dynamics"), measured with the CLI.

Runs `mortonplan plan` once per (scenario, planner, seed, vehicle) one after another (no two runs at
once, so the times are comparable), with --vehicle pm writing a CommonRoad solution file that is then
judged by `mortonplan validate SCENARIO SOLUTION.xml`; with --vehicle none, the same run without a
vehicle model. Each run's result is kept in OUT (resumable: a run whose JSON exists is not run again),
and a summary is printed: problems solved with and without dynamics, which none-solved problems the
point mass did not solve, the median first-solution time of each and their paired ratio, and the
solution files' verdicts.

usage: dynamics_targets.py OUT --planners rrt,st-connect --seeds 5 [--time-limit 10] [--extra ARGS]
       [--vehicles pm,none] [--suite DIR] SCENARIO...
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
from pathlib import Path


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("scenarios", nargs="+")
    ap.add_argument("--planners", default="rrt,st-connect")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--time-limit", default="10")
    ap.add_argument("--vehicles", default="pm,none")
    ap.add_argument("--extra", default="", help="more plan flags for both vehicles (e.g. --off-road)")
    ap.add_argument("--binary", default=os.environ.get("MORTONPLAN", "build/release/mortonplan"))
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for s in a.scenarios:
        p = Path(s)
        files += sorted(p.glob("*.xml")) if p.is_dir() else [p]
    rows = {}
    for f in files:
        for planner in a.planners.split(","):
            for seed in range(1, a.seeds + 1):
                for vehicle in a.vehicles.split(","):
                    tag = f"{f.parent.name}.{f.stem}.{planner}.{seed}.{vehicle}"
                    js = out / f"{tag}.json"
                    if not js.exists():
                        cmd = [a.binary, "plan", str(f), "--planner", planner, "--seed", str(seed), "--time-limit",
                               a.time_limit, "--vehicle", vehicle, "--json", str(js)] + a.extra.split()
                        if vehicle == "pm":
                            cmd += ["--solution", str(out / f"{tag}.solution.xml")]
                        r = run(cmd)
                        if r.returncode not in (0, 1) or not js.exists():
                            js.write_text(json.dumps({"status": "error", "message": r.stderr.strip()}))
                    d = json.loads(js.read_text())
                    verdict = None
                    sol = out / f"{tag}.solution.xml"
                    if vehicle == "pm" and d.get("status") == "solved":
                        if sol.exists():
                            v = run([a.binary, "validate", str(f), str(sol)] + a.extra.split())
                            verdict = "accepted" if v.returncode == 0 else "REFUSED: " + (v.stdout + v.stderr).strip()
                        else:
                            verdict = "MISSING"
                    rows[(f"{f.parent.name}/{f.stem}", planner, seed, vehicle)] = (d, verdict)
    for planner in a.planners.split(","):
        keys = sorted({(k[0], k[2]) for k in rows if k[1] == planner})
        none_solved = [k for k in keys if rows.get((k[0], planner, k[1], "none"), ({},))[0].get("status") == "solved"]
        pm_solved = [k for k in keys if rows.get((k[0], planner, k[1], "pm"), ({},))[0].get("status") == "solved"]
        both = [k for k in none_solved if k in pm_solved]
        print(f"## {planner}")
        print(f"runs {len(keys)}; solved: pm {len(pm_solved)}, none {len(none_solved)}; pm solves "
              f"{len(both)}/{len(none_solved)} of the none-solved "
              f"({100.0 * len(both) / max(1, len(none_solved)):.1f} %)")
        missed = [f"{k[0]} seed {k[1]}: {rows[(k[0], planner, k[1], 'pm')][0].get('message', '')[:90]}"
                  for k in none_solved if k not in pm_solved]
        for m in missed:
            print("  not solved with pm:", m)
        extra = [k for k in pm_solved if k not in none_solved]
        if extra:
            print(f"  solved with pm only: {len(extra)}")
        t_pm = [rows[(k[0], planner, k[1], "pm")][0]["time_ms"] for k in pm_solved]
        t_none = [rows[(k[0], planner, k[1], "none")][0]["time_ms"] for k in none_solved]
        if t_pm and t_none:
            print(f"median first-solution time [ms]: pm {statistics.median(t_pm):.2f}, none "
                  f"{statistics.median(t_none):.2f}, ratio of medians {statistics.median(t_pm) / statistics.median(t_none):.2f}")
        ratios = [rows[(k[0], planner, k[1], "pm")][0]["time_ms"] / max(1e-3, rows[(k[0], planner, k[1], "none")][0]["time_ms"])
                  for k in both]
        if ratios:
            print(f"paired pm/none time ratio over both-solved: median {statistics.median(ratios):.2f}, geometric mean "
                  f"{math.exp(statistics.mean(math.log(r) for r in ratios)):.2f}")
        verdicts = [rows[(k[0], planner, k[1], "pm")][1] for k in pm_solved]
        bad = [v for v in verdicts if v != "accepted"]
        print(f"solution files: {len(verdicts) - len(bad)}/{len(verdicts)} accepted by validate")
        for (k, v) in [(k, rows[(k[0], planner, k[1], 'pm')][1]) for k in pm_solved]:
            if v != "accepted":
                print("  ", k, v)
        errors = [k for k in rows if k[1] == planner and rows[k][0].get("status") == "error"]
        for k in errors:
            print("  ERROR", k, rows[k][0]["message"][:200])
    return 0


if __name__ == "__main__":
    sys.exit(main())
