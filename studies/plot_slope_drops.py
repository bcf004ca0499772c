"""The avalanches of a DEM pile run two ways, over its alpha(t): the drops of the slope angle
(slipmodel/slope_drops.hpp, from `magpile analyze RUN --json`) and the kinetic-energy events of the run file's
/events (coupling/avalanche_stats.hpp). One panel per run.

    magpile analyze run.h5 --json > run.json
    python3 studies/plot_slope_drops.py OUT.png [--from T0 --to T1] run.h5 run.json [run2.h5 run2.json ...]
"""
import argparse
import json

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def panel(ax, h5, js, t0, t1):
    with h5py.File(h5, "r") as f:
        t = f["/series/time"][:]
        a = f["/series/alpha_deg"][:]
        kinds = [k.decode() if isinstance(k, bytes) else k for k in f["/events/kind"][:]] if "/events/kind" in f else []
        te = f["/events/time"][:] if kinds else np.array([])
        R = json.loads(f["/parameters"].attrs["json"]).get("magnet.R", {})
    with open(js) as f:
        an = json.load(f)
    sd = an["slope_drops"]
    m = (t >= t0) & (t <= t1)
    ax.plot(t[m], a[m], color="0.6", lw=0.5, label="alpha(t)")
    w = max(1, int(round(sd["slope_drop_smooth_s"] / max(t[1] - t[0], 1e-9))))
    sm = np.convolve(np.nan_to_num(a), np.ones(w) / w, mode="same")
    ax.plot(t[m], sm[m], color="k", lw=1.0, label="%.0f ms running mean" % (1e3 * sd["slope_drop_smooth_s"]))
    first = True
    for tmax, tmin, amax, amin in sd["drops"]:
        if t0 <= tmax <= t1:
            ax.plot([tmax, tmin], [amax, amin], color="C3", lw=2.5, label="slope drops (>= %.1f deg)" % sd["slope_drop_threshold_deg"] if first else None)
            first = False
    first = {"avalanche_start": True, "avalanche_stop": True}
    for k, tt in zip(kinds, te):
        if k in first and t0 <= tt <= t1:
            ax.axvline(tt, color="C2" if k == "avalanche_start" else "C0", lw=0.7, ls="--",
                       label=("kinetic-energy event " + k.split("_")[1]) if first[k] else None)
            first[k] = False
    rv = R.get("value", R) if isinstance(R, dict) else R
    ax.set_title("%s (R = %s): %.2f slope drops per s, mean drop %.2f deg; %d kinetic-energy events in the run"
                 % (h5.split("/")[-1], rv, sd["slope_drop_rate_hz"], sd["slope_drop_deg"] or float("nan"), an.get("avalanche_starts", 0)),
                 fontsize=8)
    ax.set_ylabel("alpha [deg]")
    ax.legend(fontsize=7, loc="upper right", ncol=3)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+", help="pairs: run.h5 run.json (magpile analyze --json)")
    ap.add_argument("--from", dest="t0", type=float, default=10.0)
    ap.add_argument("--to", dest="t1", type=float, default=16.0)
    o = ap.parse_args()
    if len(o.runs) % 2:
        ap.error("runs come in pairs: run.h5 run.json")
    pairs = list(zip(o.runs[0::2], o.runs[1::2]))
    fig, axes = plt.subplots(len(pairs), 1, figsize=(11, 3.2 * len(pairs)), squeeze=False)
    for ax, (h5, js) in zip(axes[:, 0], pairs):
        panel(ax, h5, js, o.t0, o.t1)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(o.out, dpi=110)


if __name__ == "__main__":
    main()
