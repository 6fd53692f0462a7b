#!/usr/bin/python3
"""Chung & Ooi tests 1-8 (Granular Matter 13, 643-656, 2011): simulated against analytic.

    /usr/bin/python3 analysis/chung_ooi.py [--tests build/tests/tumbler_tests]
                                           [--csv analysis/results/chung_ooi]
                                           [--out analysis/gallery] [--no-run]

Runs `tumbler_tests "[.chung-ooi-curves]"` (the hidden Catch2 case of
tests/test_hertz.cpp, the same scenes and collide() as the tests) with
TUMBLER_CHUNG_OOI_DIR=--csv, which writes chung_ooi_test{1..8}.csv; with
--no-run it reads the CSVs already there. Draws, into --out:

  chung_ooi_test1.png   F_n / F_max against delta / delta_max and t / t_c, equal spheres
  chung_ooi_test2.png   the same, sphere on a rigid plane
  chung_ooi_test3.png   rebound e against the input e
  chung_ooi_test4.png   tangential restitution, rebound spin, contact-point rebound angle
                        against the incident angle
  chung_ooi_test5.png   Psi2 and R omega / (mu v_n) against Psi1
  chung_ooi_test6_8.png the contact point's tangential restitution against
                        chi = omega0 R / (3.5 mu (1 + e) v_n), tests 6, 7, 8

and prints the largest departures from the analytic values (quoted in
docs/model.md, Hertz).
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARKERS = ["o", "s"]
DPI = 100


def read(path: str) -> dict[str, dict[str, np.ndarray]]:
    """One CSV, split by its material column: {material: {column: array}}."""
    out: dict[str, dict[str, list]] = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            cols = out.setdefault(row["material"], {})
            for k, v in row.items():
                if k != "material":
                    cols.setdefault(k, []).append(float(v))
    return {m: {k: np.asarray(v) for k, v in c.items()} for m, c in out.items()}


def save(fig, out: str, name: str) -> None:
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(f"wrote {path}")


def trace_figure(data, title: str, out: str, name: str) -> None:
    """Tests 1, 2: F_n against overlap and time."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.2))
    x = np.linspace(0, 1, 200)
    a.plot(x, x**1.5, "k-", lw=1, label=r"Hertz: $(\delta/\delta_{max})^{3/2}$")
    for (mat, c), mk in zip(data.items(), MARKERS):
        fm = c["Fn_max"][0]
        a.plot(c["delta_over_dmax"], c["Fn_sim"] / fm, mk, ms=3, mfc="none", label=mat)
        order = np.argsort(c["t_over_tc"])
        b.plot(c["t_over_tc"], c["Fn_sim"] / fm, mk, ms=3, mfc="none", label=mat)
        b.plot(c["t_over_tc"][order], c["Fn_hertz_t"][order] / fm, "k-", lw=1)
        dev = np.abs(c["Fn_sim"] - c["Fn_law"]).max() / fm
        devt = np.abs(c["Fn_sim"] - c["Fn_hertz_t"]).max() / fm
        tend = c["t_over_tc"].max()
        print(f"{name} {mat}: max |F_sim - F_law(delta)| = {dev:.2e} F_max, "
              f"max |F_sim - F_Hertz(t)| = {devt:.2e} F_max, last contact step at t/t_c = {tend:.4f}")
    b.plot([], [], "k-", lw=1, label="Hertz impact (exact)")
    a.set_xlabel(r"$\delta/\delta_{max}$")
    a.set_ylabel(r"$F_n/F_{max}$")
    b.set_xlabel(r"$t/t_c$")
    b.set_ylabel(r"$F_n/F_{max}$")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    save(fig, out, name)


def test3(data, out: str) -> None:
    fig, a = plt.subplots(figsize=(4.2, 3.4))
    a.plot([0.2, 1], [0.2, 1], "k-", lw=1, label="input e")
    for (mat, c), mk in zip(data.items(), MARKERS):
        a.plot(c["e_in"], c["e_out"], mk, ms=3, mfc="none", label=mat)
        rel = np.abs(c["e_out"] / c["e_in"] - 1)
        print(f"test3 {mat}: max |e_out/e_in - 1| = {rel.max():.2e} (at e = {c['e_in'][rel.argmax()]:.2f})")
    a.set_xlabel("input e")
    a.set_ylabel("rebound e")
    a.legend(fontsize=7)
    a.set_title("Chung & Ooi test 3: sphere on a plane, 3.9 m/s", fontsize=9)
    save(fig, out, "chung_ooi_test3.png")


def test4(data, out: str) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.2))
    cols = [("e_t", "tangential restitution $v_t'/v_t$"), ("spin", r"$\omega' R / v$"),
            ("psi2_deg", r"contact-point rebound angle (deg)")]
    for a, (k, label) in zip(axes, cols):
        first = next(iter(data.values()))
        a.plot(first["theta_deg"], first[k + "_rigid"], "k-", lw=1, label="Coulomb, rigid sphere")
        for (mat, c), mk in zip(data.items(), MARKERS):
            a.plot(c["theta_deg"], c[k + "_sim"], mk, ms=3, mfc="none", label=mat)
        a.axvline(np.degrees(np.arctan(3.5 * 0.092 * 1.98)), color="0.6", lw=0.8, ls=":")
        a.set_xlabel("incident angle (deg)")
        a.set_ylabel(label)
    axes[0].legend(fontsize=7)
    for mat, c in data.items():
        slide = c["theta_deg"] >= 35
        for k in ("e_t", "spin", "psi2_deg"):
            d = c[k + "_sim"] - c[k + "_rigid"]
            print(f"test4 {mat} {k}: beyond 35 deg max |sim - rigid| = {np.abs(d[slide]).max():.3g}; "
                  f"below: sim {np.round(c[k + '_sim'][~slide], 3).tolist()} rigid "
                  f"{np.round(c[k + '_rigid'][~slide], 3).tolist()}")
    fig.suptitle(r"Chung & Ooi test 4: oblique impacts, 3.9 m/s, $e$ = 0.98, $\mu$ = 0.092 "
                 "(dotted: sliding limit)", fontsize=9)
    save(fig, out, "chung_ooi_test4.png")


def test5(data, out: str) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.2))
    for a, k, label in zip(axes, ("psi2", "spin"), (r"$\Psi_2$", r"$R\omega'/(\mu v_n)$")):
        first = next(iter(data.values()))
        a.plot(first["psi1"], first[k + "_rigid"], "k-", lw=1, label="Coulomb, rigid sphere")
        for (mat, c), mk in zip(data.items(), MARKERS):
            a.plot(c["psi1"], c[k + "_sim"], mk, ms=3, mfc="none", label=mat)
        a.set_xlabel(r"$\Psi_1 = v_t/(\mu v_n)$")
        a.set_ylabel(label)
    axes[0].legend(fontsize=7)
    for mat, c in data.items():
        i = c["psi2_sim"].argmin()
        slide = c["psi1"] >= 7.5
        print(f"test5 {mat}: min Psi2 = {c['psi2_sim'][i]:.3f} at Psi1 = {c['psi1'][i]:.2f}; beyond 7.5 "
              f"max |Psi2 - rigid| = {np.abs(c['psi2_sim'] - c['psi2_rigid'])[slide].max():.3f}, "
              f"spin / 5 = {np.round(c['spin_sim'][slide].mean() / 5, 4)} (arm/R {c['arm_over_r'][0]:.4f})")
    fig.suptitle(r"Chung & Ooi test 5: $v_n$ = 5 m/s, $e$ = 1, $\mu$ = 0.3, R = 10 µm", fontsize=9)
    save(fig, out, "chung_ooi_test5.png")


def tests6_8(datas, out: str) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.2), sharey=True)
    titles = ["test 6: sphere on a plane", "test 7: two equal spheres", "test 8: small on large heavy sphere"]
    for a, (n, rows), title in zip(axes, datas, titles):
        first = next(iter(rows.values()))
        chi = first["chi"]
        # the curve: 1 - tail / chi, the tail read back from the CSV
        s = first["et_coulomb"] > 0
        tail = np.median((1 - first["et_coulomb"][s]) * chi[s])
        cc = np.linspace(0.1, chi.max(), 400)
        a.plot(cc, np.maximum(0, 1 - tail / cc), "k-", lw=1, label=rf"Coulomb, $\int|F_n|$: 1 - {tail:.4f}/$\chi$")
        a.plot(cc, np.maximum(0, 1 - 1 / cc), "k--", lw=0.8, label=r"Coulomb, $(1+e)mv_n$: 1 - 1/$\chi$")
        for (mat, c), mk in zip(rows.items(), MARKERS):
            for damp in (0, 1):
                m = c["tangential_damping"] == damp
                if not m.any():
                    continue
                lab = mat + (", tangential damping" if damp else "")
                a.plot(c["chi"][m], c["et_sim"][m], mk if not damp else "x", ms=3, mfc="none", label=lab)
                d = c["et_sim"][m] - c["et_coulomb"][m]
                beyond = c["chi"][m] >= 1.5
                print(f"test{n} {mat} damping {damp}: beyond chi 1.5 max |sim - Coulomb| = "
                      f"{np.abs(d[beyond]).max():.4f}; min e_t = {c['et_sim'][m].min():.3f} at chi "
                      f"{c['chi'][m][c['et_sim'][m].argmin()]}")
        a.axhline(0, color="0.6", lw=0.6)
        a.set_xlabel(r"$\chi = \omega_0 R / (3.5\mu(1+e)v_n)$")
        a.set_title(title, fontsize=9)
        a.legend(fontsize=6)
    axes[0].set_ylabel(r"contact point $u'/u_0$")
    fig.suptitle(r"Chung & Ooi tests 6-8: spinning spheres, $v_n$ = 0.2 m/s, $e$ = 0.5, $\mu$ = 0.4", fontsize=9)
    save(fig, out, "chung_ooi_test6_8.png")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--tests", default=os.path.join(TOP, "build", "tests", "tumbler_tests"))
    p.add_argument("--csv", default=os.path.join(TOP, "analysis", "results", "chung_ooi"))
    p.add_argument("--out", default=os.path.join(TOP, "analysis", "gallery"))
    p.add_argument("--no-run", action="store_true", help="read the CSVs already in --csv")
    a = p.parse_args()
    os.makedirs(a.csv, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    if not a.no_run:
        env = dict(os.environ, TUMBLER_CHUNG_OOI_DIR=os.path.abspath(a.csv))
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("OMP_PROC_BIND", "false")
        subprocess.run([a.tests, "[.chung-ooi-curves]"], env=env, check=True)
    d = {n: read(os.path.join(a.csv, f"chung_ooi_test{n}.csv")) for n in range(1, 9)}
    trace_figure(d[1], "Chung & Ooi test 1: equal spheres head-on, 2 x 0.5 m/s, e = 1", a.out, "chung_ooi_test1.png")
    trace_figure(d[2], "Chung & Ooi test 2: sphere on a rigid plane, 0.2 m/s, e = 1", a.out, "chung_ooi_test2.png")
    test3(d[3], a.out)
    test4(d[4], a.out)
    test5(d[5], a.out)
    tests6_8([(6, d[6]), (7, d[7]), (8, d[8])], a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
