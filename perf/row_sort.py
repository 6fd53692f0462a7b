#!/usr/bin/python3
"""Neighbor-list row sort: the insertion sort fused into the fill kernel
against Kokkos Kernels' CRS sort (sort_crs_matrix after an unsorted fill).

    perf/row_sort.py [--scene inputs/bench_20k.toml] [--steps 2000] [--repeat 5]
                     [--skin 0.0002] [--out perf/results]

Both from the same settled bed (perf/bench.py's, made if missing), with a
small skin so the list is rebuilt often; alternating runs, fenced stage
timers (--profile). Reports the neighbor-build time per rebuild
(rebuild::neighbor: count, scan, fill, sort, history carry, per-pair
constants) and the whole step rate. Both give bitwise the same lists
(tests: "Kokkos Kernels' CRS row sort gives bitwise ...").
Results: OUT/row_sort.csv (appended) and OUT/row_sort.md.
"""
import argparse
import csv
import datetime
import os
import statistics
import sys

import h5py

from common import OMP_ENV, ROOT, machine, restart_run, settled_bed_for


def rebuilds_at(settled):
    last = sorted(f for f in os.listdir(settled) if f.startswith("checkpoint-"))[-1]
    with h5py.File(os.path.join(settled, last), "r") as f:
        return int(f.attrs["n_rebuilds"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="inputs/bench_20k.toml")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--skin", type=float, default=0.0002)
    ap.add_argument("--settle", type=float, default=0.25)
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    a = ap.parse_args()
    env = OMP_ENV
    name, settled = settled_bed_for(a.scene, a.work, a.settle, tag="row_sort")
    before = rebuilds_at(settled)
    per_build = {"fused": [], "kokkos-kernels": []}
    rate = {"fused": [], "kokkos-kernels": []}
    n = 0
    for _ in range(a.repeat):
        for sort in per_build:
            r = restart_run(settled, a.steps, os.path.join(a.work, name + "-rowsort"),
                            ["--set", f"neighbor.row_sort={sort}", "--set", f"neighbor.skin={a.skin}"], env=env,
                            profile=True)
            builds = r["rebuilds"] - before
            if builds <= 0 or "rebuild::neighbor" not in r["stages"]:
                sys.exit(f"row_sort: no neighbor rebuild in {a.steps} steps of {name} at skin {a.skin} m: "
                         "nothing to time; raise --steps (the default 2000 rebuilds several times)")
            per_build[sort].append(r["stages"]["rebuild::neighbor"] / builds)
            rate[sort].append(r["rate"])
            n = r["n"]
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    host = machine()
    med = {k: statistics.median(v) for k, v in per_build.items()}
    med_rate = {k: statistics.median(v) for k, v in rate.items()}
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "row_sort.csv")
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.writer(f)
        if new:
            w.writerow(["date", "machine", "scene", "particles", "skin", "row_sort", "neighbor_build_ms",
                        "particle_steps_per_second", "runs"])
        for k in per_build:
            w.writerow([stamp, host, name, n, a.skin, k, f"{1e3 * med[k]:.3f}", f"{med_rate[k]:.4g}", a.repeat])
    with open(os.path.join(a.out, "row_sort.md"), "w") as f:
        f.write(f"Measured {stamp} on {host}; {name} ({n} particles), skin {a.skin} m, {a.steps} steps, "
                f"median of {a.repeat} alternating runs.\n\n")
        f.write("| row sort | neighbor build per rebuild (ms) | particle-steps/s |\n|---|---|---|\n")
        for k in per_build:
            f.write(f"| {k} | {1e3 * med[k]:.2f} | {med_rate[k]:.3g} |\n")
        f.write(f"\nKokkos Kernels / fused build time: {med['kokkos-kernels'] / med['fused']:.2f}\n")
    print(open(os.path.join(a.out, "row_sort.md")).read())


if __name__ == "__main__":
    main()
