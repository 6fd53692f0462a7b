"""Compare the newest snapshot of two tumbler runs bitwise (matched by id)."""
import sys

import h5py
import numpy as np


def last_snapshot(path):
    f = h5py.File(path + "/tumbler.h5", "r")
    name = sorted(f["snapshots"].keys())[-1]
    g = f["snapshots"][name]
    order = np.argsort(g["id"][:])
    return name, {k: g[k][:][order] for k in ("position", "velocity", "angular_velocity", "id")}


na, a = last_snapshot(sys.argv[1])
nb, b = last_snapshot(sys.argv[2])
if na != nb:
    sys.exit(f"different last snapshots: {na} vs {nb}")
for key in a:
    if not np.array_equal(a[key], b[key]):
        diff = np.max(np.abs(a[key].astype(float) - b[key].astype(float)))
        sys.exit(f"{key} differs at snapshot {na}: max |difference| {diff:.3e}")
print(f"identical at snapshot {na}: {len(a['id'])} particles")
