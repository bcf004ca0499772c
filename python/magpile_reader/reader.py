"""Reading a magpile HDF5 file (docs/hdf5-schema.md) into numpy arrays, their units and the parameter set."""
from collections import namedtuple
import json

import h5py
import numpy as np

from .kinds import detect_kind, family

# A dataset read whole: its values (numpy array), its `units` and `description` attributes.
Dataset = namedtuple("Dataset", ["values", "units", "description"])


def to_python(v):
    """An HDF5 attribute or element as Python: str for strings (never bytes), int/float for scalars, numpy
    arrays (of str for strings) for arrays."""
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "SO":
            return np.array([to_python(x) for x in v.ravel()], dtype=str).reshape(v.shape)
        return v
    if isinstance(v, np.generic):
        return v.item()
    return v


class MagpileFile:
    """One magpile HDF5 file, open for reading.

    f.kind            the file's kind ("dem.run", "continuum.slip", ...; kinds.KINDS lists them)
    f.attrs           the root attributes (provenance: magpile_version, git_commit, command_line, ...)
    f.parameters      the resolved parameter set: key -> float, int, bool, str or a numpy array (vectors)
    f.parameter_units key -> SI unit ("1": dimensionless, "": choices and flags)
    f.preset          the preset the parameter set was resolved from
    f[path]           a dataset as a numpy array (string datasets as arrays of str)
    f.units(path), f.description(path), f.read(path) -> Dataset(values, units, description)
    f.attributes(path) the attributes of a group or dataset, as Python values
    f.members(path)    names inside a group; f.datasets(under) the dataset paths below it
    f.group(path)      a group's datasets by name; f.load(under) every dataset below as Dataset
    """

    def __init__(self, path):
        self.path = str(path)
        self.h5 = h5py.File(self.path, "r")
        self.kind = detect_kind(self.h5)
        self.family = family(self.kind)
        self.attrs = self.attributes("/")
        self.parameters, self.parameter_units, self.parameter_info, self.preset = self._parameters()

    def _parameters(self):
        if "/parameters" not in self.h5:
            return {}, {}, {}, None
        g = self.h5["/parameters"]
        info = json.loads(to_python(g.attrs["json"])) if "json" in g.attrs else {}
        values = {}
        for key, v in g.attrs.items():
            if key in ("json", "preset"):
                continue
            v = to_python(v)
            if info.get(key, {}).get("type") == "boolean":
                v = bool(v)
            values[key] = v
        units = self.attributes("/parameters/units") if "/parameters/units" in self.h5 else {}
        preset = to_python(g.attrs["preset"]) if "preset" in g.attrs else None
        return values, units, info, preset

    def __getitem__(self, path):
        ds = self.h5[path]
        if not isinstance(ds, h5py.Dataset):
            raise KeyError(f"{self.path}: {path} is a group, not a dataset")
        if h5py.check_string_dtype(ds.dtype) is not None:
            return np.array(ds.asstr()[()], dtype=str)
        return ds[()]

    def __contains__(self, path):
        return path in self.h5

    def attributes(self, path):
        return {k: to_python(v) for k, v in self.h5[path].attrs.items()}

    def units(self, path):
        return to_python(self.h5[path].attrs.get("units", ""))

    def description(self, path):
        return to_python(self.h5[path].attrs.get("description", ""))

    def read(self, path):
        return Dataset(self[path], self.units(path), self.description(path))

    def members(self, path="/"):
        """Names of the groups and datasets directly inside a group."""
        return list(self.h5[path].keys())

    def datasets(self, under="/"):
        """Paths of every dataset below `under`, in the file's order."""
        out = []
        self.h5[under].visititems(lambda name, obj: out.append(obj.name) if isinstance(obj, h5py.Dataset) else None)
        return out

    def group(self, path):
        """The datasets directly inside a group, by name, as numpy arrays."""
        g = self.h5[path]
        return {k: self[f"{g.name.rstrip('/')}/{k}"] for k, v in g.items() if isinstance(v, h5py.Dataset)}

    def load(self, under="/"):
        """Every dataset below `under`: path -> Dataset(values, units, description)."""
        return {p: self.read(p) for p in self.datasets(under)}

    def close(self):
        self.h5.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"MagpileFile({self.path!r}, kind={self.kind!r})"


def open_file(path):
    """Open a magpile HDF5 file for reading (a MagpileFile; use it in a `with` block or close() it)."""
    return MagpileFile(path)
