#!/usr/bin/python3
"""Strong and weak scaling across MPI ranks (slabs along the axis).

    perf/scaling.py [--steps 2000] [--settle 0.25] [--out perf/results]

Strong: bench_20k (about 19k particles) from a settled bed on 1 rank x 1
thread, 1 rank x 2 threads (OpenMP) and 2 ranks x 1 thread. Weak: the demo
tumbler per rank (L = 3 cm per rank: 1 rank L = 3 cm, 2 ranks L = 6 cm). Each
run uses --profile, so the communication share (halo exchange every step,
migration at rebuilds) comes from fenced stage timers. On this 2-core machine
the numbers show the cost of the MPI path, not large-scale behaviour.
Results: OUT/scaling.csv (appended) and OUT/scaling.md.

    perf/scaling.py --baseline OLD_BINARY [--rounds 3]

instead runs the strong 2-rank case with OLD_BINARY and build/tumbler
alternately (ROUNDS rounds, from the same settled bed) and writes the
communication share and the halo and migration stages of each to
OUT/scaling_ab.md: a before/after of a change to the MPI path.
"""
import argparse
import datetime
import os

from common import set_up, ROOT, TUMBLER, machine, restart_run, settle_bed


def settle(scene, out, seconds, extra):
    settle_bed(scene, out, seconds, dict(os.environ, OMP_NUM_THREADS="2", OMP_PROC_BIND="false"), extra, tag="scaling")


COMM_STAGES = ("halo", "rebuild::halo", "rebuild::migrate")


def measure(settled, ranks, threads, steps, work, binary=TUMBLER, stages=False):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false")
    r = restart_run(settled, steps, work, [f"--kokkos-threads={threads}"], ranks, env, profile=True, binary=binary)
    comm = sum(v for k, v in r["stages"].items() if k in COMM_STAGES)
    out = r["n"], r["seconds"], r["n"] * steps / r["seconds"], comm / max(sum(r["stages"].values()), 1e-12)
    return out + (r["stages"],) if stages else out


def before_after(a, strong):
    """The strong 2-rank case, OLD_BINARY and build/tumbler taking turns."""
    runs = {"before": [], "after": []}
    for k in range(a.rounds):
        for name, binary in (("before", a.baseline), ("after", TUMBLER)):
            n, secs, rate, comm, st = measure(strong, 2, 1, a.steps, os.path.join(a.work, "scaling-tmp"), binary, True)
            runs[name].append((rate, comm, st))
            print(f"[scaling] round {k + 1} {name}: {rate:.4g} particle-steps/s, comm {100 * comm:.1f} %, "
                  f"migrate {st.get('rebuild::migrate', 0):.3f} s, halo {st.get('halo', 0) + st.get('rebuild::halo', 0):.3f} s",
                  flush=True)
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    with open(os.path.join(a.out, "scaling_ab.md"), "w") as f:
        f.write(f"Measured {stamp} on {machine()}; bench_20k, 2 ranks x 1 thread, {a.steps} steps from the same settled "
                f"bed, {a.rounds} alternating rounds, fenced stage timers (median of the rounds).\n"
                f"before: {a.baseline}; after: build/tumbler.\n\n")
        f.write("| | particle-steps/s | communication share | rebuild::migrate (s) | halo + rebuild::halo (s) |\n")
        f.write("|---|---|---|---|---|\n")
        for name, rs in runs.items():
            med = lambda xs: sorted(xs)[len(xs) // 2]
            f.write(f"| {name} | {med([r[0] for r in rs]):.3g} | {100 * med([r[1] for r in rs]):.1f} % | "
                    f"{med([r[2].get('rebuild::migrate', 0) for r in rs]):.3f} | "
                    f"{med([r[2].get('halo', 0) + r[2].get('rebuild::halo', 0) for r in rs]):.3f} |\n")
    print(open(os.path.join(a.out, "scaling_ab.md")).read())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--settle", type=float, default=0.25)
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--baseline", help="another tumbler binary: a before/after of the 2-rank case instead")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    set_up(peers=False)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    strong = os.path.join(a.work, "bench_20k-settled")
    settle("inputs/bench_20k.toml", strong, a.settle, [])
    if a.baseline:
        before_after(a, strong)
        return
    for ranks, threads in ((1, 1), (1, 2), (2, 1)):
        n, secs, rate, comm = measure(strong, ranks, threads, a.steps, os.path.join(a.work, "scaling-tmp"))
        rows.append(("strong", "bench_20k", n, ranks, threads, secs, rate, comm))
        print(f"[scaling] strong {ranks}x{threads}: {rate:.4g} particle-steps/s, comm {100 * comm:.1f} %", flush=True)
    for ranks in (1, 2):
        settled = os.path.join(a.work, f"weak-{ranks}-settled")
        settle("inputs/demo.toml", settled, a.settle, ["--set", f"tumbler.length={0.03 * ranks}"])
        n, secs, rate, comm = measure(settled, ranks, 1, a.steps, os.path.join(a.work, "scaling-tmp"))
        rows.append(("weak", f"demo x {ranks}", n, ranks, 1, secs, rate, comm))
        print(f"[scaling] weak {ranks} ranks: {rate:.4g} particle-steps/s, comm {100 * comm:.1f} %", flush=True)
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    path = os.path.join(a.out, "scaling.csv")
    new = not os.path.exists(path)
    with open(path, "a") as f:
        if new:
            f.write("date,kind,scene,n_particles,ranks,threads_per_rank,seconds,particle_steps_per_second,comm_share\n")
        for r in rows:
            f.write(f"{stamp},{r[0]},{r[1]},{r[2]},{r[3]},{r[4]},{r[5]:.4f},{r[6]:.4g},{r[7]:.4f}\n")
    with open(os.path.join(a.out, "scaling.md"), "w") as f:
        f.write(f"Measured {stamp} on {machine()}; {a.steps} steps from settled beds, fenced stage timers.\n\n")
        f.write("| kind | scene | particles | ranks x threads | particle-steps/s | speed-up | communication share |\n")
        f.write("|---|---|---|---|---|---|---|\n")
        base = {"strong": rows[0][6], "weak": rows[3][6]}
        for r in rows:
            f.write(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} x {r[4]} | {r[6]:.3g} | {r[6] / base[r[0]]:.2f} | {100 * r[7]:.1f} % |\n")
    print(open(os.path.join(a.out, "scaling.md")).read())


if __name__ == "__main__":
    main()
