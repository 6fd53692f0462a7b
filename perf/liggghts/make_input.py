#!/usr/bin/python3
"""Turn a tumbler scene (TOML) and initial state (HDF5) into a LIGGGHTS 3.8 run.

    make_input.py SCENE.toml INITIAL.h5 OUTDIR [--steps N] [options]

Writes into OUTDIR:
  in.tumbler     LIGGGHTS input script (runs N steps, rotation on from step 0)
  data.tumbler   read_data file, atom_style sphere, exactly the particles of
                 the HDF5 snapshot (LIGGGHTS id = tumbler id + 1,
                 type = species index + 1, wall material = n_species + 1)
  cylinder.stl   the drum wall, triangulated (see --facets / --axial-segments)

The drum wall is a fix mesh/surface with `surface_ang_vel` (a static mesh whose
surface velocity is that of a rigid rotation about +x), or with
--wall-motion move_mesh a mesh that really turns (fix move/mesh rotate).
End plates (ends = "walls") are static primitive xplane walls with the
cylinder's coefficients: a scene must say tumbler.end_plates = "static" (and
no plate_* coefficients of its own), else it is refused.
See README.md in this folder for the choices and caveats.
"""
import argparse
import math
import os
import subprocess
import sys
import tomllib

import numpy as np

FACET_TOL = 0.005          # default facet count: radial error <= this x r_min
TWO_SEVENTHS = 2.0 / 7.0


class SceneError(Exception):
    pass


# --------------------------------------------------------------------------
# scene and initial state
# --------------------------------------------------------------------------

def tumbler_binary():
    """$TUMBLER, else this tree's build/tumbler."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.environ.get("TUMBLER") or os.path.join(here, "..", "..", "build", "tumbler")


def resolved_scene(path, tumbler=None, overrides=()):
    """The scene as tumbler itself resolves it (`tumbler check --resolved`):
    every key at the value a run uses, defaults filled in, so no default is
    restated here. Raises SceneError with tumbler's own message if refused."""
    exe = tumbler or tumbler_binary()
    if not os.access(exe, os.X_OK):
        raise SceneError(f"no tumbler binary at {exe}: build it (bash scripts/build) or set TUMBLER=/path/to/tumbler")
    cmd = [exe, "check", path, "--resolved"]
    for o in overrides:
        cmd += ["--set", o]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise SceneError(run.stderr.strip() or f"{' '.join(cmd)} exited {run.returncode}")
    return tomllib.loads(run.stdout)


def load_scene(path, species_order="sorted", tumbler=None, overrides=()):
    """Scene values LIGGGHTS needs, from tumbler's resolved scene.

    species_order: "sorted" = species index i is the i-th species of the
    resolved scene, which is tumbler's own numbering (sorted names); "file" =
    the order of the [species.*] tables in the file (a deliberately other
    reading, for checking the mapping).
    """
    sc = resolved_scene(path, tumbler, overrides)
    tb, mat, species = sc["tumbler"], sc["material"], sc["species"]
    names = list(species.keys())
    if species_order == "file":
        with open(path, "rb") as f:
            names = list(tomllib.load(f)["species"].keys())   # tomllib keeps file order
    elif species_order != "sorted":
        raise SceneError(f"species order {species_order!r}: expected 'sorted' or 'file'")
    n = len(names)
    out = {
        "path": os.path.abspath(path),
        "diameter": tb["diameter"],
        "length": tb["length"],
        "ends": tb["ends"],
        "rpm": tb["rpm"],
        "species_names": names,
        "species_order": species_order,
        "species_diameter": [species[s]["diameter"] for s in names],
        "species_spread": [species[s]["spread"] for s in names],
        "density": [species[s]["density"] for s in names],
        # one elastic material for every species (the scene has no per-species E, nu)
        "youngs": [mat["youngs_modulus"]] * n,
        "poisson": [mat["poisson_ratio"]] * n,
        "wall_youngs": mat["wall_youngs_modulus"],
        "wall_poisson": mat["wall_poisson_ratio"],
        "restitution": mat["restitution"],
        "friction": mat["friction"],
        "wall_restitution": mat["wall_restitution"],
        "wall_friction": mat["wall_friction"],
        "char_vel": mat["characteristic_velocity"],
        "law": mat["law"],
        "rolling": mat["rolling"],
        "rolling_friction": mat.get("rolling_friction", 0.0),
        "wall_rolling_friction": mat.get("wall_rolling_friction", 0.0),
        "tangential": mat["tangential"],
        "kt_ratio": mat.get("kt_ratio"),               # None under Hertz, whose kt comes from E and nu
        "tangential_damping": mat["tangential_damping"],
        "g": sc["gravity"]["g"],
        "dt": sc["time"]["dt"],
        "skin": sc["neighbor"]["skin"],
    }
    # tumbler's walled default turns the plates with the drum; the input here
    # has static primitive planes and the cylinder's coefficients at the plates
    if out["ends"] == "walls":
        if tb["end_plates"] != "static":
            raise SceneError(f"scene {path}: tumbler.end_plates = {tb['end_plates']!r}: the LIGGGHTS input has static "
                             "end plates only; set tumbler.end_plates = \"static\"")
        for key in ("plate_friction", "plate_restitution"):
            wall_key = key.replace("plate_", "wall_")
            if mat[key] != out[wall_key]:
                raise SceneError(f"scene {path}: material.{key} differs from {wall_key}: the LIGGGHTS input gives "
                                 f"the end plates the cylinder's coefficients; remove material.{key}")
    return out


def pick_snapshot(snaps, snapshot):
    """'first', 'last', an exact group name, or a step number (000000 = 0)."""
    if not snaps:
        return None
    if snapshot == "first":
        return snaps[0]
    if snapshot == "last":
        return snaps[-1]
    if snapshot in snaps:
        return snapshot
    try:
        want = int(snapshot)
    except ValueError:
        return None
    hits = [s for s in snaps if s.isdigit() and int(s) == want]
    return hits[0] if hits else None


def load_initial(path, snapshot="first"):
    import h5py
    with h5py.File(path, "r") as f:
        if "snapshots" not in f:
            raise SceneError(f"{path}: no /snapshots group")
        snaps = sorted(f["snapshots"].keys())
        name = pick_snapshot(snaps, snapshot)
        if name is None:
            raise SceneError(f"{path}: no snapshot {snapshot!r} (have {', '.join(snaps[:5])}"
                             f"{', ...' if len(snaps) > 5 else ''})")
        snapshot = name
        g = f["snapshots"][snapshot]
        missing = [k for k in ("position", "velocity", "radius", "species", "id") if k not in g]
        if missing:
            raise SceneError(f"{path}: /snapshots/{snapshot} lacks {', '.join(missing)}")
        st = {k: np.asarray(g[k][...]) for k in ("position", "velocity", "radius", "species", "id")}
        for k in ("angular_velocity", "omega"):
            if k in g:
                st["omega"] = np.asarray(g[k][...])
                break
    n = len(st["radius"])
    if n == 0:
        raise SceneError(f"{path}: snapshot {snapshot} holds no particles")
    for k, shape in (("position", (n, 3)), ("velocity", (n, 3)), ("id", (n,)), ("species", (n,))):
        if st[k].shape != shape:
            raise SceneError(f"{path}: {k} has shape {st[k].shape}, expected {shape}")
    if "omega" not in st:
        st["omega"] = np.zeros((n, 3))
    st["snapshot"] = snapshot
    return st


# --------------------------------------------------------------------------
# contact model
# --------------------------------------------------------------------------

def contact_model(sc, none_model="off"):
    """The model part shared by pair_style gran and every fix wall/gran.

    Returns (models, keywords, zero_friction). tangential = "none" (no
    tangential force at all) is `tangential off` -- which LIGGGHTS 3.8 warns
    is "not located in any whitelist" and runs in its generic kernel -- or,
    with none_model = "no_history", `tangential no_history` with every
    friction coefficient 0: also an exactly zero tangential force, in a
    whitelisted model. Both ran equally fast in the 3000-particle test bed.
    """
    tang = sc["tangential"]
    if sc["law"] not in ("hooke", "hertz"):
        raise SceneError(f"material.law = {sc['law']!r}: expected 'hooke' or 'hertz'")
    words = ["model", sc["law"]]
    zero_friction = False
    if tang == "history":
        words += ["tangential", "history"]
    elif tang == "none" and none_model == "off":
        words += ["tangential", "off"]
    elif tang == "none" and none_model == "no_history":
        words += ["tangential", "no_history"]
        zero_friction = True
    elif tang == "no_history":
        words += ["tangential", "no_history"]
    else:
        raise SceneError(f"material.tangential = {tang!r}: expected 'history' or 'none'")
    if sc["rolling"] in ("cdt", "epsd2"):
        words += ["rolling_friction", sc["rolling"]]
    elif sc["rolling"] != "none":
        raise SceneError(f"material.rolling = {sc['rolling']!r}: expected 'none', 'cdt' or 'epsd2'")
    keywords = []
    if tang != "none" and sc["law"] == "hooke":
        kr = sc["kt_ratio"]
        if abs(kr - 1.0) < 1e-9:
            pass                             # LIGGGHTS default: kt = kn
        elif abs(kr - TWO_SEVENTHS) < 1e-3:
            keywords += ["ktToKnUser", "on"]  # kt = 0.285714286 kn
        else:
            raise SceneError(
                f"material.kt_ratio = {kr}: LIGGGHTS 3.8 hooke only offers kt = kn "
                f"(kt_ratio = 1) or kt = 2/7 kn (ktToKnUser on)")
    if tang != "none":
        td = sc["tangential_damping"]
        if td is not None and not td:
            keywords += ["tangential_damping", "off"]
    return " ".join(words), " ".join(keywords), zero_friction


# --------------------------------------------------------------------------
# mesh
# --------------------------------------------------------------------------

def radial_error(R, n):
    """Half the sagitta of an n-gon whose facets straddle radius R."""
    c = math.cos(math.pi / n)
    return 0.5 * (2.0 * R / (1.0 + c)) * (1.0 - c)


def auto_facets(R, rmin, tol=FACET_TOL):
    """Smallest multiple of 4 (>= 32) facets with radial error <= tol * rmin."""
    n = 32
    while radial_error(R, n) > tol * rmin:
        n += 4
    return n


def cylinder_mesh(R, L, n_theta, n_x, phase=0.0):
    """Triangles of a faceted cylinder about x, x in [0, L].

    Nodes sit on radius R_n = R * 2 / (1 + cos(pi/n)), so the facet planes
    lie between R cos(..) and R: the radial error is +-(sagitta/2) around R.
    A node lies at the bottom (theta = -pi/2) when n_theta % 4 == 0 and
    phase = 0; phase = 0.5 (of a facet) puts a facet centre there instead.
    Triangle vertices are ordered so the normal points towards the axis.
    """
    half = math.pi / n_theta
    Rn = R * 2.0 / (1.0 + math.cos(half))
    th = -0.5 * math.pi + 2 * math.pi * (np.arange(n_theta) - phase) / n_theta
    yz = np.stack([Rn * np.cos(th), Rn * np.sin(th)], axis=1)
    xs = np.linspace(0.0, L, n_x + 1)
    tris = []
    for k in range(n_theta):
        a, b = yz[k], yz[(k + 1) % n_theta]
        for i in range(n_x):
            x0, x1 = xs[i], xs[i + 1]
            p00 = (x0, a[0], a[1]); p01 = (x0, b[0], b[1])
            p10 = (x1, a[0], a[1]); p11 = (x1, b[0], b[1])
            # going a->b is counter-clockwise seen from +x; inward normal
            # n = (p01-p00) x (p10-p00) points to the axis for this order
            tris.append((p00, p10, p01))
            tris.append((p01, p10, p11))
    sagitta = Rn * (1 - math.cos(half))
    return tris, {"n_theta": n_theta, "n_x": n_x, "node_radius": Rn,
                  "facet_radius": Rn * math.cos(half), "radial_error": 0.5 * sagitta,
                  "facet_angle_deg": 360.0 / n_theta,
                  "min_triangle_angle_deg": math.degrees(math.atan2(2 * Rn * math.sin(half), L / n_x))}


def write_stl(path, tris, name="tumbler_cylinder"):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for p0, p1, p2 in tris:
            p0, p1, p2 = map(np.asarray, (p0, p1, p2))
            n = np.cross(p1 - p0, p2 - p0)
            n /= np.linalg.norm(n)
            f.write(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}\n    outer loop\n")
            for p in (p0, p1, p2):
                f.write(f"      vertex {p[0]:.12e} {p[1]:.12e} {p[2]:.12e}\n")
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


# --------------------------------------------------------------------------
# data file
# --------------------------------------------------------------------------

def check_species(sc, st):
    """Refuse a species mapping that does not fit the particle sizes."""
    sp = st["species"].astype(np.int64)
    nsp = len(sc["species_names"])
    if sp.min() < 0 or sp.max() >= nsp:
        raise SceneError(f"species index out of range [0, {nsp})")
    bad = []
    for i, (name, d, s) in enumerate(zip(sc["species_names"], sc["species_diameter"],
                                         sc["species_spread"])):
        dd = 2.0 * st["radius"][sp == i]
        if len(dd) and (dd.min() < d * (1 - s) * (1 - 1e-6) or dd.max() > d * (1 + s) * (1 + 1e-6)):
            bad.append(f"index {i} -> {name} (diameter {d} +- {s:.0%}) has particles of "
                       f"{dd.min():.4g}..{dd.max():.4g} m")
    if bad:
        other = "file" if sc["species_order"] == "sorted" else "sorted"
        raise SceneError("species sizes do not match the scene with species order "
                         f"'{sc['species_order']}': " + "; ".join(bad) +
                         f" (try --species-order {other})")


def write_data(path, sc, st, box, wall_type=True, writer="LIGGGHTS data file written by perf/liggghts/make_input.py"):
    """read_data file of the particles (atom_style sphere); wall_type: one atom
    type more than species, for the wall material (LIGGGHTS), else none (LAMMPS)."""
    n = len(st["radius"])
    ntypes = len(sc["species_names"]) + (1 if wall_type else 0)
    sp = st["species"].astype(np.int64)
    if n and (sp.min() < 0 or sp.max() >= len(sc["species_names"])):
        raise SceneError(f"species index out of range [0, {len(sc['species_names'])})")
    ids = st["id"].astype(np.int64) + 1
    if len(np.unique(ids)) != n:
        raise SceneError("particle ids are not unique")
    pos = st["position"].astype(np.float64).copy()
    L = sc["length"]
    if sc["ends"] == "periodic":
        pos[:, 0] = np.mod(pos[:, 0], L)
        pos[pos[:, 0] >= L, 0] = 0.0
    lo, hi = np.asarray(box[0]), np.asarray(box[1])
    bad = np.any((pos < lo) | (pos > hi), axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise SceneError(f"{bad.sum()} particles lie outside the box, e.g. id {ids[i]-1} at {pos[i]}")
    dens = np.asarray(sc["density"])[sp]
    with open(path, "w") as f:
        f.write(f"{writer} from {sc['path']}\n\n")
        f.write(f"{n} atoms\n{ntypes} atom types\n\n")
        for d, (a, b) in zip("xyz", zip(lo, hi)):
            f.write(f"{float(a)!r} {float(b)!r} {d}lo {d}hi\n")
        f.write("\nAtoms\n\n")
        cols = np.column_stack([ids, sp + 1, 2.0 * st["radius"], dens, pos])
        np.savetxt(f, cols, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])
        f.write("\nVelocities\n\n")
        cols = np.column_stack([ids, st["velocity"], st["omega"]])
        np.savetxt(f, cols, fmt=["%d"] + ["%.17g"] * 6)
    return n


# --------------------------------------------------------------------------
# input script
# --------------------------------------------------------------------------

def matrix(vals_pp, val_pw, nsp):
    """nt x nt table (row-major) for peratomtypepair: species pairs, then wall."""
    nt = nsp + 1
    rows = []
    for i in range(nt):
        row = []
        for j in range(nt):
            row.append(val_pw if (i == nt - 1 or j == nt - 1) else vals_pp)
        rows.append(" ".join(f"{v:.10g}" for v in row))
    return " &\n    ".join(rows)


def make(scene_path, h5_path, outdir, steps=2000, facets=None,
         axial_segments=None, wall_motion="surface_ang_vel", processors="* 1 1",
         final_dump=False, thermo=None, snapshot="first", check_timestep=False,
         mesh_phase=0.0, none_model="off", species_order="sorted"):
    sc = load_scene(scene_path, species_order)
    st = load_initial(h5_path, snapshot)
    check_species(sc, st)
    os.makedirs(outdir, exist_ok=True)
    R, L = 0.5 * sc["diameter"], sc["length"]
    nsp = len(sc["species_names"])
    wtype = nsp + 1
    rmax = float(st["radius"].max()) if len(st["radius"]) else 0.0
    rmin = float(st["radius"].min()) if len(st["radius"]) else 0.0

    # mesh: n_x axial segments of about R/2 keep the smallest triangle angle
    # near 2x the facet angle, so that `curvature` fits between the two
    facets = facets or auto_facets(R, rmin)
    if facets % 4:
        raise SceneError("--facets must be a multiple of 4")
    n_x = axial_segments or max(1, math.ceil(L / (0.5 * R)))
    tris, mi = cylinder_mesh(R, L, facets, n_x, mesh_phase)
    # `curvature` must exceed the angle between neighbouring facets (so their
    # shared edges are inactive: one contact per sphere, no edge double counts)
    # and stay below every triangle angle (LIGGGHTS refuses the mesh otherwise)
    fa, ma = mi["facet_angle_deg"], mi["min_triangle_angle_deg"]
    if ma < 1.2 * fa:
        raise SceneError(f"mesh: smallest triangle angle {ma:.3f} deg is too close to the facet "
                         f"angle {fa:.3f} deg; use more axial segments")
    curvature = min(1.5 * fa, 0.5 * (fa + ma))
    write_stl(os.path.join(outdir, "cylinder.stl"), tris)

    # box: y, z a little beyond the nodes; x periodic [0, L) or padded
    pad = max(2 * rmax, 0.02 * R)
    ylo = -(mi["node_radius"] + pad)
    if sc["ends"] == "periodic":
        xlo, xhi, boundary = 0.0, L, "p f f"
    else:
        xlo, xhi, boundary = -pad, L + pad, "f f f"
    box = ((xlo, ylo, ylo), (xhi, -ylo, -ylo))
    n = write_data(os.path.join(outdir, "data.tumbler"), sc, st, box)

    model, model_kw, zero_friction = contact_model(sc, none_model)
    mu, mu_w = (0.0, 0.0) if zero_friction else (sc["friction"], sc["wall_friction"])
    omega = sc["rpm"] * 2 * math.pi / 60.0
    Y = sc["youngs"] + [sc["wall_youngs"]]
    nu = sc["poisson"] + [sc["wall_poisson"]]
    thermo = thermo or max(1, steps)

    lines = [
        f"# LIGGGHTS {('3.8')} peer benchmark of tumbler, written by perf/liggghts/make_input.py",
        f"# scene:   {sc['path']}",
        f"# initial: {os.path.abspath(h5_path)} snapshot {st['snapshot']} ({n} particles)",
        f"# species: {', '.join(f'{s} = type {i+1}' for i, s in enumerate(sc['species_names']))}; wall = type {wtype}",
        f"# mesh: {mi['n_theta']} facets x {mi['n_x']} axial segments = {len(tris)} triangles, "
        f"radial faceting error +-{mi['radial_error']:.3e} m = {mi['radial_error']/max(rmin,1e-30):.2e} r_min",
        "",
        "atom_style      sphere",
        "atom_modify     map array",
        f"boundary        {boundary}",
        "newton          off",
        "communicate     single vel yes",
        "units           si",
        f"processors      {processors}",
        "read_data       data.tumbler",
        "",
        f"neighbor        {sc['skin']:.10g} bin",
        "neigh_modify    delay 0",
        "",
        "# material: types 1..%d are species, %d is the wall" % (nsp, wtype),
        "fix m1 all property/global youngsModulus peratomtype " + " ".join(f"{v:.10g}" for v in Y),
        "fix m2 all property/global poissonsRatio peratomtype " + " ".join(f"{v:.10g}" for v in nu),
        f"fix m3 all property/global coefficientRestitution peratomtypepair {wtype} &\n    "
        + matrix(sc["restitution"], sc["wall_restitution"], nsp),
        f"fix m4 all property/global coefficientFriction peratomtypepair {wtype} &\n    "
        + matrix(mu, mu_w, nsp),
        f"fix m5 all property/global characteristicVelocity scalar {sc['char_vel']:.10g}",
    ] + ([f"fix m6 all property/global coefficientRollingFriction peratomtypepair {wtype} &\n    "
          + matrix(sc["rolling_friction"], sc["wall_rolling_friction"], nsp)] if sc["rolling"] != "none" else []) + [
        "",
        f"pair_style      gran {model} {model_kw}".rstrip(),
        "pair_coeff      * *",
        f"timestep        {sc['dt']:.10g}",
        "",
    ]
    if sc["g"] != 0.0:
        lines += [f"fix grav all gravity {sc['g']:.10g} vector 0.0 0.0 -1.0"]
    mesh = (f"fix cyl all mesh/surface file cylinder.stl type {wtype} "
            f"curvature {curvature:.6g}")
    if omega != 0.0 and wall_motion == "surface_ang_vel":
        mesh += f" surface_ang_vel origin 0.0 0.0 0.0 axis 1.0 0.0 0.0 omega {omega:.12g}"
    lines += [mesh,
              f"fix cylwall all wall/gran {model} mesh n_meshes 1 meshes cyl {model_kw}".rstrip()]
    if omega != 0.0 and wall_motion == "move_mesh":
        ax = 1.0 if omega > 0 else -1.0
        lines += [f"fix cylrot all move/mesh mesh cyl rotate origin 0.0 0.0 0.0 "
                  f"axis {ax} 0.0 0.0 period {2 * math.pi / abs(omega):.12g}"]
    if sc["ends"] == "walls":
        lines += [f"fix end0 all wall/gran {model} primitive type {wtype} xplane 0.0 {model_kw}".rstrip(),
                  f"fix end1 all wall/gran {model} primitive type {wtype} xplane {float(L)!r} {model_kw}".rstrip()]
    lines += ["", "fix integr all nve/sphere", ""]
    if check_timestep:
        lines += [f"fix ts all check/timestep/gran {thermo} 0.2 0.2"]
        lines += ["thermo_style    custom step atoms ke f_ts[1] f_ts[2]"]
    else:
        lines += ["thermo_style    custom step atoms ke"]
    lines += [f"thermo          {thermo}",
              "thermo_modify   norm no lost error",
              "",
              f"run             {steps}"]
    if final_dump:
        lines += ["",
                  "# final state, written after the timed loop",
                  "write_dump all custom final.dump id type radius x y z vx vy vz "
                  "omegax omegay omegaz modify sort id format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\""]
    with open(os.path.join(outdir, "in.tumbler"), "w") as f:
        f.write("\n".join(lines) + "\n")
    info = {"n": n, "steps": steps, "mesh": mi, "triangles": len(tris),
            "curvature_deg": curvature, "omega": omega, "rmin": rmin, "rmax": rmax,
            "box": box, "scene": sc}
    return info


def add_common_args(ap):
    ap.add_argument("--steps", type=int, default=2000, help="steps to run (default 2000)")
    ap.add_argument("--facets", type=int, default=None,
                    help=f"facets around the drum (multiple of 4; default: the fewest whose "
                         f"radial error is <= {FACET_TOL} x the smallest particle radius)")
    ap.add_argument("--axial-segments", type=int, default=None,
                    help="mesh segments along x (default ceil(L / (R/2)))")
    ap.add_argument("--wall-motion", choices=["surface_ang_vel", "move_mesh"],
                    default="surface_ang_vel",
                    help="static mesh with rotational surface velocity (default) or a mesh "
                         "that really turns (fix move/mesh rotate)")
    ap.add_argument("--processors", default="* 1 1",
                    help="LIGGGHTS processors grid (default '* 1 1': slabs along x)")
    ap.add_argument("--snapshot", default="first",
                    help="snapshot: 'first' (default), 'last', a group name or a step number")
    ap.add_argument("--species-order", choices=["sorted", "file"], default="sorted",
                    help="species index -> [species.NAME]: 'sorted' names (tumbler's order, "
                         "default) or the order in the file")
    ap.add_argument("--none-model", choices=["off", "no_history"], default="off",
                    help="tangential = 'none' as 'tangential off' (default) or as "
                         "'tangential no_history' with zero friction (same forces)")
    ap.add_argument("--mesh-phase", type=float, default=0.0,
                    help="turn the mesh by this fraction of a facet (0: a node at the bottom, "
                         "0.5: a facet centre at the bottom)")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("initial")
    ap.add_argument("outdir")
    add_common_args(ap)
    ap.add_argument("--final-dump", action="store_true",
                    help="write final.dump (write_dump after the run, outside the timed loop)")
    ap.add_argument("--check-timestep", action="store_true",
                    help="add fix check/timestep/gran (costs time; not for timing runs)")
    a = ap.parse_args()
    try:
        info = make(a.scene, a.initial, a.outdir, steps=a.steps, facets=a.facets,
                    axial_segments=a.axial_segments, wall_motion=a.wall_motion,
                    processors=a.processors, final_dump=a.final_dump, snapshot=a.snapshot,
                    check_timestep=a.check_timestep, mesh_phase=a.mesh_phase,
                    none_model=a.none_model, species_order=a.species_order)
    except (SceneError, OSError) as e:
        sys.exit(f"make_input: {e}")
    mi = info["mesh"]
    print(f"wrote {a.outdir}/in.tumbler, data.tumbler ({info['n']} particles), cylinder.stl "
          f"({info['triangles']} triangles: {mi['n_theta']} facets x {mi['n_x']} segments, "
          f"radial error +-{mi['radial_error']:.2e} m = {mi['radial_error']/info['rmin']:.1e} r_min)")


if __name__ == "__main__":
    main()
