#!/usr/bin/python3
"""When radial segregation is established: the spin-up of a run, from its series.

    /usr/bin/python3 analysis/spinup.py RUN [--tolerance 0.01] [--average 1.0]
                                        [--figure FILE] [--csv FILE]

RUN: a run directory (tumbler.h5). Radial segregation is followed by r_S/R,
the mean radial distance of the small spheres from the axis over the drum
radius (series column radial_small), and by surface_f_large, the share of
large spheres in the free-surface layer. Each is smoothed by a running mean
over --average simulated seconds. Segregation counts as established at the
first time after which the smoothed r_S/R stays within --tolerance of its
value at the end of the record (so the answer can only move later as the run
goes on: rerun this on the finished run). Prints that time and writes the
figure (r_S/R, surface_f_large and the repose angle against t, with the
scene's [fields] window shaded) and a CSV of the smoothed series.

The quasi-stationary criterion of the Fig. 4 sweep (quasi_stationary,
--per-rotation TOL): r_S/R averaged over each whole rotation changes by less
than TOL per rotation, 2 rotations in a row; the first rotation end from
which that holds is when the z'-segregation counts as quasi-stationary.
"""
from __future__ import annotations

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tumbler_h5 import Run  # noqa: E402


def running_mean(t, y, width):
    out = np.empty_like(y)
    for i, ti in enumerate(t):
        sel = (t > ti - width) & (t <= ti)
        out[i] = np.mean(y[sel])
    return out


def established(t, smooth, tol):
    """First time after which |smooth - smooth[-1]| <= tol for good (None if never)."""
    off = np.abs(smooth - smooth[-1]) > tol
    if not off.any():
        return float(t[0])
    last = np.nonzero(off)[0][-1]
    return float(t[last + 1]) if last + 1 < len(t) else None


def rotation_means(t, y, period, t0=0.0):
    """Means of y over whole rotations [t0 + k period, t0 + (k + 1) period),
    with each rotation's end time; a rotation the record does not finish is left out."""
    ends, means = [], []
    k = 0
    while t0 + (k + 1) * period <= t[-1] + 1e-9:
        sel = (t >= t0 + k * period) & (t < t0 + (k + 1) * period)
        if sel.any():
            ends.append(t0 + (k + 1) * period)
            means.append(float(np.mean(y[sel])))
        k += 1
    return np.array(ends), np.array(means)


def quasi_stationary(t, y, period, tol, checks=2, t0=0.0):
    """The z'-segregation's quasi-stationary criterion: the first rotation end
    from which the rotation means of y change by less than tol per rotation
    for `checks` rotations in a row (each of the next `checks` rotations' mean
    within tol of the one before). Returns (time, rotation ends, means); time
    is None while the record does not show it yet."""
    ends, means = rotation_means(t, y, period, t0)
    steps = np.abs(np.diff(means))  # steps[k]: rotation k + 1 against k
    for k in range(len(steps) - checks + 1):
        if (steps[k:k + checks] < tol).all():
            return float(ends[k]), ends, means
    return None, ends, means


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--tolerance", type=float, default=0.01)
    ap.add_argument("--average", type=float, default=1.0)
    ap.add_argument("--per-rotation", type=float, default=0.005, metavar="TOL",
                    help="quasi-stationary once the rotation means of r_S/R change by less than TOL "
                         "for 2 rotations in a row (default 0.005)")
    ap.add_argument("--figure")
    ap.add_argument("--csv")
    a = ap.parse_args()
    run = Run(a.run)
    t = run.series("time")
    radius = 0.5 * run.scene["tumbler"]["diameter"]
    rs = run.series("radial_small") / radius
    fl = run.series("surface_f_large")
    repose = run.series("repose_angle_deg")
    rs_m, fl_m = running_mean(t, rs, a.average), running_mean(t, fl, a.average)
    t_est = established(t, rs_m, a.tolerance)
    fields = run.scene.get("fields", {})
    t_fields = fields.get("start")
    print(f"{a.run}: t = {t[0]:.2f}..{t[-1]:.2f} s; r_S/R {rs_m[0]:.3f} -> {rs_m[-1]:.3f} "
          f"({a.average:g} s running mean), surface f_large {fl_m[0]:.2f} -> {fl_m[-1]:.2f}")
    if t_est is None:
        print(f"radial segregation not yet established (r_S/R still moves by more than {a.tolerance:g})")
    else:
        print(f"radial segregation established at t = {t_est:.2f} s "
              f"(r_S/R within {a.tolerance:g} of its final {rs_m[-1]:.3f} from then on)")
    rpm = abs(run.scene["tumbler"]["rpm"])
    rotation_start = run.scene["tumbler"].get("rotation_start", 0.0)
    if rpm > 0:
        t_qs, ends, means = quasi_stationary(t, rs, 60.0 / rpm, a.per_rotation, t0=rotation_start)
        if t_qs is None:
            print(f"not yet quasi-stationary: r_S/R per rotation {', '.join(f'{m:.4f}' for m in means[-4:])} "
                  f"(criterion: changes < {a.per_rotation:g} per rotation, 2 rotations in a row)")
        else:
            print(f"quasi-stationary from t = {t_qs:.2f} s (r_S/R rotation means change by less than "
                  f"{a.per_rotation:g} per rotation from then on, 2 rotations in a row)")
    if t_fields is not None:
        ok = t_est is not None and t_fields >= t_est
        print(f"[fields] window opens at {t_fields:g} s: {'after' if ok else 'BEFORE'} that")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time", "r_small_over_R", "r_small_over_R_mean", "surface_f_large_mean", "repose_angle_deg"])
            for row in zip(t, rs, rs_m, fl_m, repose):
                w.writerow([f"{v:.6g}" for v in row])
    if a.figure:
        fig, ax = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        ax[0].plot(t, rs, lw=0.5, color="0.7")
        ax[0].plot(t, rs_m, color="C0")
        ax[0].set_ylabel("$r_S/R$")
        ax[1].plot(t, fl, lw=0.5, color="0.7")
        ax[1].plot(t, fl_m, color="C3")
        ax[1].set_ylabel("surface $f_l$")
        ax[2].plot(t, repose, color="k", lw=0.8)
        ax[2].set_ylabel("repose angle (deg)")
        ax[2].set_xlabel("t (s)")
        for axis in ax:
            if t_est is not None:
                axis.axvline(t_est, color="C2", ls="--", lw=1)
            if t_fields is not None:
                axis.axvspan(t_fields, t[-1], color="C1", alpha=0.15)
        ax[0].set_title(f"{os.path.basename(os.path.normpath(a.run))}: radial segregation"
                        + (f" established at {t_est:.1f} s" if t_est is not None else " not yet established"))
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("wrote", a.figure)


if __name__ == "__main__":
    main()
