#!/usr/bin/python3
"""The Verlet skin against the step's cost in a flowing bed: rebuilds
against pairs. Runs alternate between skins (rounds), each from the same
flowing state, and report per skin the rebuild interval, the neighbors per
particle and the particle-steps/s (the fastest round).

    perf/skin.py BED [--skins 0.00025 0.0005 0.00075 0.001 0.0015] [--steps 1000] [--rounds 2]

BED: a run directory of a flowing state, e.g. inputs/fig4_d10.toml run for
1 s (the one-size control of the paper's drum, D = 18 cm):
    build/tumbler run inputs/fig4_d10.toml --out runs/perf/fig4_d10-flowing --set time.duration=1.0
Writes perf/results/skin.md (--out DIR elsewhere).
"""
import argparse
import os

from common import ROOT, write_table, machine, restart_run, set_up


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bed")
    ap.add_argument("--skins", type=float, nargs="+", default=[0.00025, 0.0005, 0.00075, 0.001, 0.0015])
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    a = ap.parse_args()
    set_up()
    out = os.path.join(a.work, "skin-run")
    best = {}
    for _ in range(a.rounds):
        for skin in a.skins:
            extra = ["--set", f"neighbor.skin={skin}"]
            first = restart_run(a.bed, 1, out, extra=extra)["rebuilds"]  # the restart's own build counted
            r = restart_run(a.bed, a.steps, out, extra=extra)
            rebuilds = r["rebuilds"] - first
            row = dict(skin=skin, rate=r["rate"], neighbors=r["neighbors"], rebuilds=rebuilds, n=r["n"])
            print(f"[skin] {skin * 1e3:.2f} mm: {r['rate']:.3g} particle-steps/s, {r['neighbors']:.1f} neighbors, "
                  f"{rebuilds} rebuilds in {a.steps} steps", flush=True)
            if skin not in best or row["rate"] > best[skin]["rate"]:
                best[skin] = row
    top = max(best.values(), key=lambda r: r["rate"])
    lines = [f"# The Verlet skin in a flowing bed ({machine()})", "",
             f"Command: `perf/skin.py {os.path.relpath(a.bed, ROOT)} --steps {a.steps} --rounds {a.rounds}`"
             f" ({top['n']} particles; the fastest of {a.rounds} alternating rounds)", "",
             "| skin (mm) | steps per rebuild | neighbors per particle | particle-steps/s | against the fastest |",
             "|---|---|---|---|---|"]
    for skin in a.skins:
        r = best[skin]
        interval = a.steps / r["rebuilds"] if r["rebuilds"] else float("inf")
        lines.append(f"| {skin * 1e3:.2f} | {interval:.1f} | {r['neighbors']:.1f} | {r['rate']:.3g} | {r['rate'] / top['rate']:.2f} |")
    write_table(a.out, "skin.md", lines)


if __name__ == "__main__":
    main()
