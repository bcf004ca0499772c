"""magpile_reader: magpile's HDF5 files (docs/hdf5-schema.md) as numpy arrays, units and parameters.

    import magpile_reader as mr
    with mr.open("run.h5") as f:
        print(f.kind, f.parameters["magnet.R"], f.units("/series/time"))
        t, alpha = f["/series/time"], f["/series/alpha_deg"]

Needs numpy and h5py. From the source tree put python/ on sys.path; an installed tree has the package in
<prefix>/share/magpile/python. `python3 -m magpile_reader FILE...` lists a file's kind, parameters and datasets.
"""
from .kinds import KINDS, detect_kind, family, kind_from_layout
from .reader import Dataset, MagpileFile, open_file, to_python

open = open_file  # noqa: A001 - mr.open(path), as h5py.File(path)

__all__ = ["KINDS", "Dataset", "MagpileFile", "detect_kind", "family", "kind_from_layout", "open", "open_file",
           "to_python"]
