#!/usr/bin/env python3
"""Draw a study's velocity profiles at x = L/4 against depth (thesis Figs 4.13, 4.17, 4.20) from its ensemble
table (`magpile results table --json`, or what `magpile results plot` hands it).

Usage: plot_velocity_profiles.py table.json figure.png

Panels: the horizontal velocity v_x(z) per R on a log scale (the realisations' mean, a band of +- their sem;
dashed, the exponential with the mean decay length lambda_vx through the surface bin); v_x(z) / v_x(surface),
where a change of shape shows; and lambda(R) of v_x and of the speed, with the thesis's lambda(0) and each
comparison's verdict.
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import finish, load_points  # noqa: E402


def profile(p, key):
    """(depths, means, sems) of a point's mean profile, bins with a positive mean only (log scale)."""
    pr = p.get("profiles", {})
    if key not in pr or "depth_d" not in pr:
        return [], [], []
    rows = [(z, m, s or 0.0) for z, m, s in zip(pr["depth_d"]["mean"], pr[key]["mean"], pr[key]["sem"])
            if z is not None and m is not None and m > 0]
    return tuple(map(list, zip(*rows))) if rows else ([], [], [])


def main(table_path, png):
    t, pts = load_points(table_path)
    fig, (a_log, a_norm, a_lam) = plt.subplots(1, 3, figsize=(14, 5), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    xs = [p["x"] for p in pts]
    lo, hi = (min(xs), max(xs)) if xs else (0, 1)
    smallest = []
    for p in pts:
        z, m, s = profile(p, "vx_m_s")
        if not z:
            continue
        smallest.append(min(m))
        c = cmap((p["x"] - lo) / (hi - lo) if hi > lo else 0.5)
        a_log.plot(m, z, "-", color=c, lw=1.4, label="R = %g (n = %d)" % (p["x"], p["realisations"]))
        a_log.fill_betweenx(z, [max(a - b, 1e-9) for a, b in zip(m, s)], [a + b for a, b in zip(m, s)], color=c, alpha=0.2, lw=0)
        lam = p["observables"].get("lambda_vx_d", {}).get("mean")
        if lam:
            zz = [z[0] + k * 0.5 for k in range(int(3 * lam / 0.5) + 1)]
            a_log.plot([m[0] * math.exp(-(q - z[0]) / lam) for q in zz], zz, "--", color=c, lw=0.8)
        a_norm.plot([v / m[0] for v in m], z, "-", color=c, lw=1.4, label="R = %g" % p["x"])
    for ax in (a_log, a_norm):
        ax.invert_yaxis()
        ax.set_ylabel("depth below the surface at L/4 [d]")
        ax.grid(alpha=0.3)
    a_log.set_xscale("log")
    if smallest:  # a band wider than its mean reaches zero: the axis ends a little below the smallest mean
        a_log.set_xlim(left=min(smallest) / 3)
    a_log.set_xlabel("$v_x$ at L/4 [m/s] (dashed: exp(-z / $\\lambda_{vx}$))")
    a_log.legend(fontsize=7, loc="lower right")
    a_norm.set_xlabel("$v_x / v_x$(surface bin)")
    a_norm.legend(fontsize=7, loc="lower right")

    for key, label, colour, shift in (("lambda_vx_d", "$\\lambda$ of $v_x$", "C0", 0.0), ("lambda_d", "$\\lambda$ of the speed", "C1", 0.15)):
        rows = [(p["x"], p["observables"][key]) for p in pts if p["observables"].get(key, {}).get("mean") is not None]
        if rows:
            a_lam.errorbar([x + shift for x, _ in rows], [o["mean"] for _, o in rows], yerr=[o["sem"] or 0.0 for _, o in rows],
                           fmt="o", color=colour, capsize=3, label=label + ", mean over realisations $\\pm$ sem")
        for fit in t.get("fits", []):
            if fit["observable"] == key and fit.get("kind") == "mean":
                a_lam.errorbar([fit["x_min"] - 0.3 + shift], [fit["thesis"]], yerr=[fit["tolerance"]], fmt="*", color="k", ms=9,
                               capsize=3, label="thesis %.1f d at R = %g vs %s: %s" % (fit["thesis"], fit["x_min"], label, fit["verdict"]))
    a_lam.set_xlabel("cohesion strength R" if t.get("x") == "magnet.R" else (t.get("x") or "x"))
    a_lam.set_ylabel("decay length $\\lambda$ [d] (exp fit over 0-0.8 H)")
    a_lam.grid(alpha=0.3)
    a_lam.legend(fontsize=7, loc="upper left")
    finish(fig, t, pts, png, width=140)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
