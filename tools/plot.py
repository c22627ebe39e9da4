#!/usr/bin/env python3
"""Draw mortonplan plot data (written by `mortonplan plot`, schema in docs/cli.md) to PNG/SVG/PDF.

usage: plot.py DATA.json OUT.(png|svg|pdf)

Map and lanelets, static obstacles in grey, dynamic obstacle footprints at integer steps shaded by
time (colormap + colorbar "t [steps]"), the path coloured by time, start and goal regions; equal aspect.
Errors: one line on stderr, exit 2 (bad usage / data) or 3 (matplotlib missing).
"""
import json
import sys


def fail(msg, code=2):
    sys.stderr.write(msg + "\n")
    sys.exit(code)


def main(argv):
    if len(argv) != 3:
        fail("usage: plot.py DATA.json OUT.(png|svg|pdf)")
    data_file, out = argv[1], argv[2]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import LineCollection, PolyCollection
        from matplotlib.colors import Normalize
        from matplotlib.patches import Circle, Polygon
    except ImportError as e:
        fail("matplotlib is not available for python3 (install python3-matplotlib): %s" % e, 3)
    try:
        with open(data_file) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        fail("%s: cannot read plot data: %s" % (data_file, e))

    t0, t1 = d.get("t_range", [0, 1])
    if t1 <= t0:
        t1 = t0 + 1
    norm = Normalize(vmin=t0, vmax=t1)
    cmap = plt.get_cmap("viridis")

    fig, ax = plt.subplots(figsize=(8, 8))
    lanelets = d.get("lanelets", [])
    if lanelets:
        ax.add_collection(PolyCollection(lanelets, facecolors="#eeeeee", edgecolors="#999999", linewidths=0.5,
                                         zorder=0))
    eb = d.get("explicit_bounds")
    if eb:
        ax.add_patch(Polygon([[eb[0], eb[1]], [eb[2], eb[1]], [eb[2], eb[3]], [eb[0], eb[3]]], closed=True,
                             fill=False, edgecolor="black", linestyle="--", linewidth=0.8))
    statics = d.get("static_obstacles", [])
    if statics:
        ax.add_collection(PolyCollection(statics, facecolors="#555555", edgecolors="black", linewidths=0.5, zorder=2))
    polys, colors = [], []
    for o in d.get("obstacles", []):
        for p in o["polygons"]:
            polys.append(p)
            colors.append(cmap(norm(o["t"])))
    if polys:
        ax.add_collection(PolyCollection(polys, facecolors=colors, edgecolors=colors, alpha=0.25, linewidths=0.3,
                                         zorder=3))
    for g in d.get("goals", []):
        for p in g.get("polygons", []):
            ax.add_patch(Polygon(p, closed=True, facecolor="#ff7f0e", alpha=0.35, edgecolor="#d62728", zorder=4))
        for p in g.get("points", []):
            ax.plot([p[0]], [p[1]], marker="X", color="#d62728", markersize=10, zorder=4)
    path = d.get("path", [])
    if len(path) >= 2:
        segs = [[path[i][:2], path[i + 1][:2]] for i in range(len(path) - 1)]
        # A dark casing keeps the time-coloured path visible over obstacles drawn in the same colours.
        ax.add_collection(LineCollection(segs, colors="black", linewidths=4.0, zorder=5.5))
        lc = LineCollection(segs, cmap=cmap, norm=norm, linewidths=2.0, zorder=6)
        lc.set_array([0.5 * (path[i][2] + path[i + 1][2]) for i in range(len(path) - 1)])
        ax.add_collection(lc)
        r = d.get("radius", 0.0)
        if r > 0:
            for w in path[:: max(1, len(path) // 50)]:
                ax.add_patch(Circle(w[:2], r, fill=False, edgecolor=cmap(norm(w[2])), linewidth=0.5, zorder=5))
        ax.plot([path[-1][0]], [path[-1][1]], marker="*", color="#d62728", markersize=12, zorder=7, label="end")
    start = d.get("start")
    if start:
        ax.plot([start[0]], [start[1]], marker="o", color="#2ca02c", markersize=9, zorder=7, label="start")
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    sm.set_array([])
    fig.colorbar(sm, ax=ax, fraction=0.046, pad=0.04).set_label("t [steps]")

    b = d.get("bounds", [0, 0, 1, 1])
    w, h = max(b[2] - b[0], 1e-9), max(b[3] - b[1], 1e-9)
    m = 0.03 * max(w, h)
    ax.set_xlim(b[0] - m, b[2] + m)
    ax.set_ylim(b[1] - m, b[3] + m)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(d.get("title", ""))
    if start or len(path) >= 2:
        ax.legend(loc="upper left", fontsize=8)
    try:
        fig.savefig(out, dpi=120, bbox_inches="tight")
    except (OSError, ValueError) as e:
        fail("%s: cannot write image: %s" % (out, e))


if __name__ == "__main__":
    main(sys.argv)
