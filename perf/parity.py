#!/usr/bin/python3
"""Backend parity: the final states of two runs of the same scene (e.g. the
OpenMP reference and the CUDA run of perf/gpu_check.sh), compared by global
id: the largest differences in x, v and w.

    perf/parity.py REFERENCE_RUN_DIR OTHER_RUN_DIR

Each directory holds the run's checkpoints; the newest is compared.
"""
import glob
import sys

import h5py
import numpy as np


def final(run):
    paths = sorted(glob.glob(run + "/checkpoint-*.h5"))
    if not paths:
        sys.exit(f"parity: no checkpoint-*.h5 in {run}")
    with h5py.File(paths[-1], "r") as f:
        order = np.argsort(f["gid"][:])
        return {k: f[k][:][order] for k in ("x", "v", "w")}, int(paths[-1].rsplit("-", 1)[1].split(".")[0])


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    (a, sa), (b, sb) = final(sys.argv[1]), final(sys.argv[2])
    if len(a["x"]) != len(b["x"]):
        sys.exit(f"parity: {len(a['x'])} particles in {sys.argv[1]}, {len(b['x'])} in {sys.argv[2]}")
    print(f"parity step {sa} ({sys.argv[1]}) vs {sb} ({sys.argv[2]}): "
          + ", ".join(f"max |d{k}| = {np.abs(a[k] - b[k]).max():.3g}" for k in a)
          + f" (max |v| = {np.abs(a['v']).max():.3g} m/s)")


if __name__ == "__main__":
    main()
