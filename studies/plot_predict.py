#!/usr/bin/env python3
"""Draw the continuum's prediction of an R sweep against the DEM (`magpile results predict --json`).

Usage: plot_predict.py report.json figure.png

Panels: alpha_r, lambda and the failure depth against R. The DEM's realisation means carry their sems;
the prediction (the report's own calibration) is the thick line; the ablation's rows with another fixed
nonlocal amplitude A are thin lines, so the figure shows how much of the answer A decides. A continuum
lambda that is missing is a plug (its decay length exceeds the column): it is drawn as an arrow at the top.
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


def main(report_path, png):
    with open(report_path) as f:
        r = json.load(f)
    pts = r["points"]
    rows = r["ablation"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 5.4))
    fig.subplots_adjust(left=0.05, right=0.99, top=0.86, bottom=0.26, wspace=0.25)
    for ax, (key, err, label) in zip(axes, PANELS):
        xs = [p["R"] for p in pts if finite(p["dem"][key])]
        ys = [p["dem"][key] for p in pts if finite(p["dem"][key])]
        es = [p["dem"][err] or 0 for p in pts if finite(p["dem"][key])]
        ax.errorbar(xs, ys, yerr=es, fmt="o", color="k", capsize=3, label="DEM (realisation means)", zorder=5)
        top = max(ys) * 1.6 if ys else 1
        k = 0  # one marker height per row, so that the rows' markers do not hide each other
        for row in rows:
            c = row.get("curves")
            if not c or row["name"] not in ("prediction",) and not row["name"].startswith("A = "):
                continue
            main_row = row["name"] == "prediction"
            xr = [x for x, v in zip(c["R"], c[key]) if finite(v)]
            yr = [v for v in c[key] if finite(v)]
            lab = ("continuum, A = %.2f (the prediction)" % row["A"]) if main_row else "continuum, A = %.2f" % row["A"]
            line, = ax.plot(xr, yr, "-" if main_row else "--", lw=2.2 if main_row else 1.0, label=lab,
                            alpha=1 if main_row else 0.8)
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
    axes[0].set_title("d$\\alpha_r$/dR: DEM %.2f $\\pm$ %.2f, continuum %.2f (%s)" % (
        s["dem"] or float("nan"), s["dem_err"] or float("nan"), s["continuum"] or float("nan"), s["verdict"]), fontsize=9)
    axes[1].set_title("$\\blacktriangle$: no $\\lambda$ (plug: it exceeds the column)", fontsize=9)
    axes[2].set_title("$\\blacktriangle$: the flow reaches below 0.8 H", fontsize=9)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)  # below the panels, never on data
    cal = r["calibration"]
    fig.suptitle("%s: the continuum calibrated at R = 0 (mu_s = %.3f, A = %.2f%s), predicting every R" % (
        r.get("study", ""), cal["mu_s"], cal["A"], " fitted" if cal["A_fitted"] else " fixed"), fontsize=10)
    fig.savefig(png, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
