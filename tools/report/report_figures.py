#!/usr/bin/env python3
"""Figures of a sweep report: bar charts with 95% bootstrap error bars, like
the paper's Figs. pedestrian_street, 201world and sim_velocity.

Usage: python3 tools/report/report_figures.py DIR

Reads DIR/figures/stats.csv (written by `asaa report`: scenario, variant,
paradigm, metric, label, mean, lo, hi, n) and writes, per scenario (and
variant), DIR/figures/<scenario>[__<variant>].png: collisions, collisions
while moving, crashes and mean speed per paradigm; and from
DIR/figures/causes.csv (scenario, variant, paradigm, cause, total, runs)
DIR/figures/<scenario>[__<variant>]_causes.png: the collisions per run by
cause per paradigm, stacked; and from DIR/figures/forest.csv (scenario,
variant, change, lo, hi, n, p, paper) DIR/figures/forest.png when the sweep
has two variants or more: per scenario, each variant's paired change of
collisions while moving of asaa against yaw_velocity with its 95% interval,
one row per variant, a line at 0 and one at the paper's figure; and from
DIR/figures/hover.csv DIR/figures/hover.png: per scenario x variant the time
without a path by place and the map's false occupied voxels by kind, per
paradigm, stacked. The statistics are computed once, in C++
(tools/report/stats.cpp, tools/report/report.cpp); this script only draws. The PNGs carry
no metadata, so the same input gives the same bytes.

Exit codes: 0 done, 2 bad input, 3 matplotlib missing (Debian:
python3-matplotlib).
"""

import csv
import math
import os
import sys

METRICS = ["collisions", "collisions_moving", "crashes", "mean_speed_mps"]
PARADIGM_ORDER = ["asaa", "rotating_velocity", "yaw_planned", "yaw_velocity"]
CAUSES = ["hover", "unseen_static", "mapped_static", "untracked_pedestrian", "tracked_pedestrian"]
CAUSE_COLOURS = {
    "hover": "#a6cee3",
    "unseen_static": "#b15928",
    "mapped_static": "#fdbf6f",
    "untracked_pedestrian": "#e31a1c",
    "tracked_pedestrian": "#6a3d9a",
}
COLOURS = {
    "asaa": "#1b9e77",
    "rotating_velocity": "#7570b3",
    "yaw_planned": "#d95f02",
    "yaw_velocity": "#666666",
}


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return math.nan
    return v if math.isfinite(v) else math.nan


def main(argv):
    if len(argv) != 2:
        print("usage: report_figures.py DIR", file=sys.stderr)
        return 2
    out_dir = os.path.join(argv[1], "figures")
    stats_path = os.path.join(out_dir, "stats.csv")
    try:
        with open(stats_path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"report_figures: {stats_path}: {e.strerror}", file=sys.stderr)
        return 2
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("report_figures: matplotlib is not installed (apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 3

    # (scenario, variant) -> metric -> paradigm -> (mean, lo, hi, label)
    panels = {}
    order = []
    variants = set()
    for r in rows:
        key = (r["scenario"], r["variant"])
        variants.add(r["variant"])
        if key not in panels:
            panels[key] = {}
            order.append(key)
        panels[key].setdefault(r["metric"], {})[r["paradigm"]] = (
            number(r["mean"]), number(r["lo"]), number(r["hi"]), r["label"])

    for scenario, variant in order:
        data = panels[(scenario, variant)]
        paradigms = sorted({p for m in data.values() for p in m},
                           key=lambda p: (PARADIGM_ORDER.index(p) if p in PARADIGM_ORDER else 99, p))
        fig, axes = plt.subplots(1, len(METRICS), figsize=(3.2 * len(METRICS), 3.4))
        for ax, metric in zip(axes, METRICS):
            cells = data.get(metric, {})
            means, err_lo, err_hi, label = [], [], [], metric
            for p in paradigms:
                mean, lo, hi, label = cells.get(p, (math.nan, math.nan, math.nan, metric))
                means.append(0.0 if math.isnan(mean) else mean)
                err_lo.append(0.0 if math.isnan(lo) else max(0.0, mean - lo))
                err_hi.append(0.0 if math.isnan(hi) else max(0.0, hi - mean))
            x = range(len(paradigms))
            ax.bar(x, means, yerr=[err_lo, err_hi], capsize=4,
                   color=[COLOURS.get(p, "#999999") for p in paradigms], edgecolor="black", linewidth=0.5)
            ax.set_xticks(list(x))
            ax.set_xticklabels([p.replace("_", "\n") for p in paradigms], fontsize=8)
            ax.set_title(label + (" per run" if metric != "mean_speed_mps" else ""), fontsize=9)
            ax.set_ylim(bottom=0.0)
            ax.grid(axis="y", alpha=0.3)
        title = scenario if len(variants) <= 1 else f"{scenario}, {variant}"
        fig.suptitle(f"{title}: mean and 95% bootstrap interval", fontsize=10)
        fig.tight_layout()
        name = scenario if len(variants) <= 1 else f"{scenario}__{variant}"
        name = "".join(c if c.isalnum() or c in "_-.=," else "_" for c in name)
        save(fig, out_dir, name)
        plt.close(fig)

    # collisions by cause, stacked per paradigm
    causes_path = os.path.join(out_dir, "causes.csv")
    if os.path.exists(causes_path):
        with open(causes_path, newline="") as f:
            crow = list(csv.DictReader(f))
        cpanels, corder = {}, []
        for r in crow:
            key = (r["scenario"], r["variant"])
            if key not in cpanels:
                cpanels[key] = {}
                corder.append(key)
            runs = number(r["runs"])
            per_run = number(r["total"]) / runs if runs and runs > 0 else math.nan
            cpanels[key].setdefault(r["paradigm"], {})[r["cause"]] = per_run
        for scenario, variant in corder:
            data = cpanels[(scenario, variant)]
            paradigms = sorted(data, key=lambda p: (PARADIGM_ORDER.index(p) if p in PARADIGM_ORDER else 99, p))
            fig, ax = plt.subplots(figsize=(6.4, 3.4))
            bottom = [0.0] * len(paradigms)
            x = list(range(len(paradigms)))
            for cause in CAUSES:
                vals = [data[p].get(cause, 0.0) for p in paradigms]
                vals = [0.0 if math.isnan(v) else v for v in vals]
                ax.bar(x, vals, bottom=bottom, color=CAUSE_COLOURS[cause], edgecolor="black", linewidth=0.5,
                       label=cause.replace("_", " "))
                bottom = [b + v for b, v in zip(bottom, vals)]
            ax.set_xticks(x)
            ax.set_xticklabels([p.replace("_", "\n") for p in paradigms], fontsize=8)
            ax.set_ylabel("collisions per run", fontsize=9)
            ax.set_ylim(bottom=0.0)
            ax.grid(axis="y", alpha=0.3)
            ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
            title = scenario if len(variants) <= 1 else f"{scenario}, {variant}"
            ax.set_title(f"{title}: collisions by cause (mean per run)", fontsize=10)
            fig.tight_layout()
            name = (scenario if len(variants) <= 1 else f"{scenario}__{variant}") + "_causes"
            name = "".join(c if c.isalnum() or c in "_-.=," else "_" for c in name)
            save(fig, out_dir, name)
            plt.close(fig)
    forest(plt, out_dir)
    hover(plt, out_dir)
    return 0


HOVER_PLACES = [("no_path_at_start_fraction", "at start", "#a6cee3"),
                ("no_path_near_static_fraction", "within D_min", "#b15928"),
                ("no_path_near_walker_fraction", "walker < 1.5 m", "#e31a1c"),
                ("no_path_elsewhere_fraction", "elsewhere", "#cccccc")]
MAP_FALSE = [("map_false_pedestrian", "walker residue", "#e31a1c"),
             ("map_false_near_static", "near static", "#fdbf6f"),
             ("map_false_floating", "floating", "#6a3d9a")]


def hover(plt, out_dir):
    """hover.png from hover.csv: per scenario (and variant), the time without a
    path by place, and the map's false occupied share by kind, per paradigm."""
    path = os.path.join(out_dir, "hover.csv")
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    panels, order = {}, []
    for r in rows:
        key = (r["scenario"], r["variant"])
        if key not in panels:
            panels[key] = {}
            order.append(key)
        panels[key].setdefault(r["paradigm"], {})[r["column"]] = number(r["mean"])
    if not order:
        return
    fig, axes = plt.subplots(len(order), 2, figsize=(10.0, 2.8 * len(order)), squeeze=False)
    for row, (scenario, variant) in enumerate(order):
        data = panels[(scenario, variant)]
        paradigms = sorted(data, key=lambda p: (PARADIGM_ORDER.index(p) if p in PARADIGM_ORDER else 99, p))
        x = list(range(len(paradigms)))
        for col, (parts, title) in enumerate([(HOVER_PLACES, "time without a path, by place"),
                                              (MAP_FALSE, "false occupied voxels, by kind")]):
            ax = axes[row][col]
            bottom = [0.0] * len(paradigms)
            for key, label, colour in parts:
                vals = [data[p].get(key, math.nan) for p in paradigms]
                vals = [0.0 if math.isnan(v) else v for v in vals]
                ax.bar(x, vals, bottom=bottom, color=colour, edgecolor="black", linewidth=0.5, label=label)
                bottom = [b + v for b, v in zip(bottom, vals)]
            ax.set_xticks(x)
            ax.set_xticklabels([p.replace("_", "\n") for p in paradigms], fontsize=7)
            ax.set_ylabel("share", fontsize=8)
            ax.set_ylim(bottom=0.0)
            ax.grid(axis="y", alpha=0.3)
            ax.legend(fontsize=6, loc="upper right")
            ax.set_title(f"{scenario}, {variant}: {title}", fontsize=8)
    fig.tight_layout()
    save(fig, out_dir, "hover")
    plt.close(fig)


def forest(plt, out_dir):
    """The sensitivity forest plot, from forest.csv (two variants or more)."""
    path = os.path.join(out_dir, "forest.csv")
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    scenarios = []
    for r in rows:
        if r["scenario"] not in scenarios:
            scenarios.append(r["scenario"])
    if len({r["variant"] for r in rows}) < 2:
        return
    most = max(sum(1 for r in rows if r["scenario"] == s) for s in scenarios)
    fig, axes = plt.subplots(1, len(scenarios), figsize=(5.2 * len(scenarios), 0.9 + 0.32 * most), squeeze=False)
    for ax, scenario in zip(axes[0], scenarios):
        here = [r for r in rows if r["scenario"] == scenario]
        y = list(range(len(here)))[::-1]
        for yi, r in zip(y, here):
            c, lo, hi = (100.0 * number(r[k]) for k in ("change", "lo", "hi"))
            if math.isnan(c):
                why = "no pairs (not run)" if number(r["n"]) == 0 else "no events in the reference"
                ax.text(0.0, yi, why, fontsize=7, va="center")
                continue
            ax.errorbar([c], [yi], xerr=[[max(0.0, c - lo)], [max(0.0, hi - c)]], fmt="o", color="#1b9e77",
                        ecolor="black", capsize=3, markersize=4)
        ax.axvline(0.0, color="black", linewidth=0.8)
        paper = number(here[0]["paper"]) if here else math.nan
        if not math.isnan(paper):
            ax.axvline(100.0 * paper, color="#e31a1c", linestyle="--", linewidth=1.0,
                       label=f"paper {100.0 * paper:+.0f}%")
            ax.legend(fontsize=7, loc="lower right")
        ax.set_yticks(y)
        ax.set_yticklabels([f"{r['variant']} (n={r['n']}, p={number(r['p']):.2f})" for r in here], fontsize=7)
        ax.set_xlabel("collisions while moving, asaa vs yaw_velocity (%)", fontsize=8)
        ax.set_title(f"{scenario}: paired change, 95% interval", fontsize=9)
        ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    save(fig, out_dir, "forest")
    plt.close(fig)


def save(fig, out_dir, name):
    """Writes fig as out_dir/name.png, atomically, without metadata (reproducible bytes)."""
    tmp = os.path.join(out_dir, f".{name}.tmp.png")
    fig.savefig(tmp, dpi=110, metadata={"Software": None})
    os.replace(tmp, os.path.join(out_dir, name + ".png"))  # atomic, like every output


if __name__ == "__main__":
    sys.exit(main(sys.argv))
