#!/usr/bin/env python3
"""Summarises the overruns of scripts/measure-deadlines.sh's runs as a Markdown report.

Usage: deadline_report.py OUT LOAD   (reads OUT/limit-<ms>.jsonl, writes Markdown on stdout and every
run's limit, map, planner, seed, status and time_ms to OUT/runs.csv)

A run is "at its limit" when its time_ms reached the limit (it was stopped by the deadline, not by a
solution); its overrun is time_ms - limit [ms]. Per limit and map: the runs, the runs at the limit,
the overrun's median, 99th and 99.9th percentiles (nearest rank) and maximum, and the share of the
runs at the limit that overran by at most 2 ms (the target: 99.9 % on an idle machine).
"""
import csv
import json
import math
import os
import sys


def percentile(sorted_values, q):
    """Nearest-rank percentile (q in [0, 100]) of an ascending list; nan when empty."""
    if not sorted_values:
        return math.nan
    rank = max(1, math.ceil(q / 100.0 * len(sorted_values)))
    return sorted_values[rank - 1]


def fmt(v):
    return "-" if isinstance(v, float) and math.isnan(v) else f"{v:.2f}"


def main():
    if len(sys.argv) != 3:
        sys.stderr.write("usage: deadline_report.py OUT LOAD\n")
        return 2
    out, load = sys.argv[1], sys.argv[2]
    lines = [f"# Deadline overruns (load: {load} busy processes)", "",
             "| limit [ms] | map | runs | at limit | median over [ms] | p99 [ms] | p99.9 [ms] | max [ms] | "
             "<= 2 ms | worst run |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    table = open(os.path.join(out, "runs.csv"), "w", newline="")
    rows = csv.writer(table)
    rows.writerow(["limit_ms", "map", "planner", "seed", "status", "time_ms"])
    for ms in (10, 20, 100):
        path = os.path.join(out, f"limit-{ms}.jsonl")
        if not os.path.exists(path):
            continue
        by_map = {}
        with open(path) as f:
            for line in f:
                r = json.loads(line)
                m = os.path.splitext(os.path.basename(r["scenario"]))[0]
                by_map.setdefault(m, []).append(r)
                rows.writerow([ms, m, r["planner"], r["seed"], r["status"], f"{r['time_ms']:.4f}"])
        by_map["all"] = [r for rs in list(by_map.values()) for r in rs]
        for m, rs in by_map.items():
            at = [r for r in rs if r["time_ms"] >= ms]
            over = sorted(r["time_ms"] - ms for r in at)
            worst = max(at, key=lambda r: r["time_ms"], default=None)
            within = sum(1 for o in over if o <= 2.0)
            share = f"{100.0 * within / len(over):.2f} %" if over else "-"
            who = f"{worst['planner']} seed {worst['seed']}" if worst and m != "all" else (
                f"{worst['planner']} {os.path.basename(worst['scenario'])} seed {worst['seed']}" if worst else "-")
            lines.append(f"| {ms} | {m} | {len(rs)} | {len(at)} | {fmt(percentile(over, 50))} | "
                         f"{fmt(percentile(over, 99))} | {fmt(percentile(over, 99.9))} | "
                         f"{fmt(over[-1] if over else math.nan)} | {share} | {who} |")
    table.close()
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
