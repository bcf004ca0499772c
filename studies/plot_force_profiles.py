#!/usr/bin/env python3
"""Draw the magnetic force profiles of a study against height (thesis Figs 4.10 and 4.12) from its
ensemble table (`magpile results table --json`, or what `magpile results plot` hands it).

Usage: plot_force_profiles.py table.json figure.png

Panels: F_total(h) per grain (Fig 4.10) and F_net(h) per neighbour (Fig 4.12) against the normalised height
h/H in the pile, one line per R (the realisations' mean, a band of +- their sem), with the thesis's bulk value
(F_18 = -1.76 F_v; F_net ~ -0.4 F_v, bulk grains within -0.25 to -0.5 F_v); a third panel has the bulk means
against R with each point's verdict. Attraction is negative (magpile's sign; the thesis quotes magnitudes).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import finish, load_points  # noqa: E402

PROFILES = [
    ("F_total_Fv", "$F_{total}$ per grain [$F_v$] (Fig 4.10)", -1.76, None),
    ("F_net_Fv", "$F_{net}$ per neighbour [$F_v$] (Fig 4.12)", -0.4, (-0.5, -0.25)),
]
BULK = [("F_total_bulk_Fv", "$F_{total}$", "C0"), ("F_net_bulk_Fv", "$F_{net}$", "C3")]


def profile_panel(ax, pts, key, label, thesis, band):
    cmap = plt.get_cmap("viridis")
    xs = [p["x"] for p in pts]
    lo, hi = (min(xs), max(xs)) if xs else (0, 1)
    drawn = 0
    for p in pts:
        pr = p.get("profiles", {})
        if key not in pr or "height_norm" not in pr:
            continue
        h = pr["height_norm"]["mean"]
        m, s = pr[key]["mean"], pr[key]["sem"]
        rows = [(hh, mm, ss or 0.0) for hh, mm, ss in zip(h, m, s) if hh is not None and mm is not None]
        if not rows:
            continue
        c = cmap((p["x"] - lo) / (hi - lo) if hi > lo else 0.5)
        hh, mm, ss = zip(*rows)
        ax.plot(mm, hh, "-", color=c, lw=1.4, label="R = %g (n = %d)" % (p["x"], p["realisations"]))
        ax.fill_betweenx(hh, [a - b for a, b in zip(mm, ss)], [a + b for a, b in zip(mm, ss)], color=c, alpha=0.2, lw=0)
        drawn += 1
    if band:
        ax.axvspan(band[0], band[1], color="0.85", zorder=0, label="thesis: bulk grains %.2f to %.2f" % band)
    ax.axvline(thesis, color="k", ls="--", label="thesis bulk %.2f" % thesis)
    ax.axhspan(0.2, 0.8, color="C1", alpha=0.06, zorder=0, label="bulk (0.2-0.8 H) of the comparison")
    ax.set_xlabel(label)
    ax.set_ylabel("height in the pile h / H at L/4")
    ax.grid(alpha=0.3)
    if drawn:
        ax.legend(fontsize=7, loc="best")
    else:
        ax.text(0.5, 0.5, "no profiles", transform=ax.transAxes, ha="center")


def bulk_panel(ax, pts, fits):
    for key, label, colour in BULK:
        rows = [(p["x"], p["observables"][key]) for p in pts if p["observables"].get(key, {}).get("mean") is not None]
        if not rows:
            continue
        ax.errorbar([x for x, _ in rows], [o["mean"] for _, o in rows], yerr=[o["sem"] or 0.0 for _, o in rows],
                    fmt="o", color=colour, capsize=3, label=label + " in the bulk, mean over realisations $\\pm$ sem")
        for f in fits:
            if f["observable"] == key and f.get("kind") == "mean":
                ax.axhspan(f["thesis"] - f["tolerance"], f["thesis"] + f["tolerance"], color=colour, alpha=0.1, lw=0)
                ax.axhline(f["thesis"], color=colour, ls="--", lw=0.8)
                ax.annotate(f["verdict"].split(" ")[0], (f["x_min"], f["value"]), fontsize=6, rotation=90,
                            xytext=(4, 6), textcoords="offset points", color=colour)
    ax.set_xlabel("cohesion strength R")
    ax.set_ylabel("bulk force [$F_v$] (dashed: thesis, band: tolerance)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="center right")


def main(table_path, png):
    t, pts = load_points(table_path)
    fig, axes = plt.subplots(1, 3, figsize=(14, 5), constrained_layout=True)
    for ax, (key, label, thesis, band) in zip(axes, PROFILES):
        profile_panel(ax, pts, key, label, thesis, band)
    bulk_panel(axes[2], pts, t.get("fits", []))
    finish(fig, t, pts, png, width=140)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
