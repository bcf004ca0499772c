#!/usr/bin/env python3
"""Draw the 3D pile's profiles at x = L/4 from an ensemble table (`magpile results table --json`): the
realisations' mean profiles that the ledger's 3D records carry (coupling/run_summary.cpp, /profile3d of
docs/hdf5-schema.md), one line per sweep point, with the realisations' sem as a band.

Usage: plot_profiles3d.py table.json figure.png

Panels (thesis §4.3.6-4.3.7): the volume fraction across the width at the surface (Fig 4.32) and in the bulk
(Fig 4.31), the speed across the width at the surface (Fig 4.35) and in the bulk (Fig 4.36), and the speed
against the normalised height in the central strip (Figs 4.33-4.34).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_common import finish, load_points  # noqa: E402

PANELS = [
    ("profile3d_volume_fraction_surface", "profile3d_z_mm", "volume fraction at the surface (Fig 4.32)"),
    ("profile3d_volume_fraction_bulk", "profile3d_z_mm", "volume fraction in the bulk (Fig 4.31)"),
    ("profile3d_speed_vs_z_surface", "profile3d_z_norm", "speed at the surface [m/s] (Fig 4.35)"),
    ("profile3d_speed_vs_z_bulk", "profile3d_z_norm", "speed in the bulk [m/s] (Fig 4.36)"),
    ("profile3d_speed_vs_height", "profile3d_height_norm", "speed in the central strip [m/s] (Figs 4.33-4.34)"),
]


def label_of(p):
    sw = p.get("swept", {})
    return ", ".join("%s = %g" % (k.split(".")[-1], v) for k, v in sw.items() if isinstance(v, (int, float))) or p["point"]


def axis_of(prof, key):
    """The abscissa of a profile: the volume fraction's z bin centres in mm from the front wall, or the
    normalised position or height the speed profiles are binned by."""
    if key == "profile3d_z_mm":
        return [None if v is None else 1e3 * v for v in prof.get("profile3d_z", {}).get("mean") or []]
    return prof.get(key, {}).get("mean") or []


def main(table_path, png):
    t, pts = load_points(table_path)
    fig, axes = plt.subplots(2, 3, figsize=(14, 8), constrained_layout=True)
    drawn = 0
    for ax, (key, xkey, title) in zip(axes.flat, PANELS):
        for i, p in enumerate(pts):
            prof = p.get("profiles", {})
            y = prof.get(key, {}).get("mean") or []
            # The realisations' sem of the mean profile; with one realisation, that run's own (within-run) sem.
            e = prof.get(key, {}).get("sem") or []
            if not any(v is not None for v in e):
                e = prof.get(key + "_sem", {}).get("mean") or []
            x = axis_of(prof, xkey)
            rows = [(a, b, c if c is not None else 0.0) for a, b, c in zip(x, y, e or [None] * len(y)) if a is not None and b is not None]
            if not rows:
                continue
            xs, ys, es = zip(*rows)
            colour = "C%d" % (i % 10)
            if key == "profile3d_speed_vs_height":  # height up the ordinate, as the thesis draws it
                ax.plot(ys, xs, "-o", ms=3, color=colour, label=label_of(p))
                ax.fill_betweenx(xs, [a - b for a, b in zip(ys, es)], [a + b for a, b in zip(ys, es)], color=colour, alpha=0.15)
            else:
                ax.plot(xs, ys, "-o", ms=3, color=colour, label=label_of(p))
                ax.fill_between(xs, [a - b for a, b in zip(ys, es)], [a + b for a, b in zip(ys, es)], color=colour, alpha=0.15)
            drawn += 1
        ax.set_title(title, fontsize=9)
        if key == "profile3d_speed_vs_height":
            ax.set_xlabel("speed [m/s]")
            ax.set_ylabel("normalised height (0 base, 1 surface)")
        elif xkey == "profile3d_z_mm":
            ax.set_xlabel("z: bin centre from the front wall [mm]")
        else:
            ax.set_xlabel("across the width (0 front wall, 1 back wall)")
        ax.grid(alpha=0.3)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    axes.flat[5].axis("off")
    if handles:
        axes.flat[5].legend(handles, labels, fontsize=8, loc="center", title="sweep point (mean over realisations, sem band)")
    else:
        axes.flat[5].text(0.5, 0.5, "no 3D profiles in these records", ha="center")
    if not drawn:  # no figure rather than empty panels: the caller says so
        sys.exit("plot_profiles3d.py: none of the table's points has 3D profiles (records made before they were kept)")
    finish(fig, t, pts, png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
