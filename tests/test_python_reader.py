"""Assertions on what python/magpile_reader reads from the files tests/python_reader.sh writes.

Usage: test_python_reader.py PYTHON_DIR WORK_DIR   (exit 0: all pass; an AssertionError names what failed)
"""
import math
import os
import shutil
import sys

import h5py
import numpy as np

sys.path.insert(0, sys.argv[1])
import magpile_reader as mr  # noqa: E402

work = sys.argv[2]


def path(name):
    return os.path.join(work, name)


def no_bytes(v, where):
    assert not isinstance(v, (bytes, np.bytes_)), f"{where}: bytes, not str"
    if isinstance(v, np.ndarray):
        assert v.dtype.kind not in "SO", f"{where}: an array of {v.dtype}, not of str"


def common(f, kind, datasets=True):
    """What every file has: its kind, str provenance, the parameter set as Python values, units on every dataset."""
    assert f.kind == kind, f"{f.path}: kind {f.kind}, want {kind}"
    assert kind in mr.KINDS, kind
    assert f.attrs["schema_version"] == 1 and isinstance(f.attrs["schema_version"], int)
    for k in ("git_commit", "magpile_version", "command_line", "created_utc"):
        assert isinstance(f.attrs[k], str), f"{f.path}: root attribute {k} is {type(f.attrs[k])}"
    assert f.preset in ("2d", "3d"), f.preset
    assert len(f.parameters) > 20 and set(f.parameters) == set(f.parameter_units) == set(f.parameter_info)
    for k, v in f.parameters.items():
        no_bytes(v, f"{f.path} parameter {k}")
        assert isinstance(f.parameter_units[k], str)
    assert f.parameter_units["grain.diameter"] == "m" and f.parameter_units["magnet.R"] == "1"
    assert isinstance(f.parameters["grain.diameter"], float) and f.parameters["grain.diameter"] == 0.8e-3
    assert isinstance(f.parameters["sim.dimension"], int) and f.parameters["sim.dimension"] == 2
    assert f.parameters["walls.model"] == "none" and isinstance(f.parameters["walls.model"], str)
    assert isinstance(f.parameters["magnet.field_direction"], np.ndarray)
    assert f.parameters["magnet.field_direction"].shape == (3,)
    paths = f.datasets()
    assert bool(paths) == datasets, f"{f.path}: datasets {paths}"
    for p in paths:
        a = f[p]
        assert isinstance(a, np.ndarray), p
        no_bytes(a, f"{f.path} {p}")
        no_bytes(f.units(p), f"{f.path} units of {p}")
        assert f.description(p), f"{f.path}: {p} has no description"
        if a.dtype.kind == "f":
            assert f.units(p), f"{f.path}: {p} has no units"
    loaded = f.load()
    assert list(loaded) == paths and all(isinstance(d, mr.Dataset) for d in loaded.values())


def layout_detection(name, kind):
    """With the root `kind` attribute removed, the kind is recognised from the groups present."""
    copy = path("nokind_" + name)
    shutil.copy(path(name), copy)
    with h5py.File(copy, "r+") as h:
        del h.attrs["kind"]
    with mr.open(copy) as f:
        assert f.kind == kind, f"{name} without its kind attribute read as {f.kind}, want {kind}"


def dem_run():
    for name, R in (("run0.h5", 0.0), ("run5.h5", 5.0)):
        with mr.open(path(name)) as f:
            common(f, "dem.run")
            assert f.family == "dem"
            assert f.parameters["magnet.R"] == R
            assert f.parameters["observables.wait_for_outflow"] is False
            series = f.group("/series")
            n = len(series["time"])
            assert n > 1 and all(a.shape == (n,) for a in series.values()), {k: a.shape for k, a in series.items()}
            assert f.units("/series/time") == "s" and f.units("/series/alpha_deg") == "deg"
            assert f.units("/series/kinetic_energy") == "J"
            final = f.group("/final")
            ng = len(final["x"])
            assert ng > 10 and all(final[k].shape == (ng,) for k in ("x", "y", "vx", "vy", "diameter", "id"))
            assert final["id"].dtype.kind == "i" and f.units("/final/x") == "m"
            assert f["/profile/depth"].ndim == 1 and f.units("/profile/depth") == "d"
            assert f["/profile/speed"].shape == f["/profile/depth"].shape and f.units("/profile/speed") == "m s^-1"
            kinds = f["/events/kind"]
            assert kinds.dtype.kind == "U" and f["/events/data"].shape == (len(kinds), 4)
            assert isinstance(f.attributes("/summary")["steps"], int)
            assert isinstance(f.attributes("/repose")["sem_method"], str)
    layout_detection("run0.h5", "dem.run")


def slip():
    with mr.open(path("slip.h5")) as f:
        common(f, "continuum.slip")
        cells = f.parameters["continuum.cells"]
        assert f["/static/z"].shape == (cells + 1,) and f.units("/static/z") == "m"
        assert f.units("/static/margin") == "Pa"
        nt, nz = len(f["/flow/time"]), len(f["/flow/z_cell"])
        assert f["/flow/v"].shape == (nt, nz) and f.units("/flow/v") == "m s^-1"
        assert f["/flow/tau"].shape[0] == nt and f.units("/flow/tau") == "Pa"
        assert isinstance(f.attributes("/flow")["integrator"], str)
        assert math.isfinite(f.attributes("/static")["alpha_max_deg"])
    layout_detection("slip.h5", "continuum.slip")


def lattice():
    with mr.open(path("sweep.h5")) as f:
        common(f, "lattice.layer")
        for k in ("height", "rings", "force_vertical", "force_x", "force_z"):
            assert f["/lattice/" + k].shape == (12,), (k, f["/lattice/" + k].shape)
        assert f.units("/lattice/force_vertical") == "F_v" and f.units("/lattice/height") == "d"
        assert f.attributes("/lattice")["geometry"] == "hexagon"
        first = np.flatnonzero((f["/lattice/rings"] == 0) & (f["/lattice/height"] == 1.0))
        assert len(first) == 1 and abs(f["/lattice/force_vertical"][first[0]] + 1.0) < 1e-12  # a grain alone: -F_v
    with mr.open(path("rod.h5")) as f:
        common(f, "lattice.integral", datasets=False)  # attributes only
        a = f.attributes("/integral")
        assert a["geometry"] == "rod" and isinstance(a["units"], str)
        assert abs(a["value"] + 1 / math.pi) < 1e-9  # eq. 3.60 corrected
    layout_detection("sweep.h5", "lattice.layer")
    layout_detection("rod.h5", "lattice.integral")


def fit_line():
    with mr.open(path("line.h5")) as f:
        common(f, "fit.alpha_r")
        assert f["/fit_line/R"].shape == (3,) and f["/fit_line/alpha_r"].shape == (3,)
        assert f.units("/fit_line/alpha_r") == "deg"
    layout_detection("line.h5", "fit.alpha_r")


def paired():
    with mr.open(path("paired.h5")) as f:
        common(f, "coupling.paired")
        p = f.group("/paired")
        assert list(p["R"]) == [0.0, 5.0], p["R"]
        assert all(a.shape == (2,) for a in p.values()), {k: a.shape for k, a in p.items()}
        assert f.units("/paired/dem_alpha") == "deg" and f.units("/paired/dem_lambda") == "d"
        assert f.units("/paired/H") == "m"
        files = [os.path.basename(s) for s in p["files"]]
        assert files == ["run0.h5", "run5.h5"], files
        assert isinstance(f.attributes("/paired")["summary_json"], str)
        assert sorted(f.members("/profiles")) == ["run0", "run1"]
        assert f.units("/profiles/run1/dem_depth") == "d"
    layout_detection("paired.h5", "coupling.paired")


dem_run()
slip()
lattice()
fit_line()
paired()
print("test_python_reader: all pass")
