#!/usr/bin/python3
"""The time step judged by the observable itself: phi(z') and f_l(z') of the
flowing layer (the paper's Fig. 4) at several dt, from one saved state.

    perf/dt_profiles.py --from STATE --scene inputs/fig4_d25.toml
                        [--dts 5e-6 1e-5 2e-5] [--window 2.0] [--snapshot-every 0.1]
                        [--work runs/dt_profiles] [--out perf/results] [--analyse-only]

STATE is a checkpoint, or a run directory (its newest checkpoint), of the scene
after radial segregation (e.g. a spin-up run). Every dt runs
`tumbler run SCENE --from STATE --set time.dt=DT` for --window simulated
seconds with snapshots every --snapshot-every s, so all start from the same
particles, velocities and contact histories. An interrupted run is continued
from its checkpoint (restarts are bitwise), a finished one is reused. The
profiles are analysed as analysis/fig4.py does (volume split between 0.5 mm
depth bins, the 1 cm slab at y' = 0); the uncertainty of each number is half
the difference between the two halves of the window. Each dt is compared with
the smallest one: the scalars (phi of the mixed, pure small and pure large
layers, the excess, the flowing depth, the surface speed) as a difference in
units of the combined uncertainty, and the profiles as the rms difference over
the flowing layer against the rms half-window noise of both. A dt agrees when
every scalar is within 2 combined uncertainties.
Output: OUT/dt_profiles.csv, OUT/dt_profiles.md, OUT/dt_profiles.png (error
against cost, beside the demo's torque and kinetic-energy errors from
OUT/accuracy.csv when present).
"""
import argparse
import csv
import datetime
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common import OMP_ENV, ROOT, TUMBLER, machine  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import fig4  # noqa: E402

SCALARS = ("phi_mixed", "phi_small", "phi_large", "excess", "depth", "u_surface")


def run_one(scene, state, dt, window, snap_every, out):
    log = out + ".log"
    if os.path.exists(log) and "done:" in open(log).read():
        return log
    if os.path.isdir(out) and any(f.startswith("checkpoint-") for f in os.listdir(out)):
        cmd = [TUMBLER, "run", "--restart", out]
        mode = "a"
    else:
        cmd = [TUMBLER, "run", scene, "--from", state, "--out", out, "--force", "--set", f"time.dt={dt}",
               "--set", f"time.duration={window}", "--set", f"output.snapshot_every={snap_every}",
               "--set", "output.checkpoint_every=0.25"]
        mode = "w"
    print("perf:", " ".join(cmd), flush=True)
    with open(log, mode) as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=OMP_ENV)
    if p.returncode != 0:
        sys.exit(f"perf: dt = {dt:g} failed (rc {p.returncode}); see {log}")
    return log


def wall_per_sim_second(log, window):
    secs = [float(m) for m in re.findall(r"stepping: ([0-9.]+) s", open(log).read())]
    return sum(secs) / window if secs else float("nan")


def compare(ref, res):
    """Each scalar's difference in combined uncertainties; profile rms difference
    over the reference's flowing layer, and the rms half-window noise."""
    out = {}
    for k in SCALARS:
        (a, ea), (b, eb) = res["phi"][k], ref["phi"][k]
        sigma = np.hypot(ea, eb)
        out[k] = (a - b, (a - b) / sigma if sigma > 0 else np.nan)
    z = ref["avg"]["z"]
    depth = ref["phi"]["depth"][0]
    flow = (z <= 0) & (z >= -depth) & (ref["avg"]["phi"] >= 0.3)
    d_phi = res["avg"]["phi"][flow] - ref["avg"]["phi"][flow]
    out["phi_rms"] = float(np.sqrt(np.mean(d_phi ** 2)))
    out["noise_rms"] = float(np.sqrt(np.mean(res["half_diff"][flow] ** 2 + ref["half_diff"][flow] ** 2)))
    fa, fb = fig4.f_large(res["avg"], res["large"]), fig4.f_large(ref["avg"], ref["large"])
    if fa is not None:
        ok = flow & np.isfinite(fa) & np.isfinite(fb)
        out["fl_rms"] = float(np.sqrt(np.mean((fa[ok] - fb[ok]) ** 2)))
    else:
        out["fl_rms"] = float("nan")
    out["agrees"] = all(np.isnan(out[k][1]) or abs(out[k][1]) <= 2 for k in SCALARS)
    return out


def half_difference(path, window, dz, half_width):
    """Half the difference of the two halves' split profiles (per depth bin)."""
    run = fig4.Run(path)
    infos = [s for s in run.snapshots if window[0] <= s.time <= window[1]]
    profs = fig4.snapshot_profiles(run, infos, dz, half_width, z_below=0.06, z_above=0.01)
    h = len(profs) // 2
    return 0.5 * np.abs(fig4.average(profs[:h])["phi"] - fig4.average(profs[h:])["phi"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--from", dest="state", required=True)
    ap.add_argument("--scene", default=os.path.join(ROOT, "inputs", "fig4_d25.toml"))
    ap.add_argument("--dts", nargs="+", type=float, default=[5e-6, 1e-5, 2e-5])
    ap.add_argument("--window", type=float, default=2.0)
    ap.add_argument("--snapshot-every", type=float, default=0.1)
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "dt_profiles"))
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--dz", type=float, default=5e-4)
    ap.add_argument("--half-width", type=float, default=0.005)
    a = ap.parse_args(argv)
    os.makedirs(a.work, exist_ok=True)
    results = []
    for dt in sorted(a.dts):
        out = os.path.join(a.work, f"dt{dt:g}")
        log = run_one(a.scene, a.state, dt, a.window, a.snapshot_every, out)
        run = fig4.Run(out)
        t0 = float(run.series("time")[0])
        window = (t0 + 0.5 * a.snapshot_every, t0 + a.window + 1e-9)   # the start state is common: leave it out
        r = fig4.analyse(out, window, a.dz, a.half_width)
        r.update(dt=dt, cost=wall_per_sim_second(log, a.window), t0=t0,
                 half_diff=half_difference(out, window, a.dz, a.half_width))
        results.append(r)
    ref = results[0]
    rows = []
    for r in results:
        c = compare(ref, r)
        row = dict(dt=r["dt"], wall_per_sim_s=r["cost"], snapshots=r["n"], t_start=r["window"][0],
                   t_end=r["window"][1], phi_rms=c["phi_rms"], noise_rms=c["noise_rms"], fl_rms=c["fl_rms"],
                   agrees=c["agrees"])
        for k in SCALARS:
            row[k], row[k + "_err"] = r["phi"][k]
            row[k + "_diff"], row[k + "_sigmas"] = c[k]
        rows.append(row)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "dt_profiles.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    scene = os.path.relpath(a.scene, ROOT)
    lines = [f"Measured {when} on {machine()}, {OMP_ENV.get('OMP_NUM_THREADS', 'all')} threads: `{scene}` from "
             f"the saved state at t = {ref['t0']:g} s, {a.window:g} s at each dt, snapshots every "
             f"{a.snapshot_every:g} s (phi split between {a.dz * 1e3:g} mm depth bins, slab |y'| < "
             f"{a.half_width * 100:g} cm). Reference: dt = {ref['dt']:g} s. ± is half the difference between "
             f"the window's halves; (n sigma) is the difference from the reference in combined uncertainties.",
             "", "| dt (s) | wall s per simulated s | phi mixed | phi pure small | phi pure large | excess | "
             "flowing depth (cm) | u_surface (m/s) | phi(z') rms diff / noise | f_l(z') rms diff | agrees |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        def cell(k, scale=1.0, d=3):
            v, e, s = row[k] * scale, row[k + "_err"] * scale, row[k + "_sigmas"]
            if not np.isfinite(v):
                return "-"
            tail = "" if row is rows[0] or not np.isfinite(s) else f" ({s:+.1f} sigma)"
            return f"{v:.{d}f} ± {e:.{d}f}{tail}"
        lines.append(f"| {row['dt']:g} | {row['wall_per_sim_s']:.0f} | {cell('phi_mixed')} | {cell('phi_small')} | "
                     f"{cell('phi_large')} | {cell('excess', 100, 1)} % | {cell('depth', 100, 2)} | "
                     f"{cell('u_surface', 1, 2)} | {row['phi_rms']:.4f} / {row['noise_rms']:.4f} | "
                     f"{row['fl_rms']:.3f} | {'yes' if row['agrees'] else 'no'} |")
    lines += ["", "Command: `perf/dt_profiles.py --from " + os.path.relpath(a.state, ROOT) + f" --scene {scene} --dts "
              + " ".join(f"{d:g}" for d in sorted(a.dts)) + f" --window {a.window:g}`"]
    open(os.path.join(a.out, "dt_profiles.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    chart(rows, a.out)


def chart(rows, out):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    cost = [r["wall_per_sim_s"] for r in rows]
    for key, label, m in (("phi_mixed", "phi mixed layer (fig4), %", "o"), ("phi_small", "phi pure small (fig4), %", "s")):
        err = [abs(r[key + "_diff"]) / max(abs(rows[0][key]), 1e-12) * 100 for r in rows[1:]]
        ax.plot(cost[1:], err, m + "-", label=label)
    # the excess is itself a percentage: its difference in percentage points
    ax.plot(cost[1:], [abs(r["excess_diff"]) * 100 for r in rows[1:]], "^-", label="mixed excess (fig4), points")
    noise = [r["phi_mixed_err"] / max(r["phi_mixed"], 1e-12) * 100 for r in rows]
    ax.plot(cost, noise, "k:", label="phi mixed: half-window noise, %")
    ax.plot(cost, [r["excess_err"] * 100 for r in rows], ":", color="C2", label="excess: half-window noise, points")
    acc = os.path.join(out, "accuracy.csv")
    if os.path.exists(acc):   # the demo's speed-accuracy sweep, for scale
        with open(acc) as f:
            demo = [r for r in csv.DictReader(f) if r["precision"] == "double" and r["seed"] == "1"
                    and r["status"] == "ok" and float(r["wall_torque_err"]) > 0]
        ax2 = ax.twiny()
        ax2.plot([float(r["dt"]) for r in demo], [100 * float(r["wall_torque_err"]) for r in demo], "x--",
                 color="0.5", label="demo: torque error vs dt (top axis)")
        ax2.plot([float(r["dt"]) for r in demo], [100 * float(r["kinetic_energy_err"]) for r in demo], "+--",
                 color="0.7", label="demo: kinetic energy error vs dt (top axis)")
        ax2.set_xscale("log")
        ax2.set_xlabel("dt (s), demo sweep (perf/results/accuracy.csv)")
        ax2.legend(fontsize=7, loc="upper right")
    ax.set_xscale("log")
    ax.set_xlabel("wall seconds per simulated second (fig4_d25, this machine)")
    ax.set_ylabel("|difference from the smallest dt| (% or points)")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "dt_profiles.png"), dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main()
