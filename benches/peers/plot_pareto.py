#!/usr/bin/env python3
"""Draws the speed-versus-error frontier of docs/performance.jsonl.

One panel per (scene, model, paths) group with at least two measured
methods: median time against relative RMS error, log-log, the Pareto
frontier joined by a line, the planner's pick ringed.

Usage: plot_pareto.py performance.jsonl out.png
"""
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
    groups = defaultdict(list)
    for r in rows:
        if r.get("median_s") and r.get("rel_rms_error"):
            groups[(r["scene"], r["model"], r["paths"])].append(r)
    keys = sorted(k for k, v in groups.items() if len({r["method"] for r in v}) >= 2)
    cols = 3
    rows_n = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(5 * cols, 4 * rows_n), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        pts = groups[key]
        methods = sorted({r["method"] for r in pts})
        for m in methods:
            sel = [r for r in pts if r["method"] == m]
            ax.scatter([r["median_s"] for r in sel], [r["rel_rms_error"] for r in sel], label=m, s=25)
        chosen = [r for r in pts if r.get("chosen")]
        ax.scatter([r["median_s"] for r in chosen], [r["rel_rms_error"] for r in chosen], s=120,
                   facecolors="none", edgecolors="k", label="planner")
        front = sorted(pts, key=lambda r: r["median_s"])
        best, line = float("inf"), []
        for r in front:
            if r["rel_rms_error"] < best:
                best = r["rel_rms_error"]
                line.append(r)
        ax.plot([r["median_s"] for r in line], [r["rel_rms_error"] for r in line], "k--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("median time per cube [s]")
        ax.set_ylabel("relative RMS error")
        ax.set_title(f"{key[0]}, {key[1]}, P = {key[2]}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
