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


# How the figures name the parameters and observables a reader knows from the thesis: lengths in grain
# diameters d (the table's grain_diameter_m), symbols for the rest. A key not listed is shown as it is.
SYMBOLS = {"magnet.R": "R", "walls.mu": "$\\mu_w$", "container.width": "W", "container.length": "L",
           "container.height": "H", "magnet.mts_every": "MTS k", "magnet.mts_split": "MTS split",
           "contact.mu": "$\\mu$", "contact.restitution": "e"}
LENGTHS = {"container.width", "container.length", "container.height", "magnet.mts_split"}
OBSERVABLES = {"alpha_r_deg": "$\\alpha_r$ [deg]", "alpha_r_full_deg": "$\\alpha_r$, whole container [deg]",
               "wall_attraction_Fa_Fv": "$F_a / F_v$", "lambda_d": "$\\lambda$ [d]", "lambda_vx_d": "$\\lambda$ of $v_x$ [d]",
               "roughness_d": "roughness [d]", "failure_depth_d": "failure depth [d]", "F_net_bulk_Fv": "$F_{net}$ in the bulk [$F_v$]",
               "wall_normal_Fw_mg": "$F_w$ [mg]"}


def in_d(t, key, value):
    """A swept value as the figures draw it: a length in grain diameters (mts_split is already one), else as it is."""
    d = t.get("grain_diameter_m")
    if key in LENGTHS and key != "magnet.mts_split" and d and isinstance(value, (int, float)):
        return value / d
    return value


def key_label(t, key):
    """An axis label for a swept key: its symbol, with [d] for a length the table can convert."""
    if not key:
        return "-"
    d_known = t.get("grain_diameter_m") or key == "magnet.mts_split"
    return SYMBOLS.get(key, key) + (" [d]" if key in LENGTHS and d_known else "")


def value_text(t, key, value):
    """'W = 3 d', 'R = 1.5', 'contact.normal = hertz': one swept value as a legend names it."""
    v = in_d(t, key, value)
    unit = " d" if key in LENGTHS and v is not value else ""
    shown = "%g" % round(v, 3) if isinstance(v, (int, float)) else str(v)
    return "%s = %s%s" % (SYMBOLS.get(key, key), shown, unit)


def observable_label(obs):
    return OBSERVABLES.get(obs, obs)
