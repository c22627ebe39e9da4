#!/usr/bin/env python3
"""Draw anytime curves (`mortonplan bench --anytime-plot`, docs/planners.md): for each planner, the
best solution's length_xy over time relative to the shortest path any run found on the same
scenario (so that scenarios of different sizes share one axis), median over the runs with a
solution at that time and the quartiles as a band, and below it the fraction of runs solved by then.

usage: anytime_plot.py DATA.json OUT.(png|svg|pdf)

DATA: {"title": str, "planners": {name: [run, ...]}} with a run = {"scenario": id, "points":
[[time_ms, length_xy], ...]}, the first solution and each improvement in time order (empty: not
solved). A planner that is not anytime has one point per run (its solution), drawn as a constant
after it.
Errors: one line on stderr, exit 2 (bad usage / data) or 3 (matplotlib missing).
"""
import json
import math
import sys


def fail(msg, code=2):
    sys.stderr.write(msg + "\n")
    sys.exit(code)


def best_at(run, t):
    """The best length_xy found by time t, or None."""
    best = None
    for time_ms, length in run:
        if time_ms > t:
            break
        best = length if best is None else min(best, length)
    return best


def quantile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    pos = q * (len(sorted_values) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (pos - lo)


def main():
    if len(sys.argv) != 3:
        fail("usage: anytime_plot.py DATA.json OUT.(png|svg|pdf)")
    try:
        with open(sys.argv[1]) as f:
            data = json.load(f)
        planners = data["planners"]
        raw = {name: [(str(r["scenario"]), [(float(t), float(l)) for t, l in r["points"]]) for r in runs]
               for name, runs in planners.items()}
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail("anytime_plot.py: %s: bad data (%s)" % (sys.argv[1], e))
    shortest = {}
    for runs in raw.values():
        for scenario, points in runs:
            for _, length in points:
                shortest[scenario] = min(shortest.get(scenario, length), length)
    runs_of = {name: [[(t, l / shortest[s] if shortest[s] > 0 else 1.0) for t, l in points] for s, points in runs]
               for name, runs in raw.items()}
    times = [t for runs in runs_of.values() for run in runs for t, _ in run]
    if not times:
        fail("anytime_plot.py: %s: no run has a solution" % sys.argv[1])
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("anytime_plot.py: matplotlib is missing (install python3-matplotlib)", 3)
    lo, hi = max(min(times), 1e-3), max(times) * 1.05
    grid = [lo * (hi / lo) ** (i / 199.0) for i in range(200)]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    for name, runs in runs_of.items():
        med, q1, q3, frac = [], [], [], []
        for t in grid:
            values = sorted(v for v in (best_at(run, t) for run in runs) if v is not None)
            med.append(quantile(values, 0.5))
            q1.append(quantile(values, 0.25))
            q3.append(quantile(values, 0.75))
            frac.append(len(values) / len(runs) if runs else 0.0)
        (line,) = top.plot(grid, med, label="%s (%d runs)" % (name, len(runs)))
        top.fill_between(grid, q1, q3, alpha=0.2, color=line.get_color())
        bottom.plot(grid, frac, color=line.get_color())
    top.set_xscale("log")
    top.set_ylabel("best length_xy / shortest found\non the scenario (median, quartiles)")
    top.set_title(data.get("title", "anytime progress"))
    top.legend()
    top.grid(True, alpha=0.3)
    bottom.set_ylabel("solved")
    bottom.set_xlabel("time since the start [ms]")
    bottom.set_ylim(0, 1.05)
    bottom.grid(True, alpha=0.3)
    fig.tight_layout()
    try:
        fig.savefig(sys.argv[2])
    except (OSError, ValueError) as e:
        fail("anytime_plot.py: cannot write %s (%s)" % (sys.argv[2], e))


if __name__ == "__main__":
    main()
