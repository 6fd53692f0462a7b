#!/usr/bin/python3
"""A/B of tumbler variants on one settled bed, runs alternating (A B A B ...)
so that the machine's slow and fast periods hit every variant alike.

    perf/ab.py [--scene inputs/bench_20k.toml | --bed DIR] [--steps 1000] [--rounds 5]
               VARIANT VARIANT ...

(--bed: a settled bed of one's own, e.g. one made by `tumbler extend`,
instead of the scene settled for --settle s.)

A variant is NAME=[BINARY][:KEY=VALUE,KEY=VALUE...], e.g.
    once=:neighbor.evaluate_pairs=once  both=:neighbor.evaluate_pairs=both
    native=build/tumbler  generic=build-generic/tumbler
(an empty BINARY is build/tumbler). Prints each run's particle-steps/s and,
per variant, the best and the mean; the first variant is the baseline.
With --stage NAME (a stage of tumbler's --profile table, e.g.
rebuild::neighbor) the runs are fenced and that stage's seconds are
reported too (fastest and mean, and against the baseline).
"""
import argparse
import os
import statistics

from common import set_up, OMP_ENV, ROOT, TUMBLER, machine, restart_run, settled_bed_for


def parse(spec):
    name, _, rest = spec.partition("=")
    binary, _, sets = rest.partition(":")
    extra = [a for kv in sets.split(",") if kv for a in ("--set", kv)]
    return name, (os.path.join(ROOT, binary) if binary and not os.path.isabs(binary) else binary or TUMBLER), extra


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("variants", nargs="+", metavar="NAME=[BINARY][:KEY=VALUE,...]")
    ap.add_argument("--scene", default=os.path.join(ROOT, "inputs", "bench_20k.toml"))
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--settle", type=float, default=0.25)
    ap.add_argument("--bed", help="run from this checkpoint or run directory instead of settling --scene")
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--stage", help="also report this fenced stage's seconds (runs with --profile)")
    a = ap.parse_args()
    set_up(peers=False)
    env = OMP_ENV
    if a.bed:
        name, settled = os.path.basename(os.path.normpath(a.bed)), a.bed
    else:
        name, settled = settled_bed_for(a.scene, a.work, a.settle, tag="ab")
    variants = [parse(v) for v in a.variants]
    rates = {v[0]: [] for v in variants}
    stage = {v[0]: [] for v in variants}
    for _ in range(a.rounds):
        for vname, binary, extra in variants:
            r = restart_run(settled, a.steps, os.path.join(a.work, name + "-ab"), extra, env=env, binary=binary,
                            profile=bool(a.stage))
            rates[vname].append(r["rate"])
            if a.stage:
                stage[vname].append(r["stages"].get(a.stage, float("nan")))
            print(f"[ab] {vname}: {r['rate']:.4g} particle-steps/s"
                  + (f", {a.stage} {stage[vname][-1]:.4g} s" if a.stage else ""), flush=True)
    base = variants[0][0]
    origin = f"the bed {a.bed}" if a.bed else f"a bed settled {a.settle} s"
    print(f"\n{machine()}; {name}, {a.steps} steps from {origin}, {a.rounds} alternating rounds")
    for vname, _, _ in variants:
        best, mean = max(rates[vname]), statistics.mean(rates[vname])
        print(f"{vname:>12}: best {best:.4g}, mean {mean:.4g} particle-steps/s"
              f" ({best / max(rates[base]):.3f}x / {mean / statistics.mean(rates[base]):.3f}x {base})")
    if a.stage:
        for vname, _, _ in variants:
            fast, mean = min(stage[vname]), statistics.mean(stage[vname])
            print(f"{vname:>12}: {a.stage} fastest {fast:.4g} s, mean {mean:.4g} s"
                  f" ({min(stage[base]) / fast:.3f}x / {statistics.mean(stage[base]) / mean:.3f}x {base}, as speed)")


if __name__ == "__main__":
    main()
