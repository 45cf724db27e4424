#!/usr/bin/env python3
"""The figure of `asaa bench --scaling`: the closed loop's CPU per simulated
second, stacked by module, against each axis (pedestrians, image pixels, map
voxels), one panel per axis, log-scaled work on x.

Usage: python3 tools/bench/bench_figure.py SCALING.json OUT.png

Reads the JSON `asaa bench --scaling` writes (points with axis, value,
pedestrians, width, height, map_voxels_per_axis, cpu_ms_per_s per module and
total) and only draws. Exit codes: 0 done, 2 bad input, 3 matplotlib missing
(Debian: python3-matplotlib).
"""

import json
import sys

AXES = [
    ("pedestrians", "pedestrians", lambda p: p["pedestrians"]),
    ("image", "image pixels", lambda p: p["width"] * p["height"]),
    ("map", "map voxels", lambda p: p["map_voxels_per_axis"] ** 3),
]
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
           "#bcbd22", "#c7c7c7"]


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        with open(sys.argv[1]) as f:
            data = json.load(f)
        modules = data["modules"]
        points = data["points"]
    except (OSError, ValueError, KeyError) as e:
        print(f"bench_figure: {sys.argv[1]}: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench_figure: python3-matplotlib is not installed", file=sys.stderr)
        return 3
    axes = [a for a in AXES if any(p["axis"] == a[0] for p in points)]
    fig, panels = plt.subplots(1, max(1, len(axes)), figsize=(4.2 * max(1, len(axes)), 4.0), squeeze=False)
    for panel, (axis, label, work) in zip(panels[0], axes):
        pts = [p for p in points if p["axis"] == axis]
        xs = list(range(len(pts)))
        bottom = [0.0] * len(pts)
        for k, m in enumerate(modules):
            ys = [p["cpu_ms_per_s"][m] for p in pts]
            panel.bar(xs, ys, bottom=bottom, color=COLOURS[k % len(COLOURS)], label=m, width=0.7)
            bottom = [b + y for b, y in zip(bottom, ys)]
        panel.set_xticks(xs)
        panel.set_xticklabels([f"{p['value']}\n({work(p):,})" for p in pts], fontsize=8)
        panel.set_xlabel(label)
        panel.set_ylabel("CPU ms per simulated second")
        panel.grid(axis="y", alpha=0.3)
    panels[0][-1].legend(fontsize=7, loc="upper left", frameon=False)
    fig.suptitle(f"closed loop ({data.get('scenario', '')}, {data.get('paradigm', '')}): "
                 f"{data.get('sim_seconds', 0)} s per point, median of {data.get('reps', 0)}; "
                 f"load {data.get('load_average', 0):.2f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110, metadata={"Software": None})
    return 0


if __name__ == "__main__":
    sys.exit(main())
