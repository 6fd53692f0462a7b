#!/usr/bin/python3
"""Run LIGGGHTS 3.8 on a tumbler scene and print one CSV line.

    run.py SCENE.toml INITIAL.h5 [--steps N] [--np 2] [options]

Generates the input with make_input.py in a temporary directory, runs

    mpirun -np NP --oversubscribe --allow-run-as-root liggghts -in in.tumbler

and prints, from LIGGGHTS' "Loop time of T on P procs for S steps with N atoms":

    code,n_particles,steps,seconds,particle_steps_per_second,ranks
    liggghts,3000,2000,0.52,1.15e+07,2

`seconds` is LIGGGHTS' loop time (the time-stepping loop only: no start-up,
mesh import or final dump). Exits non-zero with a message on stderr when
LIGGGHTS fails, loses atoms, or prints no loop time.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_input  # noqa: E402

LOOP_RE = re.compile(r"Loop time of\s+([0-9.eE+-]+)\s+on\s+(\d+)\s+procs.*?for\s+(\d+)\s+steps"
                     r"\s+with\s+(\d+)\s+atoms")
HEADER = "code,n_particles,steps,seconds,particle_steps_per_second,ranks"


def fail(msg, output=None):
    if output:
        lines = output.splitlines()
        errs = [l for l in lines if "ERROR" in l]
        sys.stderr.write("---- last lines of LIGGGHTS output ----\n")
        sys.stderr.write("\n".join(lines[-30:]) + "\n")
        if errs:
            sys.stderr.write("---- ERROR lines ----\n" + "\n".join(errs[:10]) + "\n")
    sys.stderr.write(f"run.py: {msg}\n")
    sys.exit(1)


def read_dump(path):
    """The single-snapshot custom dump written by make_input --final-dump."""
    import numpy as np
    with open(path) as f:
        lines = f.readlines()
    step = int(lines[1])
    i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[i].split()[2:]
    arr = np.loadtxt(lines[i + 1:], ndmin=2)
    return step, {c: arr[:, k] for k, c in enumerate(cols)}


def write_h5(path, d, time, length, periodic):
    import numpy as np
    import h5py
    pos = np.column_stack([d["x"], d["y"], d["z"]])
    if periodic:
        pos[:, 0] = np.mod(pos[:, 0], length)
    with h5py.File(path, "w") as f:
        g = f.create_group("snapshots/000000")
        g["position"] = pos
        g["velocity"] = np.column_stack([d["vx"], d["vy"], d["vz"]])
        g["angular_velocity"] = np.column_stack([d["omegax"], d["omegay"], d["omegaz"]])
        g["radius"] = d["radius"]
        g["species"] = (d["type"] - 1).astype(np.int32)
        g["id"] = (d["id"] - 1).astype(np.int64)
        g.attrs["time"] = time


def check_state(d, info):
    """Containment and drum-drag numbers of the final state, on stderr."""
    import numpy as np
    sc = info["scene"]
    R, L = 0.5 * sc["diameter"], sc["length"]
    rho = np.hypot(d["y"], d["z"])
    out = rho + d["radius"] - R
    dens = np.asarray(sc["density"])[(d["type"] - 1).astype(int)]
    m = dens * 4.0 / 3.0 * np.pi * d["radius"] ** 3
    Lx = np.sum(m * (d["y"] * d["vz"] - d["z"] * d["vy"]))
    Ix = np.sum(m * rho ** 2)
    msg = [f"check: {len(rho)} particles; max(rho + r) - R = {out.max():+.3e} m "
           f"(max wall overlap; faceting error +-{info['mesh']['radial_error']:.2e} m)",
           f"check: mean v = ({d['vx'].mean():+.3e}, {d['vy'].mean():+.3e}, {d['vz'].mean():+.3e}) m/s, "
           f"mean omega_x = {d['omegax'].mean():+.3e} rad/s",
           f"check: L_x = {Lx:+.3e} kg m^2/s (sign of drum rotation: {'+' if info['omega'] >= 0 else '-'}), "
           f"centre of mass y = {np.sum(m * d['y']) / m.sum():+.3e} m, z = {np.sum(m * d['z']) / m.sum():+.3e} m",
           f"check: bed rotation L_x / (I_x Omega) = "
           f"{Lx / (Ix * info['omega']) if info['omega'] else float('nan'):.3f} (1 = solid-body rotation with the drum)"]
    ok = out.max() < 0.1 * info["rmin"]
    if sc["ends"] == "walls":
        xo = max((d["radius"] - d["x"]).max(), (d["x"] + d["radius"] - L).max())
        msg.append(f"check: max end-plate overlap = {xo:+.3e} m")
        ok = ok and xo < 0.1 * info["rmin"]
    msg.append("check: " + ("OK, all particles inside the drum" if ok else
                            "FAIL: particles outside the drum"))
    sys.stderr.write("\n".join(msg) + "\n")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("initial")
    make_input.add_common_args(ap)
    ap.add_argument("--np", type=int, default=2, help="MPI ranks (default 2)")
    ap.add_argument("--liggghts", default=None,
                    help="LIGGGHTS executable (default: liggghts on PATH, as Debian installs it)")
    ap.add_argument("--mpirun", default="mpirun", help="mpirun command (default mpirun, Open MPI)")
    ap.add_argument("--keep", metavar="DIR", default=None,
                    help="generate and run in DIR and keep it (default: a temporary directory)")
    ap.add_argument("--check", action="store_true",
                    help="dump the final state (after the timed loop) and check it on stderr")
    ap.add_argument("--final-h5", metavar="OUT.h5", default=None,
                    help="write the final state as a tumbler-layout HDF5 file")
    ap.add_argument("--check-timestep", action="store_true",
                    help="add fix check/timestep/gran (costs time)")
    ap.add_argument("--header", action="store_true", help="print the CSV header line first")
    ap.add_argument("--timeout", type=float, default=None, help="seconds before LIGGGHTS is killed")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run LIGGGHTS this many times and report the fastest loop (default 1)")
    a = ap.parse_args()

    exe = a.liggghts or shutil.which("liggghts") or shutil.which("lmp_auto")
    if not exe:
        fail("no LIGGGHTS executable: install Debian's package (scripts/setup --peers, or apt-get install liggghts) "
             "or pass --liggghts")
    mpirun = shutil.which(a.mpirun)
    if not mpirun:
        fail(f"{a.mpirun} not found: install openmpi-bin")

    workdir = a.keep or tempfile.mkdtemp(prefix="liggghts-tumbler-")
    done = ran = False
    try:
        want_dump = a.check or a.final_h5 is not None
        try:
            info = make_input.make(a.scene, a.initial, workdir, steps=a.steps, facets=a.facets,
                                   axial_segments=a.axial_segments, wall_motion=a.wall_motion,
                                   processors=a.processors, final_dump=want_dump,
                                   snapshot=a.snapshot, check_timestep=a.check_timestep,
                                   mesh_phase=a.mesh_phase, none_model=a.none_model,
                                   species_order=a.species_order)
        except (make_input.SceneError, OSError) as e:
            fail(f"make_input: {e}")
        cmd = [mpirun, "-np", str(a.np), "--oversubscribe", "--allow-run-as-root",
               exe, "-in", "in.tumbler"]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        load = os.getloadavg()[0]
        if load > 0.5:
            sys.stderr.write(f"run.py: note: load average {load:.2f} before the run; other "
                             f"processes on this machine may slow LIGGGHTS down\n")
        best = None
        ran = True
        for rep in range(max(1, a.repeat)):
            try:
                p = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True, timeout=a.timeout)
            except subprocess.TimeoutExpired as e:
                out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
                fail(f"LIGGGHTS did not finish within {a.timeout} s", out)
            out = p.stdout
            with open(os.path.join(workdir, "screen.txt"), "w") as f:
                f.write(out)
            if p.returncode != 0 or "ERROR" in out:
                fail(f"LIGGGHTS failed (exit {p.returncode}); command: {' '.join(cmd)} "
                     f"in {workdir}", out)
            loops = [m for m in LOOP_RE.finditer(out) if int(m.group(3)) == a.steps]
            if not loops:
                fail("no 'Loop time of ... for %d steps' line in LIGGGHTS output" % a.steps, out)
            m = loops[0]
            secs, procs, steps, natoms = (float(m.group(1)), int(m.group(2)), int(m.group(3)),
                                          int(m.group(4)))
            if natoms != info["n"]:
                fail(f"LIGGGHTS ended with {natoms} atoms, the input had {info['n']} "
                     f"(lost atoms)", out)
            if procs != a.np:
                fail(f"LIGGGHTS ran on {procs} procs, asked for {a.np}", out)
            if a.repeat > 1:
                sys.stderr.write(f"run.py: run {rep + 1}/{a.repeat}: loop time {secs:.4g} s\n")
            best = secs if best is None else min(best, secs)
        secs = best
        if "not located in any whitelist" in out:
            sys.stderr.write("run.py: note: LIGGGHTS runs this contact model unoptimised "
                             "(not in its whitelist)\n")
        ok = True
        if want_dump:
            step, d = read_dump(os.path.join(workdir, "final.dump"))
            if a.check:
                ok = check_state(d, info)
            if a.final_h5:
                write_h5(a.final_h5, d, step * info["scene"]["dt"], info["scene"]["length"],
                         info["scene"]["ends"] == "periodic")
        if a.header:
            print(HEADER)
        print(f"liggghts,{natoms},{steps},{secs:.6g},{natoms * steps / secs:.6g},{procs}")
        done = True
        if not ok:
            sys.exit(2)
    finally:
        if a.keep is None and (done or not ran):
            shutil.rmtree(workdir, ignore_errors=True)
        elif a.keep is None:
            sys.stderr.write(f"run.py: kept {workdir} for inspection\n")


if __name__ == "__main__":
    main()
