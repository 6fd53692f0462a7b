#!/usr/bin/python3
"""Run Debian's LAMMPS on a tumbler scene and print one CSV line.

    run.py SCENE.toml INITIAL.h5 [--steps N] [--np 2] [--snapshot last] [--keep DIR]

Generates the input with make_input.py, runs `mpirun -np NP lmp -in in.tumbler`
and prints, from LAMMPS' "Loop time of T on P procs for S steps with N atoms":

    code,n_particles,steps,seconds,particle_steps_per_second,ranks
    lammps,19322,2000,3.1,1.25e+07,2

`seconds` is the loop time (the time-stepping loop only). Exits non-zero with
a message when LAMMPS fails, loses atoms, or prints no loop time.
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

LOOP_RE = re.compile(r"Loop time of\s+([0-9.eE+-]+)\s+on\s+(\d+)\s+procs.*?for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms")


def fail(msg, output=""):
    if output:
        sys.stderr.write("---- last lines of LAMMPS output ----\n" + "\n".join(output.splitlines()[-30:]) + "\n")
    sys.exit(f"run.py: {msg}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("initial")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--snapshot", default="first")
    ap.add_argument("--keep", metavar="DIR", help="generate and run in DIR and keep it")
    ap.add_argument("--lmp", help="LAMMPS executable (default: lmp on PATH, as Debian installs it)")
    a = ap.parse_args()
    exe = a.lmp or shutil.which("lmp")
    if not exe:
        fail("no LAMMPS executable: install Debian's package (scripts/setup --peers, or apt-get install lammps)")
    work = a.keep or tempfile.mkdtemp(prefix="lammps-tumbler-")
    try:
        try:
            info = make_input.make(a.scene, a.initial, work, a.steps, a.snapshot)
        except (make_input.SceneError, OSError) as e:
            fail(f"make_input: {e}")
        cmd = ["mpirun", "-np", str(a.np), "--oversubscribe", "--allow-run-as-root", exe, "-in", "in.tumbler",
               "-log", "log.lammps"]
        p = subprocess.run(cmd, cwd=work, env=dict(os.environ, OMP_NUM_THREADS="1"), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0 or "ERROR" in p.stdout:
            fail(f"LAMMPS failed (exit {p.returncode}) in {work}", p.stdout)
        m = next((m for m in LOOP_RE.finditer(p.stdout) if int(m.group(3)) == a.steps), None)
        if not m:
            fail(f"no 'Loop time ... for {a.steps} steps' line", p.stdout)
        secs, procs, natoms = float(m.group(1)), int(m.group(2)), int(m.group(4))
        if natoms != info["n"]:
            fail(f"LAMMPS ended with {natoms} atoms, the input had {info['n']} (lost atoms)", p.stdout)
        print(f"lammps,{natoms},{a.steps},{secs:.6g},{natoms * a.steps / secs:.6g},{procs}")
    finally:
        if a.keep is None:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
