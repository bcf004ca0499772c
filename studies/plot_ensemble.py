#!/usr/bin/env python3
"""Draw a study's ensemble figure from its ensemble table (`magpile results table --json`, or
ensemble.json written by `magpile study run`).

Usage: plot_ensemble.py table.json figure.png

Panels: alpha_r, roughness, lambda and F_net in the bulk against the study's x. Each realisation is a small
grey point; the ensemble mean carries its realisation sem as the error bar. A fitted slope of [compare] is
drawn over its x range with the thesis's slope beside it, and the verdict is written under the panel. A
table with a "campaign" entry (a quick study's full campaign, from the results ledger) draws the campaign's
means as open squares beside the study's.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import finish, load_points  # noqa: E402

PANELS = [
    ("alpha_r_deg", "angle of repose $\\alpha_r$ [deg]"),
    ("roughness_d", "surface roughness [d]"),
    ("lambda_d", "decay length $\\lambda$ of $v(z)$ at $L/4$ [d]"),
    ("F_net_bulk_Fv", "$F_{net}/F_v$ in the bulk (0.2-0.8 H)"),
]


def through_centre(xs, ms, x_min):
    """A function of a slope giving the line through the centre of the points with x >= x_min, over their
    range, as ([lo, hi], [y_lo, y_hi]); None with fewer than two such points."""
    sel = [(x, m) for x, m in zip(xs, ms) if x >= x_min]
    if len(sel) < 2:
        return None
    x0 = sum(x for x, _ in sel) / len(sel)
    y0 = sum(m for _, m in sel) / len(sel)
    lo, hi = min(x for x, _ in sel), max(x for x, _ in sel)
    return lambda slope: ([lo, hi], [y0 + slope * (lo - x0), y0 + slope * (hi - x0)])


def full_panel(ax, pts, t):
    """The thesis's own surface line (the whole container, alpha_r_full_deg) beside magpile's, with its fit."""
    xs, ms, es = [], [], []
    for p in pts:
        o = p["observables"].get("alpha_r_full_deg", {})
        if o.get("mean") is None:
            continue
        xs.append(p["x"] - 0.15)  # beside magpile's point, not on it
        ms.append(o["mean"])
        es.append(o["sem"] if o.get("sem") is not None else 0.0)
    if not xs:
        return
    ax.errorbar(xs, ms, yerr=es, fmt="^", mfc="none", color="C3", capsize=3,
                label="thesis's surface line (whole container)")
    for fit in t.get("fits", []):
        if fit["observable"] != "alpha_r_full_deg" or fit.get("kind") != "slope" or fit.get("value") is None:
            continue
        line = through_centre([x + 0.15 for x in xs], ms, fit["x_min"])
        if line:
            ax.plot(*line(fit["value"]), ":", color="C3",
                    label="its fit: %.3f $\\pm$ %.3f per unit x (%s)" % (fit["value"], fit["error"] or 0, fit["verdict"]))


def main(table_path, png):
    t, pts = load_points(table_path)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), constrained_layout=True)
    for ax, (key, label) in zip(axes.flat, PANELS):
        xs, ms, es = [], [], []
        for p in pts:
            o = p["observables"][key]
            if o["mean"] is None:
                continue
            xs.append(p["x"])
            ms.append(o["mean"])
            es.append(o["sem"] if o["sem"] is not None else 0.0)
        gx, gy = [], []
        for p in pts:
            for v in p["observables"][key].get("values", []):
                if v is not None:
                    gx.append(p["x"])
                    gy.append(v)
        if gx:
            ax.plot(gx, gy, ".", color="0.6", ms=4, label="one realisation", zorder=1)
        if not xs:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center")
        else:
            ax.errorbar(xs, ms, yerr=es, fmt="o", color="C0", capsize=3, label="mean over realisations $\\pm$ sem")
        camp = t.get("campaign")
        if camp:
            cx, cm, ce = [], [], []
            for p in camp["points"]:
                o = p["observables"].get(key, {})
                if p.get("x") is None or p["point"] == "base" or o.get("mean") is None:
                    continue
                cx.append(p["x"] + 0.15)  # beside the study's point, not on it
                cm.append(o["mean"])
                ce.append(o["sem"] if o.get("sem") is not None else 0.0)
            if cx:
                ax.errorbar(cx, cm, yerr=ce, fmt="s", mfc="none", color="C2", capsize=3,
                            label="campaign %s (results ledger)" % camp["study"])
        for fit in t.get("fits", []):
            if fit["observable"] != key or fit.get("value") is None:
                continue
            if fit.get("kind") == "mean":  # a thesis value at one point: drawn there, with its band
                ax.errorbar([fit["x_min"] - 0.15], [fit["thesis"]], yerr=[fit["tolerance"]], fmt="*", color="k", ms=9,
                            capsize=3, label="thesis %.2f $\\pm$ %.2f at %g: %s" % (fit["thesis"], fit["tolerance"], fit["x_min"],
                                                                             fit["verdict"]))
                continue
            line = through_centre(xs, ms, fit["x_min"])
            if not line:
                continue
            ax.plot(*line(fit["value"]), "-", color="C1",
                    label="fit: %.3f $\\pm$ %.3f per unit x" % (fit["value"], fit["error"] or 0))
            ax.plot(*line(fit["thesis"]), "--", color="k", label="thesis slope %.2f (through the same centre)" % fit["thesis"])
            ax.set_title("slope over x >= %g: %s" % (fit["x_min"], fit["verdict"]), fontsize=9)
        if key == "alpha_r_deg":
            full_panel(ax, pts, t)
        ax.set_xlabel(t.get("x") or "x")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if xs and key == "alpha_r_deg":
            # Its legend is long: room above the data for it, so that it covers none.
            y0, y1 = ax.get_ylim()
            ax.set_ylim(y0, y1 + 1.1 * (y1 - y0))
            ax.legend(fontsize=7, loc="upper left")
        elif xs:
            ax.legend(fontsize=7, loc="best")
    finish(fig, t, pts, png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
