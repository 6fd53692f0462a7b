#!/usr/bin/python3
"""tumbler vs LIGGGHTS 3.8 and LAMMPS, side by side, on settled tumbler beds.

    perf/bench.py [--scenes inputs/demo.toml inputs/bench_20k.toml] [--steps 2000] [--set KEY=VALUE ...]
                  [--settle 0.25] [--repeat 3] [--np 2] [--out perf/results]

For each scene: tumbler inserts the particles and settles them under gravity
with the drum turning (--settle seconds); from that state (positions,
velocities, spins) both codes run the same number of steps with the same
contact model, wall, time step and skin: tumbler on all cores (OpenMP;
OMP_NUM_THREADS=1 with --np 1 compares one core each),
LIGGGHTS on --np MPI ranks (perf/liggghts/run.py, meshed rotating wall),
Debian's LAMMPS on --np ranks (perf/lammps/run.py: pair_style granular hooke
+ linear_history, fix wall/gran/region on a turning cylinder region; Hooke
scenes only, so a scene with law = "hertz" or a rolling model runs tumbler
against LIGGGHTS alone). The peers read the scene file, so --set refuses
material keys: put the contact model in the scene file.
The codes take turns (tumbler, LIGGGHTS, LAMMPS, tumbler, ... --repeat rounds),
so that the shared machine's slow and fast periods hit both alike; the
fastest run of each is kept, and the ratio within each round is reported
too (its median and range). A tumbler run with --profile gives the
per-kernel split. Results go to OUT/bench.csv (appended, one row per code
and scene) and OUT/bench.md.
Timings are loop times: tumbler's time inside the step loop, LIGGGHTS'
"Loop time".
"""
import argparse
import csv
import datetime
import os
import statistics
import tomllib

from common import set_up, OMP_ENV, ROOT, machine, restart_run, run, settled_bed_for


def tumbler_run(scene, settled_dir, steps, out, profile, sets=()):
    extra = [a for kv in sets for a in ("--set", kv)]
    r = restart_run(settled_dir, steps, out, extra, env=OMP_ENV, profile=profile)
    return r["n"], r["seconds"], r["rate"], r["neighbors"], r["stages"]


def peer_run(code, scene, settled, steps, ranks):
    """One run of a peer (perf/CODE/run.py) from the settled bed: its CSV fields."""
    out = run(["/usr/bin/python3", os.path.join(ROOT, "perf", code, "run.py"), scene,
               os.path.join(settled, "tumbler.h5"), "--snapshot", "last", "--steps", str(steps), "--np", str(ranks)])
    return [l for l in out.splitlines() if l.startswith(code + ",")][-1].split(",")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", nargs="+", default=["inputs/demo.toml", "inputs/bench_20k.toml"])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--settle", type=float, default=0.25)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="scene override for the tumbler runs (e.g. neighbor.evaluate_pairs=once); repeatable")
    a = ap.parse_args()
    for kv in a.set:  # the peers read the scene file: a physics change given only to tumbler would be unfair
        if kv.startswith("material."):
            ap.error(f"--set {kv}: the peers do not see --set; put the contact model in a scene file "
                     f"(e.g. inputs/drum_hertz_cdt.toml for Hertz with cdt rolling) and pass it with --scenes")
    set_up(peers=True)
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    host = machine()
    rows, groups = [], []  # groups: per scene (tumbler row, LIGGGHTS row, LAMMPS row or None)
    for scene in a.scenes:
        with open(scene, "rb") as f:
            mat = tomllib.load(f).get("material", {})
        # perf/lammps maps Hooke only (hertz/material and rolling sds are not mapped yet)
        with_lammps = mat.get("law", "hooke") == "hooke" and mat.get("rolling", "none") == "none"
        if not with_lammps:
            print(f"[bench] {scene}: law {mat.get('law')!r}, rolling {mat.get('rolling', 'none')!r}: "
                  "tumbler against LIGGGHTS only (perf/lammps maps Hooke only)", flush=True)
        name, settled = settled_bed_for(scene, a.work, a.settle, tag="bench")
        best, best_lg, best_lm, round_ratios, round_ratios_lm = None, None, None, [], []
        for k in range(a.repeat):
            r = tumbler_run(scene, settled, a.steps, os.path.join(a.work, name + "-t"), False, a.set)
            best = r if best is None or r[1] < best[1] else best
            line = peer_run("liggghts", scene, settled, a.steps, a.np)
            best_lg = line if best_lg is None or float(line[4]) > float(best_lg[4]) else best_lg
            round_ratios.append(r[2] / float(line[4]))
            lm_text = ""
            if with_lammps:
                lm_line = peer_run("lammps", scene, settled, a.steps, a.np)
                best_lm = lm_line if best_lm is None or float(lm_line[4]) > float(best_lm[4]) else best_lm
                round_ratios_lm.append(r[2] / float(lm_line[4]))
                lm_text = f", LAMMPS {float(lm_line[4]):.4g} ({round_ratios_lm[-1]:.2f}x)"
            print(f"[bench] {name} round {k + 1}/{a.repeat}: tumbler {r[2]:.4g}, LIGGGHTS {float(line[4]):.4g} "
                  f"({round_ratios[-1]:.2f}x){lm_text} particle-steps/s", flush=True)
        n, secs, rate, nbrs, _ = best
        _, _, _, _, stages = tumbler_run(scene, settled, a.steps, os.path.join(a.work, name + "-p"), True, a.set)
        total = sum(stages.values()) or 1.0
        split = " ".join(f"{k}={100 * v / total:.0f}%" for k, v in sorted(stages.items(), key=lambda kv: -kv[1]))
        rounds = (f"round ratios median {statistics.median(round_ratios):.2f}x, "
                  f"range {min(round_ratios):.2f}-{max(round_ratios):.2f}x")
        rounds_lm = (f"round ratios median {statistics.median(round_ratios_lm):.2f}x, "
                     f"range {min(round_ratios_lm):.2f}-{max(round_ratios_lm):.2f}x") if with_lammps else ""
        rows.append(dict(date=stamp, machine=host, scene=name, code="tumbler", backend="OpenMP",
                         workers=os.cpu_count(), n_particles=n, steps=a.steps, seconds=f"{secs:.4f}",
                         particle_steps_per_second=f"{rate:.4g}",
                         note=f"{nbrs:.1f} neighbors/particle; {split}; {rounds}" + "".join(f"; {kv}" for kv in a.set)))
        rows.append(dict(date=stamp, machine=host, scene=name, code="liggghts-3.8", backend="MPI",
                         workers=a.np, n_particles=int(best_lg[1]), steps=int(best_lg[2]), seconds=best_lg[3],
                         particle_steps_per_second=best_lg[4], note="meshed rotating wall (surface_ang_vel)"))
        if with_lammps:
            rows.append(dict(date=stamp, machine=host, scene=name, code="lammps", backend="MPI",
                             workers=a.np, n_particles=int(best_lm[1]), steps=int(best_lm[2]), seconds=best_lm[3],
                             particle_steps_per_second=best_lm[4],
                             note=f"granular hooke + linear_history, wall/gran/region; tumbler against it: {rounds_lm}"))
        groups.append((rows[-3], rows[-2], rows[-1]) if with_lammps else (rows[-2], rows[-1], None))
        lm_text = (f", LAMMPS {float(best_lm[4]):.4g}" if with_lammps else "")
        print(f"[bench] {name}: tumbler {rate:.4g}, LIGGGHTS {float(best_lg[4]):.4g}{lm_text} "
              f"particle-steps/s (best of {a.repeat}); against LIGGGHTS {rounds}"
              + (f"; against LAMMPS {rounds_lm}" if with_lammps else ""), flush=True)
    path = os.path.join(a.out, "bench.csv")
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        if new:
            w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "bench.md"), "w") as f:
        f.write(f"Measured {stamp} on {host}; {a.steps} steps from a bed settled {a.settle} s; "
                f"{a.repeat} alternating rounds, fastest of each code.\n\n")
        threads = os.environ["OMP_NUM_THREADS"] + " threads" if "OMP_NUM_THREADS" in os.environ else "all cores"
        f.write("| scene | particles | tumbler (OpenMP, %s) | LIGGGHTS 3.8 (%d ranks) | ratio of fastest | "
                "ratio per round | LAMMPS (%d ranks) | ratio of fastest | ratio per round |\n"
                "|---|---|---|---|---|---|---|---|---|\n" % (threads, a.np, a.np))
        for t, l, m in groups:
            rate_t = float(t["particle_steps_per_second"])
            per_round = t["note"].split("round ratios ")[1].split(";")[0]
            lammps = (f"{float(m['particle_steps_per_second']):.3g} | "
                      f"{rate_t / float(m['particle_steps_per_second']):.2f}x | {m['note'].split('round ratios ')[1]}"
                      if m else "not run (Hooke only) | | ")
            f.write(f"| {t['scene']} | {t['n_particles']} | {rate_t:.3g} | "
                    f"{float(l['particle_steps_per_second']):.3g} | "
                    f"{rate_t / float(l['particle_steps_per_second']):.2f}x | {per_round} | {lammps} |\n")
        f.write("\nKernel split (tumbler, fenced): " + "; ".join(f"{g[0]['scene']}: {g[0]['note']}" for g in groups) + "\n")
    print(open(os.path.join(a.out, "bench.md")).read())


if __name__ == "__main__":
    main()
