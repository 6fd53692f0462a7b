#!/usr/bin/python3
"""tumbler against LIGGGHTS 3.8 on the same drum, from the same particles:
the dynamic angle of repose and the radial segregation over several seeds.

    drum_compare.py [--scene inputs/drum_hertz_cdt.toml] [--seeds 1 2 3] [--np 2] [--work runs/drum_compare]

For each seed tumbler runs the scene from its random insertion (--set
seed=S); LIGGGHTS (perf/liggghts/run.py) starts from tumbler's first
snapshot, the same particles at t = 0, and runs as many steps. Both final
states are measured alike: the angle from the downward vertical to the
bed's volume centroid in the y-z plane (tumbler's `repose_angle_deg`) and
the volume-weighted mean distance of the small and the large centres from
the axis over R (`radial_small`, `radial_large`). Prints one row per seed
and code, then each code's mean and seed spread, and writes the table to
WORK/drum_compare.md. Runs that exist are reused (delete WORK to redo).
"""
import argparse
import math
import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TUMBLER = os.path.join(ROOT, "build", "tumbler")


def measures(path, radius_drum, small, large):
    """(angle deg, r_S/R, r_L/R) of the last snapshot in path."""
    with h5py.File(path, "r") as f:
        g = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
        x, r, sp = g["position"][:], g["radius"][:], g["species"][:]
    vol = r ** 3
    cy, cz = np.average(x[:, 1], weights=vol), np.average(x[:, 2], weights=vol)
    rho = np.hypot(x[:, 1], x[:, 2])
    radial = [np.average(rho[sp == k], weights=vol[sp == k]) / radius_drum for k in (small, large)]
    return math.degrees(math.atan2(cy, -cz)), radial[0], radial[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(ROOT, "inputs", "drum_hertz_cdt.toml"))
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--np", type=int, default=2, help="LIGGGHTS ranks (tumbler: OMP_NUM_THREADS as set)")
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "drum_compare"))
    a = ap.parse_args()
    with open(a.scene, "rb") as f:
        sc = tomllib.load(f)
    names = sorted(sc["species"])  # tumbler's species order
    small = min(range(len(names)), key=lambda k: sc["species"][names[k]]["diameter"])
    large = max(range(len(names)), key=lambda k: sc["species"][names[k]]["diameter"])
    dt, duration = sc["time"]["dt"], sc["time"]["duration"]
    steps = int(round(duration / dt))
    radius_drum = 0.5 * sc["tumbler"]["diameter"]
    os.makedirs(a.work, exist_ok=True)
    rows = []
    for seed in a.seeds:
        out = os.path.join(a.work, f"tumbler-{seed}")
        if not os.path.exists(os.path.join(out, "checkpoint-%012d.h5" % steps)):
            subprocess.run([TUMBLER, "run", a.scene, "--set", f"seed={seed}", "--set", f"output.snapshot_every={duration}",
                            "--out", out, "--force"], check=True, stdout=subprocess.DEVNULL)
        lg = os.path.join(a.work, f"liggghts-{seed}.h5")
        if not os.path.exists(lg):
            subprocess.run([sys.executable, os.path.join(HERE, "run.py"), a.scene, os.path.join(out, "tumbler.h5"),
                            "--snapshot", "first", "--steps", str(steps), "--np", str(a.np), "--final-h5", lg],
                           check=True, stdout=subprocess.DEVNULL)
        for code, path in (("tumbler", os.path.join(out, "tumbler.h5")), ("LIGGGHTS 3.8", lg)):
            rows.append((seed, code) + measures(path, radius_drum, small, large))
            print("seed %d %-12s angle %.2f deg, r_S/R %.4f, r_L/R %.4f" % rows[-1], flush=True)
    lines = [f"`perf/liggghts/drum_compare.py --scene {os.path.relpath(a.scene, ROOT)} --seeds "
             + " ".join(map(str, a.seeds)) + f"`: {steps} steps ({duration} s), final states", "",
             "| seed | code | repose angle (deg) | r_S/R | r_L/R |", "|---|---|---|---|---|"]
    lines += ["| %d | %s | %.2f | %.4f | %.4f |" % r for r in rows]
    for code in ("tumbler", "LIGGGHTS 3.8"):
        v = np.array([r[2:] for r in rows if r[1] == code])
        mean, spread = v.mean(axis=0), (v.std(axis=0, ddof=1) if len(v) > 1 else np.zeros(3))
        lines.append("| mean +- sd | %s | %.2f +- %.2f | %.4f +- %.4f | %.4f +- %.4f |"
                     % (code, mean[0], spread[0], mean[1], spread[1], mean[2], spread[2]))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(a.work, "drum_compare.md"), "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
