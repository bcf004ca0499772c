#!/usr/bin/env python3
"""Draw a study's contrasts ([contrast.*], studies/contrast.hpp) from its ensemble table (`magpile results
table --json`, or ensemble.json written by `magpile study run`).

Usage: plot_contrasts.py table.json figure.png

One panel per contrast. Both sides' realisation means with their sems against the contrast's `per` key (or
side by side where it has none); a level (no second side) against the thesis's value and band. The panel's
title is the thesis's figure and the verdict; its foot gives magpile's difference against the thesis's.
With [plot] sweep_panels = ["contact.e:Fig 4.8", ...], one more panel per key: alpha_r at R = 0 against that
key's swept values (the thesis's Figs 4.8 and 4.9 are such sweeps), each realisation a grey point, with the
thesis's value of a level contrast of that figure (Fig 4.9: 13 deg at mu = 0).
"""
import json
import math
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import key_label, observable_label  # noqa: E402


def short(text, width=48):
    return "\n".join(textwrap.wrap(text, width))


def panel(ax, c, t):
    groups = c["groups"]
    level = not c["b"]
    per = c.get("per") or ""
    if per and groups:
        xs = [g["at"] for g in groups]
        span = (max(xs) - min(xs)) or 1.0
        off = 0.012 * span
    else:
        xs = list(range(len(groups)))
        off = 0.08
    def draw(key, err, x_shift, fmt, colour, label):
        pts = [(x + x_shift, g[key], g[err] or 0.0) for x, g in zip(xs, groups) if g.get(key) is not None]
        if pts:
            ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt=fmt, color=colour,
                        capsize=3, label=short(label, 40))
    # Matched contrasts: each pile's two runs joined by a thin line (parallel lines: the pile sets the level).
    for x, g in zip(xs, groups):
        for k, (va, vb) in enumerate(g.get("pairs") or []):
            if va is not None and vb is not None:
                ax.plot([x - off, x + off], [va, vb], "-", color="0.65", lw=0.8, zorder=1,
                        label="one base pile's two runs" if k == 0 and x == xs[0] else None)
    draw("a", "a_err", -off if not level else 0.0, "o", "C0", c["a"])
    if not level:
        draw("b", "b_err", off, "s", "C1", c["b"])
    elif c.get("thesis") is not None:
        th, tol = c["thesis"], c["tolerance"]
        ax.axhspan(th - tol, th + tol, color="0.85", zorder=0, label="thesis %.2f $\\pm$ %.2f" % (th, tol))
        ax.axhline(th, color="k", lw=0.8, ls="--")
    if not groups:
        ax.text(0.5, 0.5, "no runs yet", transform=ax.transAxes, ha="center", va="center")
    if per:
        ax.set_xlabel(key_label(t, per))
    else:
        ax.set_xticks([])
    ax.set_ylabel(observable_label(c["observable"]))
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best")
    value, error = c.get("value"), c.get("error")
    mag = "-" if value is None else "%.2f $\\pm$ %.2f" % (value, error if error is not None else math.nan)
    what = "value" if level else ("difference per base pile" if c.get("matched") else "difference")
    ax.set_title("%s: %s" % (c.get("figure") or c["name"], c["verdict"]), fontsize=9)
    thesis = ("thesis %.2f $\\pm$ %.2f" % (c["thesis"], c["tolerance"])) if c.get("thesis") is not None else "no thesis value"
    ax.text(0.0, -0.2, short("%s: magpile %s, %s. Thesis: %s" % (what, mag, thesis, c.get("claim", "")), 70),
            transform=ax.transAxes, fontsize=7, va="top")


def sweep_panel(ax, t, key, figure):
    """alpha_r at R = 0 against the swept values of key (the points that sweep it), realisations in grey."""
    rows = []
    for p in t["points"]:
        sw = p.get("swept") or {}
        if p["point"].startswith("base") or not isinstance(sw.get(key), (int, float)) or sw.get("magnet.R", 0) != 0:
            continue
        o = p["observables"]["alpha_r_deg"]
        if o.get("mean") is not None:
            rows.append((sw[key], o["mean"], o.get("sem") or 0.0, [v for v in o.get("values", []) if v is not None]))
    rows.sort()
    for x, _, _, vals in rows:
        ax.plot([x] * len(vals), vals, ".", color="0.6", ms=4)
    if rows:
        ax.errorbar([r[0] for r in rows], [r[1] for r in rows], yerr=[r[2] for r in rows], fmt="o-", color="C2", capsize=3,
                    label="mean over realisations $\\pm$ sem (n = %s)" % ", ".join(str(len(r[3])) for r in rows))
        ax.legend(fontsize=7, loc="best")
    else:
        ax.text(0.5, 0.5, "no runs yet", transform=ax.transAxes, ha="center", va="center")
    for c in t.get("contrasts", []):  # a level the thesis gives on this sweep (Fig 4.9: 13 deg at mu = 0)
        at = (c.get("a_selects") or {}).get(key)
        if not c["b"] and at is not None and c.get("thesis") is not None and figure and c.get("figure") == figure:
            ax.errorbar([float(at)], [c["thesis"]], yerr=[c["tolerance"]], fmt="*",
                        color="k", ms=10, capsize=3, label="thesis (%s)" % (c.get("figure") or c["name"]))
            ax.legend(fontsize=7, loc="best")
    ax.set_xlabel(key_label(t, key))
    ax.set_ylabel("$\\alpha_r$ at R = 0 [deg]")
    ax.set_title("%salpha_r(0) against %s" % (figure + ": " if figure else "", key), fontsize=9)
    ax.grid(alpha=0.3)


def main(table_path, png):
    with open(table_path) as f:
        t = json.load(f)
    cs = t.get("contrasts", [])
    if not cs:
        sys.exit("plot_contrasts.py: the table has no contrasts")
    sweeps = [k for k in (t.get("plot") or {}).get("sweep_panels", "").split(",") if k]
    n = len(cs) + len(sweeps)
    cols = 2 if n > 1 else 1
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.3 * rows), constrained_layout=True, squeeze=False)
    for ax, c in zip(axes.flat, cs):
        panel(ax, c, t)
    for ax, spec in zip(list(axes.flat)[len(cs):], sweeps):
        key, _, figure = spec.partition(":")
        sweep_panel(ax, t, key.strip(), figure.strip())
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle("\n".join(textwrap.wrap("%s: %s" % (t["study"], t.get("title", "")), 55 * cols)), fontsize=10)
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
