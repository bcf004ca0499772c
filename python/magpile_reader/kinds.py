"""The kinds of magpile HDF5 file (docs/hdf5-schema.md) and how to tell them apart.

Every file magpile writes names its kind in the root attribute `kind`; `detect_kind` reads it, and for a file
without one (written by something else in magpile's layout) recognises the kind from the groups it holds.
"""

# kind -> what writes it
KINDS = {
    "demo.dipole_core": "magpile demo: the Chapter 3 dipole checks",
    "lattice.layer": "magpile lattice --geometry hexagon|square|row -o: force on a probe above a layer",
    "lattice.integral": "magpile lattice --geometry sheet|rod|halfspace -o: a continuum integral",
    "fit.profile": "magpile fit --write: slip-depth fits of a DEM velocity profile",
    "fit.alpha_r": "magpile fit-line --write: alpha_r(R) line fit",
    "dem.run": "magpile dem run -o / magpile pile: a DEM pile run",
    "dem.settle": "magpile dem settle -o: a settled DEM pile",
    "dem.bed": "magpile dem bed -o: a 3D static bed",
    "dem.checkpoint": "magpile dem run: a checkpoint to resume from",
    "dem.snapshot": "<run>.snap/NNNNNN.h5: one grain snapshot of a DEM run (written while it runs)",
    "dem.forces": "magpile dem forces -o: one force evaluation on a configuration",
    "continuum.failure": "magpile continuum failure -o: the static margin profile",
    "continuum.sweep_R": "magpile continuum sweep-R -o: alpha_max(R)",
    "continuum.flow": "magpile continuum flow -o: the depth-resolved flow",
    "continuum.slip": "magpile slip --out: static, flow, events and cycles in one file",
    "coupling.paired": "magpile couple paired / paired.h5 of a study: DEM against continuum per R",
    "coupling.paired_groups": "magpile couple paired --group-by: the paired comparison per group",
    "coupling.alongside": "magpile couple alongside: the continuum beside each DEM avalanche",
    "study.summary": "summary.h5 of magpile study run: the aggregated table",
}

# (groups that must all be there, kind), first match wins: the more specific layouts come first.
_LAYOUTS = [
    (("/table",), "study.summary"),
    (("/paired_groups",), "coupling.paired_groups"),
    (("/paired",), "coupling.paired"),
    (("/alongside",), "coupling.alongside"),
    (("/xyz", "/velocity", "/F_net"), "dem.snapshot"),
    (("/state",), "dem.checkpoint"),
    (("/bed",), "dem.bed"),
    (("/series",), "dem.run"),
    (("/final/fx",), "dem.forces"),
    (("/fit_line",), "fit.alpha_r"),
    (("/fit",), "fit.profile"),
    (("/flow", "/static"), "continuum.slip"),
    (("/flow",), "continuum.flow"),
    (("/sweep",), "continuum.sweep_R"),
    (("/static",), "continuum.failure"),
    (("/integral",), "lattice.integral"),
    (("/lattice",), "lattice.layer"),
    (("/hexagon",), "demo.dipole_core"),
]


def kind_from_layout(h5):
    """The kind an open h5py.File's groups imply, or None."""
    for paths, kind in _LAYOUTS:
        if all(p in h5 for p in paths):
            return kind
    return None


def detect_kind(h5):
    """The kind of an open h5py.File: its `kind` attribute, else what its layout implies, else "unknown"."""
    kind = h5.attrs.get("kind")
    if kind is not None:
        return kind.decode() if isinstance(kind, bytes) else str(kind)
    return kind_from_layout(h5) or "unknown"


def family(kind):
    """The producing side of a kind: "dem", "continuum", "coupling", "lattice", "fit", "study" or "demo"."""
    return kind.split(".", 1)[0]
