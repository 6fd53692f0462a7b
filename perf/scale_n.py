#!/usr/bin/python3
"""Cost and memory against the particle count, on settled beds made with
`tumbler extend`.

    perf/scale_n.py --case BED:K [--case BED:K ...] [--budget 6e7] [--work DIR]

Each case is a settled periodic bed (a checkpoint or run directory) and a
number of copies K (1: the bed itself): `tumbler extend BED --copies K` makes
the bed, on which the cost of a step is measured on 1 thread, on 2 threads
and on 2 MPI ranks of 1 thread (no output on the way), as a long run pays
it: the step loop's time for --warmup + S steps less its time for --warmup
steps, S about --budget / N (at least 200). The difference leaves out the
restart's first list, built at twice the skin and kept until the first
regular rebuild (the beds of inputs/bench_20k.toml rebuild about every 160
steps; a run of a million particles for 60 steps would spend them all on
it), and counts the regular rebuilds at their own rate. Memory, from a 1-thread run of 400 steps
(long enough for regular rebuilds after the restart's first list) with
perf/kernel_timer.cpp loaded: the peak resident set (GNU time), the peak of
the bytes in Kokkos allocations (at the restart) and the bytes live in the
last step (what a run holds between rebuilds), each per particle, against
the estimate `run` prints for a restart (`device memory about ... (X after
a restart)`, what `check` refuses by).
Writes perf/results/scale_n.{csv,md,png}. The machine must be otherwise idle.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import MPI, ROOT, TUMBLER, machine, run  # noqa: E402

TIMER = os.path.join(ROOT, "build", "libtumbler_kernel_timer.so")
UNITS = {"B": 1, "KB": 1e3, "MB": 1e6, "GB": 1e9, "TB": 1e12}


def continue_cmd(bed, out, steps):
    return [TUMBLER, "run", "--restart", bed, "--out", out, "--force", "--set", "time.duration=1e6",
            "--set", "output.series_every=1e6", "--set", "output.snapshot_every=0",
            "--set", "output.checkpoint_every=0", "--set", "output.checkpoint_wall_seconds=0",
            "--max-steps", str(steps)]


def env(threads, **extra):
    e = {k: v for k, v in os.environ.items() if not k.startswith("OMP_")}
    e.update(OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false", OMP_WAIT_POLICY="passive", **extra)
    return e


def stepping_of(text):
    """The step loop's seconds and the run's neighbor rebuilds so far."""
    seconds = float(re.search(r"stepping: ([0-9.]+) s, [0-9.e+]+ particle-steps/s", text).group(1))
    rebuilds = int(re.search(r"\((\d+) neighbor rebuilds\)", text).group(1))
    return seconds, rebuilds


def marginal_rate(cmd_of, warmup, steps, n, e):
    """Particle-steps/s of `steps` steps after `warmup` ones, and the rebuilds among them."""
    t0, r0 = stepping_of(run(cmd_of(warmup), e))
    t1, r1 = stepping_of(run(cmd_of(warmup + steps), e))
    return n * steps / (t1 - t0), r1 - r0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", action="append", required=True, help="BED:K")
    ap.add_argument("--budget", type=float, default=6e7, help="particle-steps timed per configuration")
    ap.add_argument("--warmup", type=int, default=200, help="steps left out at the start of each timed run")
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "tumbler-scale-n"))
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []
    for case in a.case:
        bed, k = case.rsplit(":", 1)
        k = int(k)
        made = os.path.join(a.work, f"{os.path.basename(os.path.normpath(bed))}-x{k}")
        if k > 1:
            if not os.path.isdir(made) or not any(f.startswith("checkpoint-") for f in os.listdir(made)):
                print(f"[scale_n] extend {bed} x{k}", flush=True)
                run([TUMBLER, "extend", bed, "--copies", str(k), "--out", made, "--force"])
            bed = made
        out = os.path.join(a.work, "out")
        # memory: peak RSS and Kokkos allocations, 400 steps on one thread
        p = subprocess.run(["/usr/bin/time", "-f", "maxrss_kb=%M"] + continue_cmd(bed, out, 400),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           env=env(1, KOKKOS_PROFILE_LIBRARY=TIMER))
        if p.returncode != 0:
            sys.exit(f"scale_n: {bed}: {p.stdout[-2000:]}")
        n = int(re.search(r"done: \d+ steps of (\d+) particles", p.stdout).group(1))
        rss = 1024 * float(re.search(r"maxrss_kb=(\d+)", p.stdout).group(1))
        kokkos = float(re.search(r"kokkos allocations: peak (\d+) bytes", p.stdout).group(1))
        steady = float(re.search(r"kokkos allocations: (\d+) bytes live in the last step", p.stdout).group(1))
        # a restart's estimate (these runs restart from the extended beds)
        est = re.search(r"device memory about [0-9.]+ \w+ \(([0-9.]+) (\w+) after a restart\)", p.stdout)
        estimate = float(est.group(1)) * UNITS[est.group(2)] if est else float("nan")
        steps = max(200, int(a.budget / n))
        row = dict(particles=n, steps=steps, rss_per_particle=rss / n, kokkos_per_particle=kokkos / n,
                   steady_per_particle=steady / n, estimate_per_particle=estimate / n)
        for label, prefix, e in (("1 thread", [], env(1)), ("2 threads", [], env(2)),
                                 ("2 ranks", MPI + ["-np", "2"], env(1))):
            row[label], row["rebuilds"] = marginal_rate(lambda s: prefix + continue_cmd(bed, out, s),
                                                        a.warmup, steps, n, e)
        rows.append(row)
        print(f"[scale_n] {row}", flush=True)
    rows.sort(key=lambda r: r["particles"])
    res = os.path.join(ROOT, "perf", "results")
    with open(os.path.join(res, "scale_n.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    configs = ("1 thread", "2 threads", "2 ranks")
    ref = min(rows, key=lambda r: abs(r["particles"] - 1e4) if r["particles"] >= 1e4 else 1e99)
    lines = ["# Cost and memory against N", "",
             f"Machine: {machine()}. Command: `perf/scale_n.py " + " ".join(sys.argv[1:]) + "`. "
             "Beds made with `tumbler extend`; particle-steps/s of the step loop over `steps` steps after "
             f"the first {a.warmup} (the difference of two runs: the restart's first list left out; `rebuilds`: "
             "the regular neighbor rebuilds among those steps, 2-rank run); cost per particle-step "
             f"relative to the {ref['particles']}-particle bed in brackets (goal: within 1.5x up to 1e6). Memory per "
             "particle: peak resident set of a 1-thread run, peak of the Kokkos allocations (at the restart, "
             "whose first list reaches twice the skin), the Kokkos allocations live in the run's last step "
             "(between rebuilds), and the estimate `check` uses (goal: at most 1 KB).", "",
             "| particles | steps | rebuilds | " + " | ".join(configs) +
             " | RSS B/particle | Kokkos peak B/particle | Kokkos in a step B/particle | estimate B/particle |",
             "|---|---|---|" + "---|" * (len(configs) + 4)]
    for r in rows:
        cells = [f"{r[c]:.3g} ({ref[c] / r[c]:.2f})" for c in configs]
        lines.append(f"| {r['particles']} | {r['steps']} | {r['rebuilds']} | " + " | ".join(cells) +
                     f" | {r['rss_per_particle']:.0f} | {r['kokkos_per_particle']:.0f} | {r['steady_per_particle']:.0f}"
                     f" | {r['estimate_per_particle']:.0f} |")
    open(os.path.join(res, "scale_n.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ns = [r["particles"] for r in rows]
    for c in configs:
        ax[0].plot(ns, [r[c] for r in rows], "o-", label=c)
    ax[0].set_xscale("log")
    ax[0].set_xlabel("particles")
    ax[0].set_ylabel("particle-steps/s")
    ax[0].legend()
    for key, label in (("rss_per_particle", "peak RSS"), ("kokkos_per_particle", "Kokkos peak (restart)"),
                       ("steady_per_particle", "Kokkos, in a step"), ("estimate_per_particle", "check's estimate")):
        ax[1].plot(ns, [r[key] for r in rows], "o-", label=label)
    ax[1].axhline(1000, color="k", ls=":", lw=1, label="1 KB goal")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("particles")
    ax[1].set_ylabel("bytes per particle")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(res, "scale_n.png"), dpi=110)


if __name__ == "__main__":
    main()
