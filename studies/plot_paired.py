#!/usr/bin/python3
"""Figures of a paired DEM / continuum comparison (coupling.paired HDF5, `magpile couple paired`).

Usage: plot_paired.py paired.h5 figure.png

Four panels: alpha_r(R) for the DEM with the continuum's alpha_max(R) and the thesis's slope
0.50 deg per unit R (Fig 4.5); the decay length lambda(R) with the thesis's lambda(0) = 3.8 d
(§4.2.7); the failure depth against R; the velocity profiles of both sides (Fig 4.13).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# magpile's HDF5 reader: python/ beside studies/, in the source tree and in an installed tree alike.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import magpile_reader as mr  # noqa: E402


def fmt(v, spec=".3g"):
    return "n/a" if v is None else format(v, spec)


def main(path, png):
    f = mr.open(path)
    p = f.group("/paired")
    R = p["R"]
    summ = json.loads(f.attributes("/paired")["summary_json"])
    # The container and grain size of the DEM runs (the first run file), for the title and depths in d.
    where, d_m = "", 0.8e-3
    try:
        files = list(p["files"])
        with mr.open(files[0]) as r0:
            d_m = float(r0.parameters["grain.diameter"])
            where = f", L = {float(r0.parameters['container.length']) / d_m:.4g} d"
    except (OSError, KeyError, IndexError):
        pass
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    a = ax[0, 0]
    a.errorbar(R, p["dem_alpha"], yerr=np.nan_to_num(p["dem_alpha_sem"]), fmt="o", capsize=3,
               label="DEM $\\alpha_r$ ($\\pm$ standard error)")
    a.plot(R, p["cont_alpha"], "s-", label="continuum $\\alpha_{max}$ (calibrated)")
    if len(R) > 0:
        r0 = p["dem_alpha"][0]
        rr = np.linspace(R.min(), R.max(), 20)
        a.plot(rr, r0 + 0.5 * (rr - R.min()), "k--", lw=1, label="thesis slope 0.50 deg per unit R (Fig 4.5)")
    s = summ["dalpha_dR"]
    a.set_title(f"d$\\alpha$/dR (R $\\geq$ {s['R_min']:g}) [deg per unit R]: DEM {fmt(s['dem'])} $\\pm$ "
                f"{fmt(s['dem_err'], '.2g')}, continuum {fmt(s['continuum'])} ({s['verdict']})", fontsize=8)
    a.set_xlabel("cohesion strength R")
    a.set_ylabel("angle [deg]")
    a.legend(fontsize=7, loc="best")
    b = ax[0, 1]
    b.errorbar(R, p["dem_lambda"], yerr=np.nan_to_num(p["dem_lambda_err"]), fmt="o", capsize=3,
               label="DEM (exp fit over 0.8 H)")
    b.plot(R, p["cont_lambda"], "s-", label="continuum (same fit)")
    b.axhline(3.8, color="k", ls="--", lw=1, label="thesis lambda(0) = 3.8 d")
    b.set_xlabel("cohesion strength R")
    b.set_ylabel("decay length $\\lambda$ [d]")
    b.legend(fontsize=7, loc="best")
    c = ax[1, 0]
    c.plot(R, p["dem_failure_depth"], "o", label="DEM: v falls to 0.1 v(0)")
    c.plot(R, p["cont_failure_depth_static"], "s-", label="continuum: first failure (static)")
    flow = p["cont_failure_depth_flow"]
    c.plot(R, flow, "^-", label="continuum flow: v falls to 0.1 v(0)"
           + ("" if np.isfinite(flow).any() else " (not within 0.8 H: plug flow)"))
    c.plot(R, p["H"] / d_m, "k:", lw=1, label="pile height H at L/4")
    c.set_xlabel("cohesion strength R")
    c.set_ylabel("failure depth [d]")
    c.legend(fontsize=7, loc="best")
    d = ax[1, 1]
    colour = {}  # one colour and one legend entry per R, however many realisations share it
    for k in sorted(f.members("/profiles"), key=lambda s: int(s[3:])):
        g = f.group("/profiles/" + k)
        r = f.attributes("/profiles/" + k)["R"]
        first = r not in colour
        colour.setdefault(r, "C%d" % (len(colour) % 10))
        dd, ds = g["dem_depth"], g["dem_speed"]
        d.semilogx(ds / max(np.nanmax(ds), 1e-30), dd, "o", ms=3, color=colour[r],
                   label=f"R = {r:g}: DEM (points), continuum (line)" if first else None)
        cd, cs = g["cont_depth"], g["cont_speed"]
        if len(cs):
            d.semilogx(cs / max(np.nanmax(cs), 1e-30), cd, "-", color=colour[r])
    d.invert_yaxis()
    d.set_xlabel("speed / its maximum")
    d.set_ylabel("depth below the surface [d]")
    d.set_title("velocity profiles at x = L/4 (Fig 4.13): DEM points, continuum lines", fontsize=8)
    d.set_xlim(1e-4, 1.5)
    d.legend(fontsize=7)
    cal = summ["calibration"]
    fig.suptitle(f"Paired DEM / continuum{where} (calibration: mu = {cal['mu']:.3f}, phi = {cal['phi']:.3f}, "
                 f"kappa = {cal['kappa']:.2f}{'' if cal['kappa_measured'] else ' default'})", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
