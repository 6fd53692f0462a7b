#!/usr/bin/python3
"""Speed against accuracy: the time step and the precision of a tumbler run.

    perf/accuracy.py [--scene inputs/demo.toml] [--dts 2.5e-6 5e-6 1e-5 2e-5 4e-5 8e-5]
                     [--precisions double float] [--duration 1.4] [--window 0.8] [--seeds 2 3]
                     [--law hooke|hertz] [--out perf/results]

Each (dt, precision) pair runs the scene from insertion to --duration
seconds; the flowing-state observables are averaged over t >= --window:
the drive torque on the drum, the dynamic angle of repose, the surface speed
and the kinetic energy, with the largest overlap over the whole run. The
reference is the smallest dt in double precision. Runs at the default dt
with other seeds (--seeds) give the statistical spread of the averages (the
flow is chaotic, so differences below that spread are noise, not error).
The cost of a run is its wall-clock stepping time per simulated second on
this machine. A run that goes wrong is stopped by tumbler's guards and shown
as failed. Output: OUT/accuracy.csv, OUT/accuracy.md and OUT/accuracy.png
(error against cost, and the largest overlap against dt/t_c). --law runs
every case with that contact law (material.law) and names the outputs
accuracy-LAW.* (a Hertz scene refuses dt above 0.2 of the Rayleigh time).
"""
import argparse
import csv
import datetime
import os
import re
import subprocess

import h5py
import numpy as np

from common import OMP_ENV, ROOT, TUMBLER, machine

OBSERVABLES = [("wall_torque", "drive torque"), ("repose_angle_deg", "repose angle"),
               ("surface_speed", "surface speed"), ("kinetic_energy", "kinetic energy")]


def one_run(scene, dt, precision, seed, duration, window, work, law=None):
    out = os.path.join(work, f"dt{dt:g}-{precision}-seed{seed}" + (f"-{law}" if law else ""))
    cmd = [TUMBLER, "run", scene, "--out", out, "--force", "--set", f"time.dt={dt}", "--set", f"precision={precision}",
           "--set", f"seed={seed}", "--set", f"time.duration={duration}", "--set", "output.series_every=0.01",
           "--set", "output.snapshot_every=0", "--set", "output.checkpoint_every=0",
           "--set", "output.checkpoint_wall_seconds=0"] + (["--set", f"material.law={law}"] if law else [])
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=OMP_ENV)
    row = dict(dt=dt, precision=precision, seed=seed, status="ok" if p.returncode == 0 else "failed")
    m = re.search(r"stepping: ([0-9.]+) s", p.stdout)
    row["wall_per_sim_s"] = float(m.group(1)) / duration if m else float("nan")
    tc = re.search(r"t_c,min / ([0-9.]+)", p.stdout)
    row["steps_per_tc"] = float(tc.group(1)) if tc else float("nan")
    if p.returncode != 0:
        row["reason"] = (re.findall(r"tumbler: .*", p.stdout) or [p.stdout.strip().splitlines()[-1]])[-1][:160]
    path = os.path.join(out, "tumbler.h5")
    if os.path.exists(path):
        with h5py.File(path, "r") as f:
            s = f["series"]
            t = s["time"][:]
            sel = t >= window
            for key, _ in OBSERVABLES:
                row[key] = float(np.mean(s[key][:][sel])) if sel.any() else float("nan")
            row["max_overlap"] = float(np.max(s["max_overlap"][:])) if len(t) else float("nan")
    return row


def plot(rows, ref, spread_rel, dts, precisions, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    ax = axes[0]
    markers = {"double": "o-", "float": "s--"}
    colors = {"wall_torque": "C0", "kinetic_energy": "C3"}
    for key, label in [("wall_torque", "drive torque"), ("kinetic_energy", "kinetic energy")]:
        for precision in precisions:
            pts = [r for r in rows if r["precision"] == precision and int(r["seed"]) == 1 and r["status"] == "ok"
                   and not (r["dt"] == ref["dt"] and r["precision"] == ref["precision"])]
            ax.loglog([r["wall_per_sim_s"] for r in pts], [max(r[key + "_err"], 1e-4) for r in pts],
                      markers[precision], color=colors[key], label=f"{label}, {precision}")
            for r in pts:
                ax.annotate(f"{r['dt']:g}", (r["wall_per_sim_s"], max(r[key + "_err"], 1e-4)), fontsize=6,
                            xytext=(3, 3), textcoords="offset points")
        ax.axhline(spread_rel[key], ls=":", color=colors[key], lw=1)
    ax.text(0.02, 0.03, "dotted: seed-to-seed spread of the same means", transform=ax.transAxes, fontsize=7)
    ax.set_xlabel("wall-clock s per simulated s (this machine)")
    ax.set_ylabel(f"relative error vs dt = {dts[0]:g} s, {precisions[0]}")
    ax.set_title("speed against accuracy (labels: dt in s)")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[1]
    for precision in precisions:
        pts = [r for r in rows if r["precision"] == precision and int(r["seed"]) == 1]
        ok = [r for r in pts if r["status"] == "ok"]
        ax.loglog([r["steps_per_tc"] for r in ok], [r["max_overlap"] for r in ok], markers[precision],
                  label=f"{precision}: largest overlap of the run")
        for r in pts:
            m = re.search(r"overlap ([0-9.]+) of the smaller radius", r.get("reason") or "")
            if r["status"] != "ok" and m:
                ax.loglog([r["steps_per_tc"]], [float(m.group(1))], "x", ms=10, mew=2,
                          color="C0" if precision == precisions[0] else "C1", label=f"{precision}: stopped by the guard")
    ax.axhline(0.2, ls=":", color="gray")
    ax.text(ax.get_xlim()[0] * 1.05, 0.21, "guards.max_overlap_fraction", fontsize=7, color="gray")
    ax.set_xlabel("time steps per smallest contact time t_c")
    ax.set_ylabel("overlap / smaller radius")
    ax.set_title("stability: where the time step fails")
    ax.legend(fontsize=7, loc="center right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def read_csv(path):
    rows = []
    for r in csv.DictReader(open(path)):
        for k, v in r.items():
            if k not in ("precision", "status", "reason"):
                r[k] = float(v) if v not in ("", None) else float("nan")
        rows.append(r)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(ROOT, "inputs", "demo.toml"))
    ap.add_argument("--dts", type=float, nargs="+", default=[2.5e-6, 5e-6, 1e-5, 2e-5, 4e-5, 8e-5])
    ap.add_argument("--precisions", nargs="+", default=["double", "float"])
    ap.add_argument("--duration", type=float, default=1.4)
    ap.add_argument("--window", type=float, default=0.8)
    ap.add_argument("--seeds", type=int, nargs="*", default=[2, 3])
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf", "accuracy"))
    ap.add_argument("--replot", action="store_true", help="redraw OUT/accuracy.png from OUT/accuracy.csv")
    ap.add_argument("--law", choices=["hooke", "hertz"], help="contact law of every run (default: the scene's)")
    a = ap.parse_args()
    base = "accuracy" + (f"-{a.law}" if a.law else "")
    os.makedirs(a.out, exist_ok=True)
    if a.replot:
        rows = read_csv(os.path.join(a.out, base + ".csv"))
        dts = sorted({r["dt"] for r in rows})
        ref = next(r for r in rows if r["dt"] == dts[0] and r["precision"] == a.precisions[0] and r["seed"] == 1)
        dt_seed = min(dts, key=lambda d: abs(d - 5e-6))
        same = [r for r in rows if r["dt"] == dt_seed and r["precision"] == a.precisions[0] and r["status"] == "ok"]
        spread_rel = {k: float(np.std([r[k] for r in same], ddof=1)) / (1 if k == "repose_angle_deg" else abs(ref[k]))
                      for k, _ in OBSERVABLES}
        plot(rows, ref, spread_rel, dts, a.precisions, os.path.join(a.out, base + ".png"))
        return
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    dts = sorted(a.dts)
    dt_seed = min(dts, key=lambda d: abs(d - 5e-6))
    rows = []
    for precision in a.precisions:
        for dt in dts:
            rows.append(one_run(a.scene, dt, precision, 1, a.duration, a.window, a.work, a.law))
            print(f"[accuracy] dt {dt:g} {precision}: {rows[-1]['status']}, "
                  f"{rows[-1]['wall_per_sim_s']:.3g} s per simulated s", flush=True)
    for seed in a.seeds:
        rows.append(one_run(a.scene, dt_seed, a.precisions[0], seed, a.duration, a.window, a.work, a.law))
        print(f"[accuracy] dt {dt_seed:g} seed {seed}: {rows[-1]['status']}", flush=True)

    ref = next(r for r in rows if r["dt"] == dts[0] and r["precision"] == a.precisions[0] and r["seed"] == 1)
    spread = {}
    same_dt = [r for r in rows if r["dt"] == dt_seed and r["precision"] == a.precisions[0] and r["status"] == "ok"]
    for key, _ in OBSERVABLES:
        vals = np.array([r[key] for r in same_dt])
        spread[key] = float(np.std(vals, ddof=1)) if len(vals) > 1 else float("nan")
    for r in rows:
        for key, _ in OBSERVABLES:
            r[key + "_err"] = abs(r.get(key, np.nan) - ref[key]) / (1 if key == "repose_angle_deg" else abs(ref[key]))

    fields = ["dt", "steps_per_tc", "precision", "seed", "status", "wall_per_sim_s", "max_overlap"] + \
             [k for k, _ in OBSERVABLES] + [k + "_err" for k, _ in OBSERVABLES] + ["reason"]
    with open(os.path.join(a.out, base + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)

    def rel(key):
        return spread[key] / (1 if key == "repose_angle_deg" else abs(ref[key]))

    spread_rel = {key: rel(key) for key, _ in OBSERVABLES}

    with open(os.path.join(a.out, base + ".md"), "w") as f:
        f.write(f"Measured {stamp} on {machine()}: `{os.path.relpath(a.scene, ROOT)}`"
                + (f" with material.law = {a.law}" if a.law else "") + " from insertion to "
                f"{a.duration} s, averages over t >= {a.window} s, reference dt = {dts[0]:g} s ({a.precisions[0]}). "
                f"Seed-to-seed spread at dt = {dt_seed:g} s ({len(same_dt)} seeds): torque {100 * rel('wall_torque'):.1f} %, "
                f"angle {rel('repose_angle_deg'):.2f} deg, surface speed {100 * rel('surface_speed'):.1f} %, "
                f"kinetic energy {100 * rel('kinetic_energy'):.1f} %.\n\n")
        f.write("| dt (s) | steps per t_c | precision | seed | status | wall s per simulated s | torque error | "
                "angle error (deg) | surface speed error | kinetic energy error | largest overlap / r |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if r["status"] != "ok":
                f.write(f"| {r['dt']:g} | {r['steps_per_tc']:.3g} | {r['precision']} | {r['seed']} | failed: "
                        f"{r.get('reason', '')} | | | | | | |\n")
                continue
            f.write(f"| {r['dt']:g} | {r['steps_per_tc']:.3g} | {r['precision']} | {r['seed']} | ok | "
                    f"{r['wall_per_sim_s']:.3g} | {100 * r['wall_torque_err']:.1f} % | {r['repose_angle_deg_err']:.2f} | "
                    f"{100 * r['surface_speed_err']:.1f} % | {100 * r['kinetic_energy_err']:.1f} % | "
                    f"{r['max_overlap']:.3g} |\n")

    plot(rows, ref, spread_rel, dts, a.precisions, os.path.join(a.out, base + ".png"))
    print(open(os.path.join(a.out, base + ".md")).read())


if __name__ == "__main__":
    main()
