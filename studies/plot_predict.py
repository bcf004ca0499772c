#!/usr/bin/env python3
"""Draw the continuum's prediction of an R sweep against the DEM (`magpile results predict --json`).

Usage: plot_predict.py report.json figure.png

Panels: alpha_r, lambda and the failure depth against R. The DEM's realisation means carry their sems;
the prediction (the report's own calibration) is the thick line; the ablation's rows with another fixed
nonlocal amplitude A are thin lines, so the figure shows how much of the answer A decides. A continuum
lambda that is missing is a plug (its decay length exceeds the column): it is drawn as an arrow at the top.
A report of a study that sweeps more than R (3D: per width and wall friction) has one row of panels per group;
there the thin lines are the wall ingredients of the ablation (no side walls, walls without the magnetic
pull, another Janssen ratio, the DEM's wall contacts at K = 0.5) and each row's title gives the dip.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("alpha_r_deg", "alpha_r_err", "angle of repose $\\alpha_r$ [deg]"),
    ("lambda_d", "lambda_err", "decay length $\\lambda$ at $L/4$ [d]"),
    ("failure_depth_d", "failure_depth_err", "failure depth ($v = 0.1\\,v_0$) [d]"),
]


def finite(v):
    return v is not None


def num(v, fmt="%.2f"):
    return fmt % v if v is not None else "-"


# Besides the prediction: in 2D the rows with another fixed A; in 3D the wall ingredients.
WALL_ROWS = ("no side walls", "walls without the pull", "K = 0.50", "the DEM's wall contacts, K = 0.50")


# One colour per ablation row, the same in every group (and figure).
COLOURS = {"prediction": "C0", "A = 0.30": "C1", "A = 0.48": "C2", "A = 0.90": "C3", "A = 1.20": "C4", "A = 1.50": "C5",
           "no side walls": "C6", "walls without the pull": "C9", "K = 0.50": "C8", "the DEM's wall contacts, K = 0.50": "darkred"}


def drawn(row, walls):
    if row["name"] == "prediction":
        return True
    return row["name"] in WALL_ROWS if walls else row["name"].startswith("A = ")


def row_label(row):
    if row["name"] == "prediction":
        return "continuum, A = %.2f (the prediction)" % row["A"]
    return "continuum, " + row["name"] if not row["name"].startswith("A = ") else "continuum, A = %.2f" % row["A"]


def draw_group(axes, r, title):
    pts = r["points"]
    walls = r["calibration"].get("side_walls", False)
    for ax, (key, err, label) in zip(axes, PANELS):
        xs = [p["R"] for p in pts if finite(p["dem"][key])]
        ys = [p["dem"][key] for p in pts if finite(p["dem"][key])]
        es = [p["dem"][err] or 0 for p in pts if finite(p["dem"][key])]
        ax.errorbar(xs, ys, yerr=es, fmt="o", color="k", capsize=3, label="DEM (realisation means)", zorder=5)
        top = max(ys) * 1.6 if ys else 1
        k = 0  # one marker height per row, so that the rows' markers do not hide each other
        for row in r["ablation"]:
            c = row.get("curves")
            if not c or not drawn(row, walls):
                continue
            main_row = row["name"] == "prediction"
            xr = [x for x, v in zip(c["R"], c[key]) if finite(v)]
            yr = [v for v in c[key] if finite(v)]
            line, = ax.plot(xr, yr, "-" if main_row else "--", lw=2.2 if main_row else 1.0, label=row_label(row),
                            alpha=1 if main_row else 0.8, color=COLOURS.get(row["name"], "C7"))
            if key != "alpha_r_deg":  # a missing continuum value is a plug or a flow below the window
                missing = [x for x, v in zip(c["R"], c[key]) if not finite(v) and x > 0]
                if missing:
                    ax.plot(missing, [top * (1 + 0.035 * k)] * len(missing), "^", color=line.get_color(),
                            ms=6 if main_row else 4)
            k += 1
        if key != "alpha_r_deg":
            ax.set_ylim(0, top * 1.2)
        ax.set_xlabel("cohesion strength R")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    s = r["dalpha_dR"]
    head = "d$\\alpha_r$/dR: DEM %s $\\pm$ %s, continuum %s (%s)" % (num(s["dem"]), num(s["dem_err"]), num(s["continuum"]),
                                                                    s["verdict"])
    dip = r.get("dip", {})
    if dip.get("dem_deg") is not None:
        head += "\ndip at R = %g: DEM %s, continuum %s (%s)" % (dip["R"], num(dip["dem_deg"], "%.1f"),
                                                               num(dip["continuum_deg"], "%.1f"), dip["verdict"])
    axes[0].set_title((title + "\n" if title else "") + head, fontsize=9)
    axes[1].set_title("$\\blacktriangle$: no $\\lambda$ (plug: it exceeds the column)", fontsize=9)
    axes[2].set_title("$\\blacktriangle$: the flow reaches below 0.8 H", fontsize=9)


def main(report_path, png):
    with open(report_path) as f:
        r = json.load(f)
    groups = [(g["group"], g) for g in r["groups"] if "points" in g] if "groups" in r else [("", r)]
    if not groups:
        sys.exit("plot_predict.py: no group of the report could be predicted")
    fig, axes = plt.subplots(len(groups), 3, figsize=(14, 1.5 + 4.4 * len(groups)), squeeze=False)
    fig.subplots_adjust(left=0.05, right=0.99, top=1 - (0.6 if len(groups) == 1 else 1.1) / (1.5 + 4.4 * len(groups)),
                        bottom=1.4 / (1.5 + 4.4 * len(groups)), wspace=0.25, hspace=0.45)
    for ax_row, (label, g) in zip(axes, groups):
        draw_group(ax_row, g, label)
    seen = {}
    for ax_row in axes:  # every group's lines once (2D groups draw other ablation rows than 3D ones)
        for h, lab in zip(*ax_row[0].get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center", ncol=3, fontsize=8, frameon=False)  # below the panels
    if len(groups) == 1:
        cal = groups[0][1]["calibration"]
        fig.suptitle("%s: the continuum calibrated at R = 0 (mu_s = %.3f, A = %.2f%s), predicting every R" % (
            r.get("study", ""), cal["mu_s"], cal["A"], " fitted" if cal["A_fitted"] else " fixed"), fontsize=10)
    else:
        fig.suptitle("%s: the continuum calibrated at R = 0 of each group, predicting every R" % r.get("study", ""), fontsize=10)
    fig.savefig(png, dpi=110 if len(groups) > 2 else 130)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
