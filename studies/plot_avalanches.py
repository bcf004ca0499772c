#!/usr/bin/env python3
"""Draw the fed continuum column against the DEM's avalanches (`magpile results avalanches --json`).

Usage: plot_avalanches.py report.json figure.png

One row of panels per pile geometry (the study's other swept keys), against R: the avalanche rate, the mean
drop of the angle per avalanche, the share of the feed the avalanche drops carry (1: pure stick-slip, every
fed grain leaves in an avalanche; 0: steady flow), and the angle: the DEM's alpha_r against the fed column's
angle at the end of its run (a steady flow's angle when it does not arrest). The DEM's realisation means carry
their errors; the column is the line. The R = 0 panel title gives the column's critical feed (below it the
column sticks and slips) against the DEM's feed.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEM = dict(color="tab:blue", marker="o", capsize=3, linestyle="none", label="DEM (realisation mean)")
COLUMN = dict(color="tab:red", marker="s", linewidth=2, label="fed column (calibrated at R = 0)")


def value(m):
    return m["value"] if m["value"] is not None else float("nan")


def error(m):
    return m["err"] if m["err"] is not None else 0.0


def nan(v):
    return v if v is not None else float("nan")


def main(src, dst):
    rep = json.load(open(src))
    groups = [g for g in rep["groups"] if "rows" in g]
    if not groups:
        sys.exit("plot_avalanches.py: no group with rows in " + src)
    fig, axes = plt.subplots(len(groups), 4, figsize=(16, 3.6 * len(groups)), squeeze=False)
    for row, g in zip(axes, groups):
        rs = g["rows"]
        R = [r["R"] for r in rs]
        panels = [
            ("avalanche rate [Hz]", [r["dem"]["rate_hz"] for r in rs], [r["column"]["rate_hz"] for r in rs]),
            ("mean drop per avalanche [deg]", [r["dem"]["drop_deg"] for r in rs], [nan(r["column"]["drop_deg"]) for r in rs]),
            ("share of the feed shed in drops", [{"value": r["dem"]["share"], "err": None} for r in rs],
             [r["column"]["share"] for r in rs]),
            ("angle [deg] (column: at t_end)", [{"value": r["alpha_r_deg"], "err": None} for r in rs],
             [nan(r["column"]["alpha_end_deg"]) for r in rs]),
        ]
        for ax, (label, dem, col) in zip(row, panels):
            ax.errorbar(R, [value(m) for m in dem], yerr=[error(m) for m in dem], **DEM)
            ax.plot(R, col, **COLUMN)
            ax.set_xlabel("R")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        zero = next((r for r in rs if r["R"] == 0), None)
        title = g["group"] or "the sweep"
        if zero is not None:
            qc = zero["critical_feed_m_s"]
            title += ": feed %.2f mm/s, column sticks below %s" % (
                1e3 * zero["feed_rate_m_s"], "%.2f mm/s" % (1e3 * qc) if qc is not None else "(not found)")
        row[0].set_title(title, loc="left", fontsize=10)
    axes[0][0].legend(fontsize=8)
    fig.suptitle("%s: the fed continuum column against the DEM's avalanches" % rep.get("study", ""))
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
