#!/usr/bin/env python3
"""Draw the figures of `mortonplan reproduce` (docs/reproduce.md) from its figures.json.

usage: reproduce_plots.py FIGURES.json OUT_DIR

Writes fig2_share.png, native_time.png, modelled_speedup.png, lengths.png, us101.png and
sensitivity.png into OUT_DIR, drawn like the paper's bar charts: one group of bars per
configuration. Missing values (null: not run) are left out of a chart.
Errors: one line on stderr, exit 2 (bad usage / data) or 3 (matplotlib missing).
"""
import json
import math
import os
import sys


def fail(msg, code=2):
    sys.stderr.write(msg + "\n")
    sys.exit(code)


STORES = [("sw-linear", "software (linear)"), ("sw-hashed", "software (hashed)"), ("hw-cam", "hardware (CAM)")]
COLORS = {"sw-linear": "#4C72B0", "sw-hashed": "#55A868", "hw-cam": "#C44E52", "rrt": "#8C8C8C"}


def value(x):
    return float("nan") if x is None else float(x)


def bars(ax, configs, series, ylabel, log=False, paper=None, paper_label=None):
    """series: list of (label, colour, {config: value}); one group of bars per configuration."""
    n = max(1, len(series))
    width = 0.8 / n
    missing = []
    for i, (label, colour, per_config) in enumerate(series):
        xs = [k + (i - (n - 1) / 2) * width for k in range(len(configs))]
        ys = [value(per_config.get(c)) for c in configs]
        ax.bar(xs, [float("nan") if math.isnan(y) else y for y in ys], width, label=label, color=colour)
        missing += [x for x, y in zip(xs, ys) if math.isnan(y)]
    if log:
        ax.set_yscale("log")
    bottom = ax.get_ylim()[0]
    for x in missing:  # not run: marked, so that a gap is not read as a zero
        ax.text(x, bottom, "n/a", rotation=90, ha="center", va="bottom", fontsize=6, color="#888888")
    if paper is not None:
        ax.axhline(paper, color="black", linestyle=":", linewidth=1, label=paper_label)
    ax.set_xticks(range(len(configs)))
    ax.set_xticklabels(configs, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=7)


def main(argv):
    if len(argv) != 3:
        fail("usage: reproduce_plots.py FIGURES.json OUT_DIR")
    data_file, out = argv[1], argv[2]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is not available for python3 (install python3-matplotlib): %s" % e, 3)
    try:
        with open(data_file) as f:
            d = json.load(f)
        configs = d["configs"]
        baselines = d["baselines"]
        rules = d["rules"]
        paper = d["paper"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail("%s: cannot read figures data: %s" % (data_file, e))
    if not os.path.isdir(out):
        fail("%s: not a directory" % out)
    title_suffix = " (quick run)" if d.get("quick") else ""

    def save(fig, name):
        fig.tight_layout()
        try:
            fig.savefig(os.path.join(out, name), dpi=110)
        except OSError as e:
            fail("%s: cannot write: %s" % (os.path.join(out, name), e))
        plt.close(fig)

    nb, nr = len(baselines), len(rules)
    # Fig. 2: store share of the linear software store.
    fig, ax = plt.subplots(figsize=(9, 4))
    series = []
    palette = ["#4C72B0", "#8172B2", "#DD8452", "#937860"]
    for i, b in enumerate(baselines):
        for j, r in enumerate(rules):
            per = d["store_share"][b["key"]][r["key"]]["sw-linear"]
            series.append(("%s baseline, %s rules" % (b["key"], r["key"]), palette[(i * nr + j) % 4],
                           {c: (None if per.get(c) is None else 100 * per[c]) for c in configs}))
    bars(ax, configs, series, "instructions in the software store [%]", paper=100 * paper["fig2_share"],
         paper_label="paper (geomean)")
    ax.set_title("Fig. 2: share of instructions in the software (linear) store" + title_suffix)
    save(fig, "fig2_share.png")

    # Native execution time, per baseline.
    fig, axes = plt.subplots(1, nb, figsize=(7 * nb, 4), squeeze=False)
    for i, b in enumerate(baselines):
        t = d["native_time_ms"][b["key"]]
        series = [("baseline (rrt)", COLORS["rrt"], t["rrt"])]
        for r in rules:
            for key, label in STORES[:2]:
                series.append(("%s, %s rules" % (label, r["key"]), COLORS[key] if r["key"] == "ours" else
                               {"sw-linear": "#A6BDDB", "sw-hashed": "#A1D99B"}[key], t["%s:%s" % (r["key"], key)]))
        bars(axes[0][i], configs, series, "median time [ms], native", log=True)
        axes[0][i].set_title(b["title"] + title_suffix, fontsize=9)
    save(fig, "native_time.png")

    # Modelled speedups: baselines x rule sets.
    fig, axes = plt.subplots(nb, nr, figsize=(7 * nr, 4.8 * nb), squeeze=False)
    for i, b in enumerate(baselines):
        for j, r in enumerate(rules):
            s = d["modelled_speedup"][b["key"]][r["key"]]
            series = [(label, COLORS[key], s[key]) for key, label in STORES]
            series.append(("perfect-memo bound", "#CCCCCC", d["perfect"][b["key"]]))
            bars(axes[i][j], configs, series, "modelled speedup [x]", log=True, paper=paper["hw_speedup"],
                 paper_label="paper, hardware (8x)")
            axes[i][j].axhline(1.0, color="black", linewidth=0.6)
            axes[i][j].set_title("%s baseline, %s rules%s" % (b["key"], r["key"], title_suffix), fontsize=9)
    save(fig, "modelled_speedup.png")

    # Solution lengths.
    fig, axes = plt.subplots(1, nb, figsize=(7 * nb, 4), squeeze=False)
    for i, b in enumerate(baselines):
        series = []
        for r in rules:
            for key, label in (STORES[0], STORES[2]):
                series.append(("%s, %s rules" % (label, r["key"]), COLORS[key] if r["key"] == "ours" else
                               {"sw-linear": "#A6BDDB", "hw-cam": "#F4A582"}[key],
                               d["length_ratio"][b["key"]][r["key"]][key]))
        bars(axes[0][i], configs, series, "path length / baseline's", paper=paper["length_ratio_hw"],
             paper_label="paper, hardware (1.65x)")
        axes[0][i].axhline(1.0, color="black", linewidth=0.6)
        axes[0][i].set_title(b["title"] + title_suffix, fontsize=9)
    save(fig, "lengths.png")

    # US101.
    fig, ax = plt.subplots(figsize=(7, 4))
    groups = ["%s baseline\n%s rules" % (b["key"], r["key"]) for b in baselines for r in rules]
    series = []
    for key, label in STORES:
        per = {}
        for b in baselines:
            for r in rules:
                per["%s baseline\n%s rules" % (b["key"], r["key"])] = d["us101"][b["key"]][r["key"]][key]
        series.append((label, COLORS[key], per))
    bars(ax, groups, series, "modelled speedup [x]", log=True, paper=paper["us101_hw_speedup"],
         paper_label="paper, hardware (35x)")
    ax.axhline(paper["us101_sw_speedup"], color="#4C72B0", linestyle=":", linewidth=1, label="paper, software (4.3x)")
    ax.axhline(1.0, color="black", linewidth=0.6)
    ax.legend(fontsize=7)
    ax.set_xticklabels(groups, rotation=0, ha="center", fontsize=7)
    ax.set_title("USA_US101-20_1_T-1" + title_suffix)
    save(fig, "us101.png")

    # Sensitivity: speedup against the baseline's cost per iteration.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = {"paper": "o", "ours": "s"}
    for b in baselines:
        for r in rules:
            for key, label in STORES:
                pts = [(p["x"], p["y"]) for p in d["sensitivity"]
                       if p["baseline"] == b["key"] and p["rules"] == r["key"] and p["store"] == key]
                if not pts:
                    continue
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=markers.get(b["key"], "o"),
                           facecolors=COLORS[key] if r["key"] == "ours" else "none", edgecolors=COLORS[key], s=22,
                           label="%s, %s baseline, %s rules" % (label, b["key"], r["key"]))
        ipi = d["instructions_per_iteration"][b["key"]]
        pts = [(ipi[c], d["perfect"][b["key"]][c]) for c in configs
               if ipi.get(c) is not None and d["perfect"][b["key"]].get(c) is not None]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker="x", color="black", s=22,
                       label="perfect-memo bound, %s baseline" % b["key"])
    ax.axhline(1.0, color="black", linewidth=0.6)
    ax.axhline(paper["hw_speedup"], color="black", linestyle=":", linewidth=1, label="paper, hardware (8x)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("baseline instructions per iteration")
    ax.set_ylabel("modelled speedup [x]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    ax.set_title("Memo speedup against the baseline's cost per iteration" + title_suffix)
    save(fig, "sensitivity.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
