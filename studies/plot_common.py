"""What the ensemble figures of the studies share (plot_ensemble.py, plot_force_profiles.py,
plot_velocity_profiles.py): the sweep's points of an ensemble table, and the figure's title and file."""
import json
import textwrap


def load_points(table_path):
    """The ensemble table and its sweep points (no base piles, an x each), sorted by x."""
    with open(table_path) as f:
        t = json.load(f)
    pts = sorted((p for p in t["points"] if p["point"] != "base" and p.get("x") is not None), key=lambda p: p["x"])
    return t, pts


def finish(fig, t, pts, png, width=120):
    """Title the figure with the study and its largest number of realisations per point, and write it."""
    n = max((p["realisations"] for p in pts), default=0)
    title = "%s: %s (%d realisations per point at most)" % (t["study"], t.get("title", ""), n)
    fig.suptitle("\n".join(textwrap.wrap(title, width)), fontsize=10)
    fig.savefig(png, dpi=120)
