"""Compare the newest snapshot of two tumbler runs bitwise (matched by id).

--any-name: the snapshots may have other names (a run --from a saved state
counts its steps from that state), but must be at the same simulated time."""
import sys

import h5py
import numpy as np


def last_snapshot(path):
    f = h5py.File(path + "/tumbler.h5", "r")
    name = sorted(f["snapshots"].keys())[-1]
    g = f["snapshots"][name]
    order = np.argsort(g["id"][:])
    return name, {k: g[k][:][order] for k in ("position", "velocity", "angular_velocity", "id")}, float(g.attrs["time"])


args = [a for a in sys.argv[1:] if not a.startswith("--")]
any_name = "--any-name" in sys.argv
na, a, ta = last_snapshot(args[0])
nb, b, tb = last_snapshot(args[1])
if any_name and abs(ta - tb) > 1e-9 * max(1.0, abs(ta)):
    sys.exit(f"last snapshots at different times: {ta} vs {tb} s")
if not any_name and na != nb:
    sys.exit(f"different last snapshots: {na} vs {nb}")
for key in a:
    if not np.array_equal(a[key], b[key]):
        diff = np.max(np.abs(a[key].astype(float) - b[key].astype(float)))
        sys.exit(f"{key} differs at snapshot {na}: max |difference| {diff:.3e}")
print(f"identical at snapshot {na}: {len(a['id'])} particles")
