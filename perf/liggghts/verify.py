#!/usr/bin/python3
"""Check that the generated LIGGGHTS wall behaves like tumbler's drum.

    verify.py [--np 2] [--keep DIR]

Single small spheres (r = 1 mm, far apart, no particle contacts) on the bottom
facet of the meshed drum, at axial positions chosen to sit inside a triangle,
on a triangle diagonal, on an axial segment boundary, on the MPI slab boundary
(x = L/2 with 2 ranks) and on the periodic boundary (x = 0):

 static   rpm = 0: the resting overlap must be m g / kn of a single
          particle-wall contact (a doubly counted coplanar edge would halve it).
 rotate   rpm = 15, surface_ang_vel and move/mesh: after spin-up the sphere
          rolls on the wall without slip: the velocity of the sphere's surface
          at the contact equals the rigid drum velocity Omega x r_contact
          there (to 0.5 % of Omega R), with omega_x > 0. This checks sign and
          magnitude of the wall velocity at the contact point; a wall whose
          speed acted at the particle centre (primitive wall/gran shear) would
          leave a slip of Omega r = 3.3 % of Omega R. (A sphere at rest at the
          bottom would spin at omega_x = Omega R_f / (r - d/2); the spheres
          here still rock about the bottom, so the centre's motion is included.)
 none     tangential = "none" (as `tangential off` and as `no_history` with
          zero friction): the wall cannot spin the sphere (omega_x = 0).

Exits 0 when every check passes. Uses make_input.py, so it checks the
generated input as the benchmark runs it.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_input  # noqa: E402
import run as runmod  # noqa: E402

SCENE = """\
seed = 1
[tumbler]
diameter = 0.06
length = 0.18
ends = "periodic"
rpm = {rpm}
rotation_start = 0.0
fill = 0.5
fill_packing = 0.6
[species.small]
diameter = 0.002
spread = 0.0
density = 1308.0
volume_fraction = 1.0
[material]
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.87
friction = 0.7
wall_restitution = 0.87
wall_friction = 0.7
characteristic_velocity = 1.0
tangential = "{tangential}"
kt_ratio = 1.0
[gravity]
g = 9.81
start = 0.0
[time]
dt = 5e-6
duration = 1.0
"""

R, L, r, rho, Y, nu, V, g = 0.03, 0.18, 0.001, 1308.0, 1e7, 0.3, 1.0, 9.81
FACETS = None
XS = [1e-7, 0.003, 0.0075, 0.012, 0.015, 0.09, 0.1275]
WHERE = ["periodic boundary", "triangle interior", "triangle diagonal", "triangle interior",
         "segment boundary", "slab/segment boundary", "triangle diagonal"]


def wall_kn():
    m = rho * 4 / 3 * math.pi * r ** 3
    yeff = 1.0 / ((1 - nu ** 2) / Y + (1 - nu ** 2) / Y)
    s = math.sqrt(r)     # wall contact: R* = r, m* = m
    kn = 16 / 15 * s * yeff * (15 * m * V * V / (16 * s * yeff)) ** 0.2
    return m, kn


def case(workdir, name, rpm, tangential, steps, np_, wall_motion="surface_ang_vel",
         none_model="off"):
    d = os.path.join(workdir, name)
    os.makedirs(d, exist_ok=True)
    scene = os.path.join(d, "scene.toml")
    with open(scene, "w") as f:
        f.write(SCENE.format(rpm=rpm, tangential=tangential))
    m, kn = wall_kn()
    delta = m * g / kn
    nf = FACETS or make_input.auto_facets(R, r)
    c = math.cos(math.pi / nf)
    Rf = 2 * R / (1 + c) * c   # radius of the facet planes (make_input.cylinder_mesh)
    n = len(XS)
    pos = np.column_stack([XS, np.zeros(n), np.full(n, -(Rf - r + delta))])
    with h5py.File(os.path.join(d, "initial.h5"), "w") as f:
        gr = f.create_group("snapshots/000000")
        gr["position"] = pos
        gr["velocity"] = np.zeros((n, 3))
        gr["radius"] = np.full(n, r)
        gr["species"] = np.zeros(n, np.int32)
        gr["id"] = np.arange(n, dtype=np.int64)
    info = make_input.make(scene, os.path.join(d, "initial.h5"), d, steps=steps,
                           final_dump=True, mesh_phase=0.5, wall_motion=wall_motion,
                           facets=nf, none_model=none_model)
    assert abs(info["mesh"]["facet_radius"] - Rf) < 1e-15
    p = subprocess.run(["mpirun", "-np", str(np_), "--oversubscribe", "--allow-run-as-root",
                        "liggghts", "-in", "in.tumbler"], cwd=d, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0 or "ERROR" in p.stdout:
        runmod.fail(f"LIGGGHTS failed in {d}", p.stdout)
    warn = [l for l in p.stdout.splitlines() if "WARNING" in l]
    _, st = runmod.read_dump(os.path.join(d, "final.dump"))
    return st, info, delta, Rf, warn


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--keep", default=None)
    ap.add_argument("--facets", type=int, default=None, help="as make_input.py --facets")
    a = ap.parse_args()
    global FACETS
    FACETS = a.facets
    workdir = a.keep or tempfile.mkdtemp(prefix="liggghts-verify-")
    ok = True

    def report(cond, text):
        nonlocal ok
        ok = ok and cond
        print(("PASS " if cond else "FAIL ") + text)

    try:
        # static: resting overlap of one contact
        st, info, delta, Rf, warn = case(workdir, "static", 0.0, "history", 8000, a.np)
        for w in warn:
            print("  liggghts:", w)
        ov = -(Rf - r - (-st["z"]))          # overlap with the bottom facet plane
        for x, o in zip(st["x"], ov):
            where = WHERE[XS.index(min(XS, key=lambda q: abs(q - x)))]
            report(abs(o / delta - 1) < 0.02,
                   f"static  x = {x:.4g} m ({where}): overlap {o:.4e} m = {o / delta:.4f} x m g/kn")

        # rotating wall: rolling without slip, omega_x = Omega R_f / (r - d/2)
        omega = 15.0 * 2 * math.pi / 60
        for mode in ("surface_ang_vel", "move_mesh"):
            st, info, delta, Rf, warn = case(workdir, "rotate_" + mode, 15.0, "history", 30000,
                                             a.np, wall_motion=mode)
            # no-slip at the contact: particle surface velocity = rigid wall velocity
            rho_c = np.hypot(st["y"], st["z"])
            nrm = np.column_stack([np.zeros_like(rho_c), st["y"] / rho_c, st["z"] / rho_c])
            arm = (st["radius"] - 0.5 * delta)[:, None] * nrm
            pc = np.column_stack([st["x"], st["y"], st["z"]]) + arm        # contact point
            w = np.column_stack([st["omegax"], st["omegay"], st["omegaz"]])
            v = np.column_stack([st["vx"], st["vy"], st["vz"]])
            v_part = v + np.cross(w, arm)
            v_wall = np.cross(np.array([omega, 0.0, 0.0]), pc)
            slip = v_part - v_wall
            slip -= np.sum(slip * nrm, axis=1)[:, None] * nrm
            ref = omega * R
            for i in range(len(rho_c)):
                # omega_x that rolling without slip needs, given the centre's motion
                t = np.array([0.0, -nrm[i, 2], nrm[i, 1]])                 # +x x n
                need = (np.dot(v_wall[i], t) - np.dot(v[i], t)) / (st["radius"][i] - 0.5 * delta)
                report(np.linalg.norm(slip[i]) < 0.005 * ref and w[i, 0] > 0,
                       f"{mode:15s} x = {st['x'][i]:.4g}: contact slip {np.linalg.norm(slip[i]):.2e} m/s "
                       f"= {np.linalg.norm(slip[i]) / ref:.1e} x Omega R; omega_x = {w[i, 0]:+.4f} rad/s, "
                       f"no-slip needs {need:+.4f}; a wall moving at the particle centre's "
                       f"radius would leave {omega * r / ref:.1e} x Omega R of slip")
            print(f"  {mode}: spheres at {np.degrees(np.arctan2(st['y'], -st['z'])).round(2)} deg from the "
                  f"bottom (+: towards +y), centre speed {np.hypot(st['vy'], st['vz']).round(4)} m/s "
                  f"(rocking about the bottom, which rolling without slip hardly damps); "
                  f"steady rolling would be omega_x = Omega R_f / (r - d/2) = "
                  f"{omega * Rf / (r - 0.5 * delta):+.4f} rad/s")

        # no tangential force: the wall cannot spin the sphere
        for nm in ("off", "no_history"):
            st, info, delta, Rf, warn = case(workdir, "none_" + nm, 15.0, "none", 4000, a.np,
                                             none_model=nm)
            report(np.abs(st["omegax"]).max() < 1e-9 and np.abs(st["vy"]).max() < 1e-9,
                   f"none ({nm}): max |omega_x| = {np.abs(st['omegax']).max():.2e}, "
                   f"max |v_y| = {np.abs(st['vy']).max():.2e}")
    finally:
        if a.keep is None:
            shutil.rmtree(workdir, ignore_errors=True)
    print("verify: " + ("all checks passed" if ok else "SOME CHECKS FAILED"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
