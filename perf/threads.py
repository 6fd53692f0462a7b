#!/usr/bin/python3
"""OpenMP wait policy and placement on a quiet and on a shared machine.

    perf/threads.py [--bed CHECKPOINT ...] [--steps N ...] [--rounds R]

Each bed (a checkpoint: a settled inputs/ci.toml bed is made if none is
given) is continued for N steps under every policy below, on 1 and 2 threads,
first on the quiet machine and then beside one busy process that spins on one
core (what a build, an editor's indexer or a second run does to a laptop).
Policies: libgomp's own default (nothing set: it spins a while, then sleeps),
OMP_WAIT_POLICY=active (spins forever), =passive (sleeps at once), each with
OMP_PROC_BIND=spread/OMP_PLACES=threads, and passive without binding. Rounds
alternate the policies, so drift hits all alike; the table gives each median
rate as a ratio to the quiet 1-thread libgomp default of the same bed.
Writes perf/results/threads.{csv,md}. The machine must be otherwise idle.
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import ROOT, TUMBLER, machine, restart_run, settle_bed  # noqa: E402

POLICIES = {
    "libgomp default": dict(OMP_PROC_BIND="spread", OMP_PLACES="threads"),
    "active": dict(OMP_WAIT_POLICY="active", OMP_PROC_BIND="spread", OMP_PLACES="threads"),
    "passive": dict(OMP_WAIT_POLICY="passive", OMP_PROC_BIND="spread", OMP_PLACES="threads"),
    "passive, unbound (tumbler's default)": dict(OMP_WAIT_POLICY="passive", OMP_PROC_BIND="false"),
}
CLEAN = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_PROC_BIND", "OMP_PLACES", "OMP_NUM_THREADS")


def env_for(policy, threads):
    env = {k: v for k, v in os.environ.items() if k not in CLEAN}
    env.update(POLICIES[policy], OMP_NUM_THREADS=str(threads))
    return env


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bed", action="append", default=[], help="checkpoint to continue (repeatable)")
    ap.add_argument("--steps", type=int, action="append", default=[], help="steps per run, one per bed")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "tumbler-threads"))
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    beds = a.bed
    if not beds:
        settle_bed(os.path.join(ROOT, "inputs", "ci.toml"), os.path.join(a.work, "ci-settled"), 0.05, tag="threads")
        beds = [os.path.join(a.work, "ci-settled")]
    steps = a.steps + [2000] * (len(beds) - len(a.steps))
    rows = []
    for shared in (False, True):
        hog = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if shared else None
        try:
            for r in range(a.rounds):
                for bed, n in zip(beds, steps):
                    for threads in (1, 2):
                        for policy in POLICIES:
                            res = restart_run(bed, n, os.path.join(a.work, "out"), env=env_for(policy, threads))
                            rows.append(dict(bed=bed, particles=res["n"], machine="shared" if shared else "quiet",
                                             threads=threads, policy=policy, round=r, rate=res["rate"]))
                            print(f"[threads] {rows[-1]}", flush=True)
        finally:
            if hog:
                hog.kill()
    out = os.path.join(ROOT, "perf", "results")
    with open(os.path.join(out, "threads.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["# OpenMP wait policy and placement, quiet and shared machine", "",
             f"Machine: {machine()}. Command: `perf/threads.py " + " ".join(sys.argv[1:]) + "`. "
             "Shared: one other process spins on one core. Median particle-steps/s over "
             f"{a.rounds} alternating rounds, and its ratio to the quiet 1-thread libgomp default.", ""]
    for bed in beds:
        sel = [r for r in rows if r["bed"] == bed]
        med = lambda m, t, p: statistics.median(r["rate"] for r in sel  # noqa: E731
                                                if r["machine"] == m and r["threads"] == t and r["policy"] == p)
        base = med("quiet", 1, "libgomp default")
        lines += [f"## {os.path.basename(bed)} ({sel[0]['particles']} particles)", "",
                  "| policy | quiet, 1 thread | quiet, 2 threads | shared, 1 thread | shared, 2 threads |",
                  "|---|---|---|---|---|"]
        for p in POLICIES:
            cells = [f"{med(m, t, p):.3g} ({med(m, t, p) / base:.2f})" for m in ("quiet", "shared") for t in (1, 2)]
            lines.append(f"| {p} | " + " | ".join(cells) + " |")
        lines.append("")
    open(os.path.join(out, "threads.md"), "w").write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
