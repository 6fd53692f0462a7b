#!/usr/bin/python3
"""Turn a tumbler scene (TOML) and state (HDF5) into a run of Debian's LAMMPS.

    make_input.py SCENE.toml INITIAL.h5 OUTDIR [--steps N] [--snapshot first|last|STEP]

Writes OUTDIR/in.tumbler and OUTDIR/data.tumbler (atom_style sphere, the
particles of the snapshot; LAMMPS id = tumbler id + 1, type = species + 1).

The contact model is tumbler's (LIGGGHTS' hooke with tangential history) in
LAMMPS' `pair_style granular`: `hooke` kn eta_n0 with `damping
mass_velocity` (eta_n = eta_n0 m*), `tangential linear_history` kt 1 mu.
LAMMPS takes one kn per pair of types where tumbler (and LIGGGHTS) derive kn
from each pair's radii and masses: the constants here are those of the
nominal diameters (the +-5 % size spread changes kn by a few per cent), so
the trajectories are not tumbler's, but the work per step is: the same
particles, the same pairs in contact, the same neighbor skin and time step.
The drum is `fix wall/gran/region` on a cylinder region turning with the
drum (`rotate`), with the wall constants of the smallest species' nominal
size: this LAMMPS' `fix wall/gran zcylinder` with shear history is broken
(its wall speed accumulates over the atoms).
"""
import argparse
import importlib.util
import math
import os
import sys

import numpy as np

# the scene and state readers of the LIGGGHTS set-up (a module of the same name)
_spec = importlib.util.spec_from_file_location(
    "liggghts_make_input", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "liggghts", "make_input.py"))
lg = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lg)

SceneError = lg.SceneError


def hooke_constants(sc, i, j, wall=False):
    """kn, eta_n0 (= gamma_n / m*), kt of tumbler's law for nominal sizes."""
    ri = 0.5 * sc["species_diameter"][i]
    mi = sc["density"][i] * 4.0 / 3.0 * math.pi * ri ** 3
    Yi, nui = sc["youngs"][i], sc["poisson"][i]
    if wall:
        r_eff, m_eff = ri, mi
        Yj, nuj = sc["wall_youngs"], sc["wall_poisson"]
        e = sc["wall_restitution"]
    else:
        rj = 0.5 * sc["species_diameter"][j]
        mj = sc["density"][j] * 4.0 / 3.0 * math.pi * rj ** 3
        r_eff, m_eff = ri * rj / (ri + rj), mi * mj / (mi + mj)
        Yj, nuj = sc["youngs"][j], sc["poisson"][j]
        e = sc["restitution"]
    y_eff = 1.0 / ((1 - nui ** 2) / Yi + (1 - nuj ** 2) / Yj)
    v2 = sc["char_vel"] ** 2
    kn = 16.0 / 15.0 * math.sqrt(r_eff) * y_eff * (15.0 * m_eff * v2 / (16.0 * math.sqrt(r_eff) * y_eff)) ** 0.2
    damp = 4.0 / (1.0 + (math.pi / math.log(e)) ** 2)
    gamma_n = math.sqrt(damp * m_eff * kn)
    return kn, gamma_n / m_eff, sc["kt_ratio"] * kn


def make(scene_path, h5_path, outdir, steps=2000, snapshot="first"):
    sc = lg.load_scene(scene_path)
    st = lg.load_initial(h5_path, snapshot)
    lg.check_species(sc, st)
    if sc["tangential"] != "history":
        raise SceneError(f"material.tangential = {sc['tangential']!r}: this peer set-up covers 'history' only")
    if sc["law"] != "hooke" or sc["rolling"] != "none":
        raise SceneError(f"material.law = {sc['law']!r}, rolling = {sc['rolling']!r}: this peer set-up covers "
                         f"law = 'hooke' without rolling resistance only (LAMMPS' hertz/material and rolling sds "
                         f"are not mapped yet)")
    os.makedirs(outdir, exist_ok=True)
    R, L = 0.5 * sc["diameter"], sc["length"]
    nsp = len(sc["species_names"])
    rmax = float(st["radius"].max())
    pad = 2 * rmax
    if sc["ends"] == "periodic":
        xlo, xhi, boundary = 0.0, L, "p f f"
    else:
        xlo, xhi, boundary = -pad, L + pad, "f f f"
    box = ((xlo, -R - pad, -R - pad), (xhi, R + pad, R + pad))
    n = lg.write_data(os.path.join(outdir, "data.tumbler"), sc, st, box, wall_type=False,
                      writer="LAMMPS data file written by perf/lammps/make_input.py")
    omega = sc["rpm"] * 2 * math.pi / 60.0

    def law(kn, eta, kt, mu):
        return (f"hooke {kn:.10g} {eta:.10g} tangential linear_history {kt:.10g} 1.0 {mu:.10g} "
                f"damping mass_velocity")

    lines = [
        "# Debian's LAMMPS as a peer benchmark of tumbler, written by perf/lammps/make_input.py",
        f"# scene:   {sc['path']}",
        f"# initial: {os.path.abspath(h5_path)} snapshot {st['snapshot']} ({n} particles)",
        "units           si",
        "atom_style      sphere",
        "atom_modify     map array",
        f"boundary        {boundary}",
        "newton          off",
        "comm_modify     vel yes",
        "read_data       data.tumbler",
        f"neighbor        {sc['skin']:.10g} bin",
        "neigh_modify    delay 0 every 1 check yes",
        "pair_style      granular",
    ]
    for i in range(nsp):
        for j in range(i, nsp):
            lines.append(f"pair_coeff      {i + 1} {j + 1} " + law(*hooke_constants(sc, i, j), sc["friction"]))
    kn_w, eta_w, kt_w = hooke_constants(sc, int(np.argmin(sc["species_diameter"])), 0, wall=True)
    lines += [
        f"timestep        {sc['dt']:.10g}",
        f"variable        theta equal {omega:.12g}*elapsed*dt",
        f"region          drum cylinder x 0.0 0.0 {R:.12g} INF INF side in units box "
        "rotate v_theta 0.0 0.0 0.0 1.0 0.0 0.0",
        "fix             wall all wall/gran/region granular " + law(kn_w, eta_w, kt_w, sc["wall_friction"])
        + " region drum",
    ]
    if sc["ends"] == "walls":
        lines.append("fix             ends all wall/gran granular " + law(kn_w, eta_w, kt_w, sc["wall_friction"])
                     + f" xplane 0.0 {float(L)!r}")
    if sc["g"] != 0.0:
        lines.append(f"fix             grav all gravity {sc['g']:.10g} vector 0.0 0.0 -1.0")
    lines += [
        "fix             integr all nve/sphere",
        "thermo_style    custom step atoms ke",
        f"thermo          {max(1, steps)}",
        "thermo_modify   norm no lost error",
        f"run             {steps}",
    ]
    with open(os.path.join(outdir, "in.tumbler"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return {"n": n, "steps": steps, "omega": omega, "scene": sc}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("initial")
    ap.add_argument("outdir")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--snapshot", default="first")
    a = ap.parse_args()
    try:
        info = make(a.scene, a.initial, a.outdir, a.steps, a.snapshot)
    except (SceneError, OSError) as e:
        sys.exit(f"make_input: {e}")
    print(f"wrote {a.outdir}/in.tumbler and data.tumbler: {info['n']} particles, {a.steps} steps")


if __name__ == "__main__":
    main()
