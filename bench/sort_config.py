#!/usr/bin/python3
"""Reorders the grains of a magpile configuration (/final) spatially: by cells of `cell` metres
(default 2 mm), row by row in a serpentine, then by x. Same grains, same ids, other memory order:
bench/scaling.sh uses it to measure how much the force loops lose to the insertion-order layout
(spatial sorting of grains for cache locality).
Usage: sort_config.py in.h5 out.h5 [cell_m]"""
import sys

import h5py
import numpy as np

src, dst = sys.argv[1], sys.argv[2]
cell = float(sys.argv[3]) if len(sys.argv) > 3 else 2e-3
with h5py.File(src, "r") as a, h5py.File(dst, "w") as b:
    for k, v in a.attrs.items():
        b.attrs[k] = v
    for name in a:
        if name != "final":
            a.copy(name, b)
    x, y = a["/final/x"][()], a["/final/y"][()]
    row = np.floor((y - y.min()) / cell).astype(np.int64)
    col = np.floor((x - x.min()) / cell).astype(np.int64)
    col = np.where(row % 2 == 0, col, col.max() - col)  # serpentine: neighbouring rows stay close
    order = np.lexsort((x, col, row))
    g = b.create_group("final")
    for k, v in a["/final"].attrs.items():
        g.attrs[k] = v
    for name, ds in a["/final"].items():
        data = ds[()]
        out = g.create_dataset(name, data=data[order] if data.shape[:1] == x.shape else data)
        for k, v in ds.attrs.items():
            out.attrs[k] = v
print(f"{dst}: {len(x)} grains reordered by {cell * 1e3:g} mm cells")
