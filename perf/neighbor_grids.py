#!/usr/bin/python3
"""The neighbor search on one cell grid against one grid per species
(neighbor.search = single | multi), on settled beds of the paper's drum
(D = 18 cm) at d_l/d = 2.5 and 4: the cost of a rebuild per particle and
the step's rate per particle.

    perf/neighbor_grids.py [--rounds 3] [--steps 400 1200] [--out perf/results]

Each bed is the scene's particles poured for 0.6 s into the still drum
(perf/common.py settle_bed; rotation_start = 100 s); each run restarts
from it with the drum turning from the restart on, so the bed moves
(rebuilds every few tens of steps) but stays a packed bed. A run's first
list (a restart's, at twice the skin) is left out: every number is the
difference of a long and a short run (--steps). Variants alternate within
each round; the fastest round is kept. Rebuild cost: the fenced stages
rebuild::bin + rebuild::neighbor (--profile) per rebuild per particle.
"""
import argparse
import os

from common import ROOT, write_table, OMP_ENV, machine, restart_run, set_up, settle_bed

BEDS = [("fig4_d25", "inputs/fig4_d25.toml"), ("fig4_d40", "inputs/fig4_d40.toml")]
VARIANTS = ["single", "multi"]


def measure(bed, steps, variant, work):
    """(seconds in the step loop, rebuild seconds, rebuilds, particles) of `steps` steps."""
    r = restart_run(bed, steps, os.path.join(work, "ng-run"), profile=True,
                    extra=["--set", "tumbler.rotation_start=0", "--set", f"neighbor.search={variant}"])
    build = r["stages"].get("rebuild::bin", 0) + r["stages"].get("rebuild::neighbor", 0)
    return r["seconds"], build, r["rebuilds"], r["n"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, nargs=2, default=[400, 1200])
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    a = ap.parse_args()
    set_up()
    rows = []
    for name, scene in BEDS:
        bed = os.path.join(a.work, name + "-poured")
        settle_bed(os.path.join(ROOT, scene), bed, 0.6, OMP_ENV, extra=["--set", "tumbler.rotation_start=100"], tag="grids")
        best = {}
        for _ in range(a.rounds):
            for v in VARIANTS:
                short, long_ = (measure(bed, s, v, a.work) for s in a.steps)
                steps = a.steps[1] - a.steps[0]
                seconds, build, rebuilds, n = long_[0] - short[0], long_[1] - short[1], long_[2] - short[2], long_[3]
                row = dict(bed=name, variant=v, n=n, steps=steps, rebuilds=rebuilds,
                           step_rate=n * steps / seconds, rebuild_us_per_particle=1e6 * build / max(rebuilds, 1) / n)
                print(f"[grids] {name} {v}: {row['step_rate']:.3g} particle-steps/s, {rebuilds} rebuilds, "
                      f"{row['rebuild_us_per_particle']:.3g} us per particle per rebuild", flush=True)
                if v not in best or row["step_rate"] > best[v]["step_rate"]:
                    best[v] = row
        rows += [best[v] for v in VARIANTS]
    ref = {r["variant"]: r for r in rows if r["bed"] == "fig4_d25"}
    lines = [f"# Neighbor search: one grid against one per species ({machine()})", "",
             "Command: `perf/neighbor_grids.py " + f"--rounds {a.rounds} --steps {a.steps[0]} {a.steps[1]}`", "",
             "| bed | search | particles | rebuilds in the steps | particle-steps/s | rebuild (us per particle) |"
             " rate / d25's single | rebuild / d25's single |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['bed']} | {r['variant']} | {r['n']} | {r['rebuilds']} in {r['steps']} | {r['step_rate']:.3g} |"
                     f" {r['rebuild_us_per_particle']:.3g} | {r['step_rate'] / ref['single']['step_rate']:.2f} |"
                     f" {r['rebuild_us_per_particle'] / ref['single']['rebuild_us_per_particle']:.2f} |")
    write_table(a.out, "neighbor_grids.md", lines)


if __name__ == "__main__":
    main()
