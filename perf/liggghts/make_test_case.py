#!/usr/bin/python3
"""Write a development test case for the LIGGGHTS peer benchmark.

    make_test_case.py OUTDIR [--n 3000] [--ends periodic|walls] [--seed 1]

Writes OUTDIR/scene.toml and OUTDIR/initial.h5 in tumbler's layout: a bed of
randomly placed, non-overlapping spheres (2 mm and 5 mm species, equal total
volume) in the bottom half (z < 0) of a D = 6 cm, L = 18 cm tumbler, at rest.
Placement is random sequential addition (large spheres first), with the
periodic image in x taken into account when ends = "periodic". Species
indices follow tumbler: sorted names, so large = 0 and small = 1.
"""
import argparse
import math
import os
import sys

import numpy as np
import h5py

SCENE = """\
seed = {seed}

[tumbler]
diameter = 0.06
length = 0.18
ends = "{ends}"
{plates}rpm = 15.0
rotation_start = 0.0
fill = 0.5
fill_packing = 0.6

[species.small]
diameter = 0.002
spread = 0.05
density = 1308.0
volume_fraction = 0.5

[species.large]
diameter = 0.005
spread = 0.05
density = 1308.0
volume_fraction = 0.5

[material]
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.87
friction = 0.7
wall_restitution = 0.87
wall_friction = 0.7
characteristic_velocity = 1.0
tangential = "history"
kt_ratio = 1.0

[gravity]
g = 9.81
start = 0.0

[time]
dt = 5e-6
duration = 1.0

[neighbor]
skin = 0.0005
"""


def place(n_small, n_large, d_small, d_large, spread, diameter, length,
          periodic, rng, gap=1e-5):
    R = 0.5 * diameter
    radii = np.concatenate([
        0.5 * d_large * (1 + spread * rng.uniform(-1, 1, n_large)),
        0.5 * d_small * (1 + spread * rng.uniform(-1, 1, n_small))])
    # species index as tumbler numbers them: the sorted species names, so
    # "large" = 0 and "small" = 1 (see make_input.load_scene)
    species = np.concatenate([np.zeros(n_large, np.int32),
                              np.ones(n_small, np.int32)])
    rmax = radii.max()
    cell = 2 * rmax + gap
    nx = max(1, int(length // cell))
    cx = length / nx
    grid = {}
    pos = np.zeros((len(radii), 3))
    for i, r in enumerate(radii):
        for attempt in range(200000):
            x = rng.uniform(0, length) if periodic else rng.uniform(r + gap, length - r - gap)
            rho = (R - r - gap) * math.sqrt(rng.uniform(0, 1))
            phi = rng.uniform(0, 2 * math.pi)
            y, z = rho * math.cos(phi), rho * math.sin(phi)
            if z > 0:      # bottom half only
                z = -z
            ix, iy, iz = int(x // cx) % nx, int((y + R) // cell), int((z + R) // cell)
            ok = True
            for dx in (-1, 0, 1):
                jx = ix + dx
                if periodic:
                    jx %= nx
                elif jx < 0 or jx >= nx:
                    continue
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in grid.get((jx, iy + dy, iz + dz), ()):
                            d = pos[j] - (x, y, z)
                            if periodic:
                                d[0] -= length * round(d[0] / length)
                            if d @ d < (r + radii[j] + gap) ** 2:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                pos[i] = (x, y, z)
                grid.setdefault((ix, iy, iz), []).append(i)
                break
        else:
            sys.exit(f"make_test_case: could not place particle {i} of {len(radii)}")
    return pos, radii, species


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--n", type=int, default=3000, help="total particles (default 3000)")
    ap.add_argument("--ends", choices=["periodic", "walls"], default="periodic")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    d_small, d_large, spread = 0.002, 0.005, 0.05
    # equal volume: n_small d_small^3 = n_large d_large^3
    ratio = (d_large / d_small) ** 3
    n_large = int(round(a.n / (1 + ratio)))
    n_small = a.n - n_large
    rng = np.random.default_rng(a.seed)
    pos, radii, species = place(n_small, n_large, d_small, d_large, spread,
                                0.06, 0.18, a.ends == "periodic", rng)
    # tumbler orders particles by id; shuffle so species are interleaved
    order = rng.permutation(len(radii))
    pos, radii, species = pos[order], radii[order], species[order]
    os.makedirs(a.outdir, exist_ok=True)
    with open(os.path.join(a.outdir, "scene.toml"), "w") as f:
        # the LIGGGHTS input's end plates are static planes (make_input.py)
        plates = 'end_plates = "static"\n' if a.ends == "walls" else ""
        f.write(SCENE.format(seed=a.seed, ends=a.ends, plates=plates))
    with h5py.File(os.path.join(a.outdir, "initial.h5"), "w") as f:
        g = f.create_group("snapshots/000000")
        g["position"] = pos
        g["velocity"] = np.zeros_like(pos)
        g["radius"] = radii
        g["species"] = species.astype(np.int32)
        g["id"] = np.arange(len(radii), dtype=np.int64)
        g.attrs["time"] = 0.0
    vol = (4 / 3 * math.pi * radii ** 3)
    print(f"wrote {a.outdir}/scene.toml, initial.h5: {n_small} small + {n_large} large, "
          f"volume small/large = {vol[species == 1].sum():.3e}/{vol[species == 0].sum():.3e} m^3")


if __name__ == "__main__":
    main()
