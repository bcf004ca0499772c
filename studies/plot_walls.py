#!/usr/bin/env python3
"""Draw the forces on the front and back walls of static 3D beds (thesis §4.3.3, Figs 4.22-4.23) from an
ensemble table (`magpile results table --json`): F_a/(m g), F_w/(m g) and their sum against R, one line per
container width (mean over realisations, error bars the realisations' sem), and F_a/F_v.

Usage: plot_walls.py table.json figure.png
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import finish, load_points  # noqa: E402

PANELS = [
    ("wall_attraction_Fa_mg", "$F_a$ / (m g): transverse magnetic force, towards the bulk +"),
    ("wall_normal_Fw_mg", "$F_w$ / (m g): normal force on the wall"),
    ("wall_sum_mg", "($F_a + F_w$) / (m g)"),
    ("wall_attraction_Fa_Fv", "$F_a$ / $F_v$"),
]


def main(table_path, png):
    t, pts = load_points(table_path)
    widths = sorted({p.get("swept", {}).get("container.width") for p in pts} - {None})
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    drawn = 0
    for ax, (key, label) in zip(axes.flat, PANELS):
        for i, w in enumerate(widths or [None]):
            rows = [p for p in pts if w is None or p.get("swept", {}).get("container.width") == w]
            rows = [p for p in rows if p["observables"].get(key, {}).get("mean") is not None]
            if not rows:
                continue
            ax.errorbar([p["x"] for p in rows], [p["observables"][key]["mean"] for p in rows],
                        yerr=[p["observables"][key]["sem"] or 0.0 for p in rows], fmt="o-", lw=0.8, capsize=3, color="C%d" % i,
                        label="W = %.3g mm" % (1e3 * w) if w else "all points")
            drawn += 1
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_xlabel(t.get("plot", {}).get("x_label") or t.get("x") or "x")
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    if not drawn:
        sys.exit("plot_walls.py: no point of the table has wall forces")
    finish(fig, t, pts, png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
