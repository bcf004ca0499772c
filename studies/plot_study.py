#!/usr/bin/python3
"""Draw a study's figure from its summary.h5 (written by `magpile study run`).

Usage: plot_study.py summary.h5 figure.png

Each aggregated column is plotted against the study's x parameter (or, if the runs share one x value, against
the swept parameter that varies), one series per combination of the other varying sweep parameters, with
the standard errors of a "_sem" partner column as error bars. The thesis's numbers are overlaid: the
slopes and means of [compare] as dashed lines (means with their tolerance band) and the points of [plot]
reference_x / reference_y. Studies of height or depth profiles get the profiles of every run from the run
files (F_total and F_net against height, Figs 4.10-4.12; speed against depth, Fig 4.13), and a grouped
paired study gets Fig 4.16 (d alpha/dR against the container length). Verdicts are written under the axes.
"""
import json
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# magpile's HDF5 reader: python/ beside studies/, in the source tree and in an installed tree alike.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import magpile_reader as mr  # noqa: E402


LABELS = {
    "/repose@alpha_mean_deg": "angle of repose $\\alpha_r$ [deg]",
    "/series/roughness_d:mean": "surface roughness [d] (Fig 4.3)",
    "/magnetic/F_total:mean": "$F_{total}/F_v$, mean over height",
    "/magnetic/F_net:mean": "$F_{net}/F_v$, mean over height",
    "/profile/speed": "speed at the surface $v(0)$ [m/s]",
    "/walls@F_a_Fv": "$F_a/F_v$ near the front/back walls (+: towards the bulk)",
    "/walls@F_w_mg": "$F_w/(mg)$ per wall-touching grain",
    "/walls@F_a_mg": "$F_a/(mg)$ near the front/back walls",
    "/walls@F_sum_mg": "$(F_a + F_w)/(mg)$",
    "/bed@F_a_Fv": "$F_a/F_v$ (static bed)",
    "/bed@F_w_Fv": "$F_w/F_v$ (static bed)",
    "/bed@F_w_mg": "$F_w/(mg)$ (static bed)",
    "/bed@F_a_mg": "$F_a/(mg)$ (static bed)",
    "/bed@F_sum_mg": "$(F_a + F_w)/(mg)$ (static bed)",
    "/profile3d/volume_fraction_surface:mean": "surface volume fraction, mean across the width",
    "/profile3d/volume_fraction_bulk:mean": "bulk volume fraction, mean across the width",
}
XLABELS = {"magnet.R": "cohesion strength R", "walls.p": "wall fraction p", "walls.beta": "wall drag $\\beta$",
           "friction.mu": "friction coefficient $\\mu$", "contact.e": "restitution e",
           "container.length": "container length L [m]", "container.width": "container width W [m]",
           "walls.mu": "wall friction $\\mu_w$"}


def plot_groups(ax, f, path):
    """Fig 4.16: d alpha/dR against the group variable (the container length, in d), DEM and continuum."""
    g, attrs = f.group(path), f.attributes(path)
    key = attrs["key"]
    v = g["value"]
    x, xlabel = v, key
    if key == "container.length":
        x, xlabel = v / float(attrs["grain_diameter_m"]), "container length L [d]"
    order = np.argsort(x)
    x = x[order]
    col = {k: g[k][order] for k in ("dem_dalpha_dR", "dem_dalpha_dR_err", "cont_dalpha_dR", "cont_dalpha_dR_err",
                                         "cont_small_R_dalpha_dR", "H0")}
    rmin = float(attrs.get("R_min", 0))
    ax.errorbar(x, col["dem_dalpha_dR"], yerr=col["dem_dalpha_dR_err"], fmt="o-", capsize=3,
                label=f"DEM $d\\alpha_r/dR$ (fit over R $\\geq$ {rmin:g})")
    ax.errorbar(x, col["cont_dalpha_dR"], yerr=col["cont_dalpha_dR_err"], fmt="s-", capsize=3,
                label="continuum $d\\alpha_{max}/dR$ (same R, H per run)")
    ax.plot(x, col["cont_small_R_dalpha_dR"], "k:", marker="x",
            label="continuum at R $\\to$ 0: $(180/\\pi)\\,\\kappa\\, d\\sin\\alpha_0/H_0$ ($\\propto 1/H$)")
    for xi, hi in zip(x, col["H0"]):
        ax.annotate(f"H0={hi:.0f}d", (xi, 0), xytext=(0, 4), textcoords="offset points", fontsize=6, ha="center",
                    xycoords=("data", "axes fraction"))
    if key == "container.length" and x.min() / 1.5 <= 50 <= x.max() * 1.5:
        ax.plot([50], [0.50], "k*", ms=9, label="thesis Fig 4.5: 0.50 deg per unit R at L = 50 d")
    elif key == "container.length":
        ax.text(0.99, 0.97, "thesis (Fig 4.5): 0.50 deg per unit R at L = 50 d", transform=ax.transAxes, fontsize=7,
                ha="right", va="top")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("$d\\alpha/dR$ [deg per unit R]")
    ax.set_title("Fig 4.16: rate of increase against system size (thesis: falls roughly exponentially with L)",
                 fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def series_label(groups, key, codes, d):
    parts = []
    for g, v in zip(groups, key):
        if g in codes:
            parts.append(f"{g}={codes[g][int(v)]}")
        elif g == "container.length" and d:
            parts.append(f"L = {v / d:.4g} d")
        elif g == "container.width" and d:
            parts.append(f"W = {v / d:.3g} d")
        else:
            parts.append(f"{g}={v:g}")
    return ", ".join(parts) or "magpile"


def thesis_lines(ax, yc, comparisons, xs_ys, x):
    """The thesis's slope (through the first series' point at the smallest x >= x_min) or mean (with tolerance)."""
    done = set()
    for c in comparisons:
        if c.get("column") != yc or c.get("kind") in done:  # ensemble fits name an "observable" instead
            continue
        done.add(c["kind"])
        if c["kind"] == "mean":
            ax.axhline(c["thesis"], color="k", ls="--", lw=1, label=f"thesis {c['thesis']:g}")
            ax.axhspan(c["thesis"] - c["tolerance"], c["thesis"] + c["tolerance"], color="k", alpha=0.08,
                       label=f"tolerance $\\pm${c['tolerance']:g}")
        elif c["kind"] == "slope" and xs_ys:
            xs, ys = xs_ys[0]
            ok = [(a, b) for a, b in zip(xs, ys) if np.isfinite(b) and a >= c.get("x_min", -1e300)]
            if ok:
                x0, y0 = ok[0]
                xx = np.linspace(x0, max(xs), 20)
                ax.plot(xx, y0 + c["thesis"] * (xx - x0), "k--", lw=1, label=f"thesis slope {c['thesis']:g} per unit {'R' if x == 'magnet.R' else x}")


def run_profiles(axes, files, fig_kind):
    """Per-run profiles from the run files: magnetic forces against height, or speed against depth."""
    for path in files:
        try:
            r = mr.open(path)
        except OSError:
            continue
        R = float(r.parameters["magnet.R"])
        if fig_kind == "magnetic" and "/magnetic/F_net" in r:
            h = r["/magnetic/height_norm"]
            for ax, name in zip(axes, ("F_total", "F_net")):
                ax.errorbar(r["/magnetic/" + name], h, xerr=np.nan_to_num(r["/magnetic/" + name + "_sem"]),
                            fmt="o-", ms=3, capsize=2, label=f"R = {R:g}")
        elif fig_kind == "profile" and "/profile/speed" in r:
            z, v = r["/profile/depth"], r["/profile/speed"]
            e = np.nan_to_num(r["/profile/speed_sem"])
            ok = np.isfinite(v) & (v > 0)
            axes[0].errorbar(v[ok], z[ok], xerr=e[ok], fmt="o-", ms=3, capsize=2, label=f"R = {R:g}")
            if R == 0 and ok.any():
                zz = np.linspace(z[ok][0], z[ok][-1], 30)
                axes[0].plot(v[ok][0] * np.exp(-(zz - zz[0]) / 3.8), zz, "k--", lw=1,
                             label="thesis R = 0: $e^{-z/\\lambda}$, $\\lambda$ = 3.8 d")
    if fig_kind == "profile3d":
        return profiles_3d(axes, files)
    if fig_kind == "magnetic":
        for ax, name, ref, band in zip(axes, ("F_{total}", "F_{net}"), (-1.76, -0.4), (None, (-0.5, -0.25))):
            ax.axvline(ref, color="k", ls="--", lw=1, label=f"thesis bulk {ref:g} $F_v$")
            if band:
                ax.axvspan(*band, color="k", alpha=0.08, label="thesis range")
            ax.set_xlabel(f"${name}/F_v$ (negative: attraction)")
            ax.set_ylabel("height / surface height")
            ax.set_title(f"${name}$ against height (Fig {'4.10' if name == 'F_{total}' else '4.12'})", fontsize=9)
    else:
        axes[0].set_xscale("log")
        axes[0].invert_yaxis()
        axes[0].set_xlabel("mean speed v [m/s]")
        axes[0].set_ylabel("depth below the surface [d]")
        axes[0].set_title("velocity profiles at x = L/4 (Fig 4.13)", fontsize=9)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)


def profiles_3d(axes, files):
    """3D box (Figs 4.31-4.36): volume fraction across the width (surface, bulk), speed against height in the
    central strip, speed across the width (surface, bulk); one line per run."""
    panels = [("volume_fraction_surface", "z", "volume fraction", "surface layer across the width (Fig 4.32)"),
              ("volume_fraction_bulk", "z", "volume fraction", "bulk layer across the width (Fig 4.31)"),
              ("speed_vs_height", "height_norm", "mean speed [m/s]", "speed against height, central strip (Figs 4.33-4.34)"),
              ("speed_vs_z_surface", "z_norm", "mean speed [m/s]", "surface speed across the width (Fig 4.35)"),
              ("speed_vs_z_bulk", "z_norm", "mean speed [m/s]", "bulk speed across the width (Fig 4.36)")]
    for path in files:
        try:
            r = mr.open(path)
        except OSError:
            continue
        if "/profile3d" not in r:
            continue
        R = float(r.parameters["magnet.R"])
        W = float(r.parameters["container.width"])
        dd = float(r.parameters["grain.diameter"])
        for ax, (name, xname, ylab, title) in zip(axes, panels):
            y, e = r["/profile3d/" + name], np.nan_to_num(r["/profile3d/" + name + "_sem"])
            xv = r["/profile3d/" + xname]
            if xname == "z":
                xv = xv / dd
            ok = np.isfinite(y)
            if name == "speed_vs_height":
                ax.errorbar(y[ok], xv[ok], xerr=e[ok], fmt="o-", ms=3, capsize=2, label=f"R = {R:g}, W = {W / dd:.3g} d")
            else:
                ax.errorbar(xv[ok], y[ok], yerr=e[ok], fmt="o-", ms=3, capsize=2, label=f"R = {R:g}, W = {W / dd:.3g} d")
    for ax, (name, xname, ylab, title) in zip(axes, panels):
        if name == "speed_vs_height":
            ax.set_xlabel(ylab)
            ax.set_ylabel("height / surface height")
        else:
            ax.set_xlabel({"z": "z [d] (front wall at 0)", "z_norm": "transverse position (0 front wall, 1 back wall)"}[xname])
            ax.set_ylabel(ylab)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)


def main(summary, png):
    f = mr.open(summary)
    names, cols = [], []
    for k in sorted(f.members("/table"), key=lambda s: int(s[3:])):
        names.append(f.attributes("/table/" + k)["name"])
        cols.append(np.asarray(f["/table/" + k], dtype=float))
    x = f.attrs["x"]
    plot = json.loads(f.attrs["plot_json"])
    comparisons = json.loads(f.attrs["comparisons_json"])
    codes = json.loads(f.attrs["codes_json"]) if "codes_json" in f.attrs else {}
    d = float(f.attrs["grain_diameter_m"]) if "grain_diameter_m" in f.attrs else None
    files = list(f["/files"]) if "/files" in f else []
    table = dict(zip(names, cols))
    # A column "..._sem..." whose "..._mean..." partner is also aggregated becomes that column's error bars.
    errs = {n.replace("_sem", "_mean"): n for n in names if "_sem" in n and n.replace("_sem", "_mean") in names}
    errs.update({n[:-4]: n for n in names if n.endswith("_sem") and n[:-4] in names})  # X and X_sem
    ycols = [n for n in names if n.startswith("/") and n not in errs.values()]
    # Only the parameters that vary among the runs name a series; if x itself does not vary, a varying one
    # becomes the x axis (a fast mode at R = 0 only, sweeping e.g. walls.beta).
    groups = [n for n in names if not n.startswith("/") and n != x and len(set(table[n])) > 1]
    xlabel = plot.get("x_label", XLABELS.get(x, x))
    if len(set(table[x])) == 1 and groups:
        xlabel = XLABELS.get(groups[0], groups[0]) + f" (all runs at {x} = {table[x][0]:g})"
        x = groups.pop(0)
    xticks = codes.get(x)
    extra = []
    if any(c.startswith("/magnetic/") for c in ycols):
        extra.append(("magnetic", 2))
    if any(c.startswith("/profile/") for c in ycols):
        extra.append(("profile", 1))
    if any(c.startswith("/profile3d/") for c in ycols):
        extra.append(("profile3d", 5))
    grouped = "/paired_groups" in f
    npan = len(ycols) + sum(n for _, n in extra) + (1 if grouped else 0)
    fig, axes = plt.subplots(npan, 1, figsize=(6.4, 3.6 * npan), squeeze=False)
    axes = list(axes[:, 0])
    for ax, yc in zip(axes, ycols):
        keys = sorted(set(tuple(table[g][i] for g in groups) for i in range(len(table[x]))))
        xs_ys = []
        for key in keys:
            idx = [i for i in range(len(table[x])) if tuple(table[g][i] for g in groups) == key]
            idx.sort(key=lambda i: table[x][i])
            xs = np.array([table[x][i] for i in idx])
            ys = np.array([table[yc][i] for i in idx])
            label = series_label(groups, key, codes, d)
            if not np.isfinite(ys).any():
                ax.plot([], [], "o", label=label + " (no finite value: no time average yet)")
                continue
            yerr = np.nan_to_num(np.array([table[errs[yc]][i] for i in idx])) if yc in errs else None
            ax.errorbar(xs, ys, yerr=yerr, fmt="o" if xticks else "o-", capsize=3, label=label)
            xs_ys.append((xs, ys))
        thesis_lines(ax, yc, comparisons, xs_ys, x)
        if yc in plot.get("reference_column", yc) and "reference_x" in plot:
            rx = [float(v) for v in plot["reference_x"].split(",")]
            ry = [float(v) for v in plot["reference_y"].split(",")]
            ax.plot(rx, ry, "k*", ms=8, label=plot.get("reference_label", "thesis"))
        if xticks:
            ax.set_xticks(range(len(xticks)), xticks)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(plot.get("y_label", LABELS.get(yc, yc)) if len(ycols) == 1 else LABELS.get(yc, yc))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    k = len(ycols)
    for kind, n in extra:
        run_profiles(axes[k:k + n], files, kind)
        k += n
    if grouped:
        plot_groups(axes[-1], f, "/paired_groups")
    verdicts = [f"{c['kind']} of {LABELS.get(c['column'], c['column'])} {c['group']}: {c['value']:.3g}"
                + (f" +- {c['uncertainty']:.2g}" if c.get("uncertainty") is not None else "")
                + f" vs thesis {c['thesis']:g} (tol {c['tolerance']:g}): {c['verdict']}"
                for c in comparisons if c.get("value") is not None and "column" in c]  # ensemble fits: their own figure
    title = f.attrs["title"] + (" [fast mode]" if int(f.attrs["fast"]) else "")
    fig.suptitle("\n".join(textwrap.wrap(title, 70)), fontsize=10)
    foot = 0.012 * min(len(verdicts), 6) * 4.0 / npan
    if verdicts:
        fig.text(0.01, 0.003, "\n".join(verdicts[:6]), fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, foot, 1, 1 - 0.06 / npan))
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
