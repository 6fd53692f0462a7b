"""Shared by the perf/ scripts: run a command, the machine's name, and one
measured tumbler run restarted from a settled bed (parsed from its output)."""
import os
import platform
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUMBLER = os.path.join(ROOT, "build", "tumbler")
MPI = ["mpirun", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])


def run(cmd, env=None):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"perf: {' '.join(cmd)} failed:\n{p.stdout[-3000:]}")
    return p.stdout


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def machine():
    return f"{os.cpu_count()} cores, {cpu_model()}"


def set_up(peers=False):
    """What the benchmarks run, set up as the README's commands do it
    (scripts/setup, scripts/build: each skipped when done); with peers also
    the codes they compare against (Debian's liggghts)."""
    for cmd in (["bash", os.path.join(ROOT, "scripts", "setup")] + (["--peers"] if peers else []),
                ["bash", os.path.join(ROOT, "scripts", "build")]):
        if subprocess.run(cmd).returncode != 0:
            sys.exit(f"perf: set-up failed: {' '.join(cmd)}")


# OpenMP placement for every timed run (one thread per core, spread), unless
# the caller's environment sets its own
OMP_ENV = dict(dict(OMP_PROC_BIND="spread", OMP_PLACES="threads"), **os.environ)


def settled_bed_for(scene, work, seconds, tag):
    """The scene's name and its settled bed WORK/NAME-settled (settled now if missing)."""
    name = os.path.splitext(os.path.basename(scene))[0]
    settled = os.path.join(work, name + "-settled")
    settle_bed(scene, settled, seconds, OMP_ENV, tag=tag)
    return name, settled


def settle_bed(scene, out, seconds, env=None, extra=(), tag="perf"):
    """Insert the scene's particles and run `seconds` (drum turning), unless
    `out` already holds such a bed: the start of every timed restart_run."""
    if os.path.exists(os.path.join(out, "tumbler.h5")):
        return
    print(f"[{tag}] settling {scene} for {seconds} s {' '.join(extra)}".rstrip(), flush=True)
    run([TUMBLER, "run", scene, "--out", out, "--force", "--set", f"time.duration={seconds}",
         "--set", f"output.snapshot_every={seconds}", "--set", f"output.series_every={seconds}"] + list(extra), env)


def restart_run(settled, steps, out, extra=(), ranks=1, env=None, profile=False, binary=TUMBLER):
    """Run `steps` steps from the settled bed's newest checkpoint (with
    `binary`), no output on the way; returns dict(n, seconds (inside the step loop), rate, neighbors,
    rebuilds (cumulative count printed at the end), stages {name: s})."""
    cmd = ([] if ranks == 1 else MPI + ["-np", str(ranks)]) + [
        binary, "run", "--restart", settled, "--out", out, "--force", "--set", "time.duration=1e6",
        "--set", "output.series_every=1e6", "--set", "output.snapshot_every=0",
        "--set", "output.checkpoint_wall_seconds=0", "--max-steps", str(steps)] + list(extra)
    if profile:
        cmd.append("--profile")
    text = run(cmd, env)
    m = re.search(r"stepping: ([0-9.]+) s, ([0-9.e+]+) particle-steps/s, ([0-9.]+) neighbors", text)
    done = re.search(r"done: \d+ steps of (\d+) particles.*\((\d+) neighbor rebuilds\)", text)
    stages = dict((k, float(v)) for k, v in re.findall(r"^  (\S+)\s+([0-9.]+)\s+[0-9.]+ %", text, re.M))
    return dict(n=int(done.group(1)), seconds=float(m.group(1)), rate=float(m.group(2)),
                neighbors=float(m.group(3)), rebuilds=int(done.group(2)), stages=stages)


def write_table(out_dir, name, lines):
    """Print the table's lines and write them to OUT_DIR/NAME (a script's newest *.md)."""
    text = "\n".join(lines) + "\n"
    print(text)
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name), "w") as f:
        f.write(text)
