#!/usr/bin/env python3
"""What planning from Python costs over the CLI's in-process time (docs/python.md, "Overhead").

For every scenario of the paper's suite (12 configurations x --seeds), every planner and every
repeat, side by side in one process:
  cli_ms     the `time_ms` that `mortonplan plan --json` reports (the in-process planning time),
  py_wall_ms the wall time of `mortonplan.plan(...)` seen from Python (argument conversion, the
             GIL release, run_planner, the result record, the path as a NumPy array),
  py_ms      the `time_ms` of the Python run (the same in-process figure as cli_ms).
Runs are bounded by iterations (not time), so the CLI and the module plan the same path for a seed;
the script checks that. Reports the ratio sum(py_wall_ms) / sum(cli_ms) over the suite, the
median of the per-run ratios of medians, and the same against py_ms.

  /usr/bin/python3 bench/python_overhead.py --build build/release --seeds 3 [--json out.json]
"""
import argparse
import json
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release", help="build directory (the CLI and python/)")
    ap.add_argument("--seeds", type=int, default=3, help="scenarios per configuration (default 3)")
    ap.add_argument("--planners", default="rrt,rrt-morton,st-connect", help="comma-separated (default %(default)s)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per (scenario, planner) on each side (default 3)")
    ap.add_argument("--json", help="write the per-run figures and the summary here")
    args = ap.parse_args()

    build = pathlib.Path(args.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import mortonplan  # noqa: E402  (from the build tree)

    cli = build / "mortonplan"
    planners = args.planners.split(",")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for config in mortonplan.paper_suite_configs():
            for seed in range(1, args.seeds + 1):
                scenario = mortonplan.generate(seed=seed, **config)
                file = pathlib.Path(tmp) / f"{scenario.benchmark_id}.xml"
                scenario.write(file)
                scenario = mortonplan.load_scenario(file)
                for planner in planners:
                    options = dict(max_iterations=200000, time_limit=600)
                    cli_ms, py_wall, py_ms, path = [], [], [], None
                    for _ in range(args.repeats):
                        out = pathlib.Path(tmp) / "r.json"
                        subprocess.run([str(cli), "plan", str(file), "--planner", planner, "--seed", "1",
                                        "--max-iterations", "200000", "--time-limit", "600", "--json", str(out)],
                                       check=False, stdout=subprocess.DEVNULL)
                        doc = json.loads(out.read_text())
                        cli_ms.append(doc["time_ms"])
                        start = time.perf_counter()
                        r = mortonplan.plan(scenario, planner=planner, seed=1, **options)
                        py_wall.append((time.perf_counter() - start) * 1e3)
                        py_ms.append(r.time_ms)
                        if path is None:
                            path = r.path.tolist()
                            if path != doc["path"]:
                                sys.exit(f"{file.name} {planner}: the module and the CLI planned different paths")
                    rows.append(dict(scenario=scenario.benchmark_id, planner=planner, status=r.status,
                                     cli_ms=statistics.median(cli_ms), py_wall_ms=statistics.median(py_wall),
                                     py_ms=statistics.median(py_ms)))
                    print(f"{scenario.benchmark_id:34s} {planner:11s} cli {rows[-1]['cli_ms']:9.3f} ms  "
                          f"python {rows[-1]['py_wall_ms']:9.3f} ms  ({rows[-1]['py_wall_ms'] / rows[-1]['cli_ms']:.3f}x)",
                          flush=True)

    summary = {"machine": f"{platform.node()} {platform.processor() or platform.machine()} {os.cpu_count()} cpus",
               "runs": len(rows), "repeats": args.repeats, "planners": planners}
    for against in ("cli_ms", "py_ms"):
        total = sum(r["py_wall_ms"] for r in rows) / sum(r[against] for r in rows)
        median = statistics.median(r["py_wall_ms"] / r[against] for r in rows)
        summary[f"total_ratio_vs_{against}"] = total
        summary[f"median_ratio_vs_{against}"] = median
        per_call = statistics.median(r["py_wall_ms"] - r[against] for r in rows)
        summary[f"median_extra_ms_vs_{against}"] = per_call
    for p in planners:
        mine = [r for r in rows if r["planner"] == p]
        summary[f"total_ratio_vs_cli_ms[{p}]"] = sum(r["py_wall_ms"] for r in mine) / sum(r["cli_ms"] for r in mine)
    print(json.dumps(summary, indent=1))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"summary": summary, "runs": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
