#!/usr/bin/python3
"""Draw a study's figure from its summary.h5 (written by `magpile study run`).

Usage: plot_study.py summary.h5 figure.png

Each aggregated column is plotted against the study's x parameter, one series per combination of the
other sweep parameters; the thesis's points ([plot] reference_x / reference_y in the study file) are
overlaid, and the comparison verdicts are written under the axes.
"""
import json
import sys
import textwrap

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def plot_groups(ax, g):
    """Fig 4.16: d alpha/dR against the group variable (the container length, in d), DEM and continuum."""
    key = text(g.attrs["key"])
    v = g["value"][()]
    x, xlabel = v, key
    if key == "container.length":
        x, xlabel = v / float(g.attrs["grain_diameter_m"]), "container length L [d]"
    order = np.argsort(x)
    x = x[order]
    col = {k: g[k][()][order] for k in ("dem_dalpha_dR", "dem_dalpha_dR_err", "cont_dalpha_dR", "cont_dalpha_dR_err",
                                         "cont_small_R_dalpha_dR", "H0")}
    rmin = float(g.attrs.get("R_min", 0))
    ax.errorbar(x, col["dem_dalpha_dR"], yerr=col["dem_dalpha_dR_err"], fmt="o-", capsize=3,
                label=f"DEM $d\\alpha_r/dR$ (fit over R $\\geq$ {rmin:g})")
    ax.errorbar(x, col["cont_dalpha_dR"], yerr=col["cont_dalpha_dR_err"], fmt="s-", capsize=3,
                label="continuum $d\\alpha_{max}/dR$ (same R, H per run)")
    ax.plot(x, col["cont_small_R_dalpha_dR"], "k:", marker="x",
            label="continuum at R $\\to$ 0: $(180/\\pi)\\,\\kappa\\, d\\sin\\alpha_0/H_0$ ($\\propto 1/H$)")
    for xi, hi in zip(x, col["H0"]):
        ax.annotate(f"H0={hi:.0f}d", (xi, 0), xytext=(0, 4), textcoords="offset points", fontsize=6, ha="center",
                    xycoords=("data", "axes fraction"))
    if key == "container.length":
        ax.plot([50], [0.50], "k*", ms=9, label="thesis Fig 4.5: 0.50 deg per unit R at L = 50 d")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("$d\\alpha/dR$ [deg per unit R]")
    ax.set_title("Fig 4.16: rate of increase against system size (thesis: falls roughly exponentially with L)",
                 fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def main(summary, png):
    f = h5py.File(summary, "r")
    names, cols = [], []
    for k in sorted(f["/table"].keys(), key=lambda s: int(s[3:])):
        names.append(text(f["/table"][k].attrs["name"]))
        cols.append(f["/table"][k][()])
    x = text(f.attrs["x"])
    plot = json.loads(text(f.attrs["plot_json"]))
    comparisons = json.loads(text(f.attrs["comparisons_json"]))
    codes = json.loads(text(f.attrs["codes_json"])) if "codes_json" in f.attrs else {}
    table = dict(zip(names, cols))
    # A column "..._sem..." whose "..._mean..." partner is also aggregated becomes that column's error bars.
    errs = {n.replace("_sem", "_mean"): n for n in names if "_sem" in n and n.replace("_sem", "_mean") in names}
    ycols = [n for n in names if n.startswith("/") and n not in errs.values()]
    groups = [n for n in names if not n.startswith("/") and n != x]
    grouped = "paired_groups" in f
    npan = len(ycols) + (1 if grouped else 0)
    fig, axes = plt.subplots(npan, 1, figsize=(6.4, 3.6 * npan), squeeze=False)
    if grouped:
        plot_groups(axes[-1, 0], f["paired_groups"])
    for ax, yc in zip(axes[:, 0], ycols):
        keys = sorted(set(tuple(table[g][i] for g in groups) for i in range(len(table[x]))))
        for key in keys:
            idx = [i for i in range(len(table[x])) if tuple(table[g][i] for g in groups) == key]
            idx.sort(key=lambda i: table[x][i])
            label = ", ".join(f"{g}={codes[g][int(v)]}" if g in codes else f"{g}={v:g}"
                              for g, v in zip(groups, key)) or "magpile"
            yerr = [table[errs[yc]][i] for i in idx] if yc in errs else None
            ax.errorbar([table[x][i] for i in idx], [table[yc][i] for i in idx], yerr=yerr, fmt="o-", capsize=3,
                        label=label)
        if yc in plot.get("reference_column", yc) and "reference_x" in plot:
            rx = [float(v) for v in plot["reference_x"].split(",")]
            ry = [float(v) for v in plot["reference_y"].split(",")]
            ax.plot(rx, ry, "k--", lw=1, label=plot.get("reference_label", "thesis"))
        ax.set_xlabel(plot.get("x_label", x))
        ax.set_ylabel(plot.get("y_label", yc) if len(ycols) == 1 else yc)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    verdicts = [f"{c['kind']} {c['column']} {c['group']}: {c['value']:.3g} vs thesis {c['thesis']:g} "
                f"(tol {c['tolerance']:g}) {c['verdict']}" for c in comparisons if c.get("value") is not None]
    title = text(f.attrs["title"]) + (" [fast mode]" if int(f.attrs["fast"]) else "")
    fig.suptitle("\n".join(textwrap.wrap(title, 70)), fontsize=10)
    if verdicts:
        fig.text(0.01, 0.005, "\n".join(verdicts[:6]), fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, 0.04 * min(len(verdicts), 6), 1, 0.94))
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
