#!/usr/bin/env python3
"""Draw the figure of a study whose slopes or minima are fitted per group (a [compare] slope or minimum with
group = "<key>": studies/slope_fits.hpp, studies/minimum_fits.hpp) from its ensemble table (`magpile results
table --json`, or ensemble.json).

Usage: plot_grouped.py table.json figure.png

One row of two panels per grouped slope: the observable against the study's x for each group value (the
realisations' means with their sem, each group's fitted slope through its points' centre: thesis Fig 4.15,
Figs 4.18-4.21), and the fitted slopes against the group key (thesis Fig 4.16) with the 1/key law and the
constant where the comparison tests the law, the thesis's slope where it gives one, and the verdicts. For a
minimum (thesis Figs 4.24-4.26, the 3D dip): the observable per group with each parabola's vertex marked,
and the vertices' positions and the dips' depths against the group key.
"""
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import SYMBOLS, finish, in_d, key_label, load_points, observable_label, value_text  # noqa: E402


def same(a, b):
    """Group values as the table writes them: numbers compared as numbers."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= 1e-12 * max(abs(a), abs(b), 1.0)
    return a == b


def wrapped(title, width=70):
    return "\n".join(textwrap.wrap(title, width))


def selected(value, text):
    """A swept value against a selection's text ("0.5", "hertz")."""
    try:
        return same(float(value), float(text))
    except (TypeError, ValueError):
        return str(value) == text


def in_group(p, key, value):
    return not key or (key in p.get("swept", {}) and same(p["swept"][key], value))


def sweep_panel(ax, fit, pts, t):
    key, obs = fit["group"], fit["observable"]
    for i, g in enumerate(fit["groups"]):
        rows = [p for p in pts if in_group(p, key, g["group_value"]) and p["observables"][obs]["mean"] is not None]
        if fit.get("select"):  # the points the comparison selects (e.g. walls.mu = 0.5 beside the mu_w = 0 sweep)
            rows = [p for p in rows if all(k in p.get("swept", {}) and selected(p["swept"][k], v) for k, v in fit["select"].items())]
        if not rows:
            continue
        colour = "C%d" % (i % 10)
        xs = [p["x"] for p in rows]
        ms = [p["observables"][obs]["mean"] for p in rows]
        es = [p["observables"][obs]["sem"] or 0.0 for p in rows]
        label = value_text(t, key, g["group_value"]) if key else "mean over realisations"
        ax.errorbar(xs, ms, yerr=es, fmt="o-", lw=0.6, color=colour, capsize=3, label=label)
        # The group's points that the selection leaves out (dip3d: mu_w = 0 beside mu_w = 0.5), dotted in the
        # same colour, each set of other selected values its own line: the figure the thesis draws beside it.
        others = {}
        for p in pts:
            sw = p.get("swept", {})
            if (in_group(p, key, g["group_value"]) and fit.get("select") and p["observables"][obs]["mean"] is not None
                    and not all(k in sw and selected(sw[k], v) for k, v in fit["select"].items())):
                others.setdefault(tuple((k, sw.get(k)) for k in fit["select"]), []).append(p)
        for sel_values, rows2 in sorted(others.items(), key=lambda kv: str(kv[0])):
            ax.errorbar([p["x"] for p in rows2], [p["observables"][obs]["mean"] for p in rows2],
                        yerr=[p["observables"][obs]["sem"] or 0.0 for p in rows2], fmt="s:", lw=0.9, ms=4, mfc="white",
                        color=colour, capsize=2,
                        label="%s, %s" % (label, ", ".join(value_text(t, k, v) for k, v in sel_values if v is not None)))
        if fit["kind"] == "minimum":
            if g.get("value_min") is not None:
                ax.errorbar([g["x_min"]], [g["value_min"]], xerr=[g["x_min_error"] or 0], yerr=[g.get("value_min_error") or 0],
                            fmt="v", color=colour, ms=9, mfc="white", capsize=2)
            continue
        sel = [(x, m) for x, m in zip(xs, ms) if x >= fit["x_min"]]
        if g.get("value") is not None and len(sel) >= 2:
            x0 = sum(x for x, _ in sel) / len(sel)
            y0 = sum(m for _, m in sel) / len(sel)
            lo, hi = min(x for x, _ in sel), max(x for x, _ in sel)
            ax.plot([lo, hi], [y0 + g["value"] * (lo - x0), y0 + g["value"] * (hi - x0)], "--", color=colour, lw=1.2)
    x, group = key_label(t, t.get("x")), SYMBOLS.get(key, key)
    ax.set_xlabel(t.get("plot", {}).get("x_label") or x)
    ax.set_ylabel(observable_label(obs))
    if fit["kind"] == "minimum":
        ax.set_title(wrapped("%s against %s per %s (open triangles: the parabola's minimum through the lowest three)" % (observable_label(obs), x, group)),
                     fontsize=8)
    else:
        ax.set_title(wrapped("%s against %s per %s (dashed: each group's fit over %s >= %g)" % (observable_label(obs), x, group, x, fit["x_min"])),
                     fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def slope_panel(ax, fit, t):
    key = fit["group"]
    rows = [g for g in fit["groups"] if g.get("value") is not None and isinstance(g["group_value"], (int, float))]
    if not rows:
        ax.text(0.5, 0.5, "no slope yet (fewer than 3 points per group)", transform=ax.transAxes, ha="center")
        return
    gs = [in_d(t, key, g["group_value"]) for g in rows]
    scale = gs[0] / rows[0]["group_value"] if rows[0]["group_value"] else 1.0  # the law's scale is per unit of the key
    ax.errorbar(gs, [g["value"] for g in rows], yerr=[g["error"] or 0.0 for g in rows], fmt="o", color="C0", capsize=3,
                label="fitted slope $\\pm$ its error (realisation sems, scatter-scaled)")
    lo, hi = min(gs), max(gs)
    span = [lo + (hi - lo) * k / 50.0 for k in range(51)] if hi > lo else [lo]
    law = fit.get("law")
    if law and law.get("scale") is not None and lo > 0:
        ax.plot(span, [law["scale"] * scale / g for g in span], "-", color="C1",
                label="1/%s law: chi$^2$/dof %.2f (p %.2f)" % (SYMBOLS.get(key, key), law["reduced_chi2"], law["p_value"]))
        c = law["constant"]
        ax.plot([lo, hi], [c["value"]] * 2, ":", color="0.4", label="constant: chi$^2$/dof %.2f (p %.2f)" % (c["reduced_chi2"], c["p_value"]))
    if fit.get("thesis") is not None:
        ax.axhspan(fit["thesis"] - fit["tolerance"], fit["thesis"] + fit["tolerance"], color="k", alpha=0.08,
                   label="thesis %.2f $\\pm$ %.2f" % (fit["thesis"], fit["tolerance"]))
    verdicts = []
    if fit.get("trend"):
        verdicts.append("%s with %s: %s" % (fit["trend"]["claim"], SYMBOLS.get(key, key), fit["trend"]["verdict"]))
    if law:
        verdicts.append("1/%s law: %s" % (SYMBOLS.get(key, key), law["verdict"]))
    ax.set_title(wrapped("; ".join(verdicts) or "slope per %s" % key), fontsize=8)
    ax.set_xlabel(key_label(t, key))
    symbol, _, unit = observable_label(fit["observable"]).partition(" [")
    ax.set_ylabel("d%s / d%s%s" % (symbol, SYMBOLS.get(fit["x"], fit["x"]), " [" + unit if unit else ""))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def minimum_panel(ax, fit, t):
    key = fit["group"]
    rows = [g for g in fit["groups"] if g.get("x_min_error") is not None]
    if not rows:
        ax.text(0.5, 0.5, "no minimum inside the sweep yet", transform=ax.transAxes, ha="center")
        return
    gs = [in_d(t, key, g["group_value"]) if key else 0 for g in rows]
    ax.errorbar(gs, [g["x_min"] for g in rows], yerr=[g["x_min_error"] for g in rows], fmt="v", color="C0", capsize=3,
                label="where the minimum lies")
    if rows[0].get("thesis") is not None:
        th, tol = rows[0]["thesis"], rows[0]["tolerance"]
        ax.axhspan(th - tol, th + tol, color="k", alpha=0.08, label="thesis %.2f $\\pm$ %.2f" % (th, tol))
    depth = ax.twinx()
    depth.errorbar(gs, [g["depth"] for g in rows], yerr=[g["depth_error"] for g in rows], fmt="s", color="C3",
                   mfc="none", capsize=3, label="depth below the first point")
    depth.set_ylabel("depth of the dip: %s" % observable_label(fit["observable"]), color="C3")
    ax.set_title(wrapped("; ".join("%s: %s" % (value_text(t, key, g["group_value"]), g["verdict"]) if key else g["verdict"] for g in fit["groups"])),
                 fontsize=8)
    if len(set(gs)) == 1:  # one group: a window round it, not a zero-width axis
        ax.set_xlim(gs[0] * 0.8 - 1e-12, gs[0] * 1.2 + 1e-12)
    ax.set_xlabel(key_label(t, key))
    ax.set_ylabel("%s at the minimum" % SYMBOLS.get(fit["x"], fit["x"]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    depth.legend(fontsize=7, loc="upper right")


def main(table_path, png):
    t, pts = load_points(table_path)
    fits = [f for f in t.get("fits", []) if f.get("kind") in ("group_slope", "minimum")]
    fig, axes = plt.subplots(max(len(fits), 1), 2, figsize=(11, 4.2 * max(len(fits), 1)), constrained_layout=True, squeeze=False)
    if not fits:
        axes[0][0].text(0.5, 0.5, "no grouped slope in this study", transform=axes[0][0].transAxes, ha="center")
    for row, fit in zip(axes, fits):
        sweep_panel(row[0], fit, pts, t)
        (minimum_panel if fit["kind"] == "minimum" else slope_panel)(row[1], fit, t)
    finish(fig, t, pts, png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
