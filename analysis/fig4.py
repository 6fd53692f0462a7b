#!/usr/bin/python3
"""The paper's Fig. 4: phi(z') halfway down the flowing layer, one curve per size ratio.

    /usr/bin/python3 analysis/fig4.py [RUN[@T0:T1] ...] [--window T0 T1] [--dz M]
                                      [--half-width M] [--csv FILE] [--summary FILE]
                                      [--figure FILE] [--keep PROFILES SUMMARY]

RUN: a run directory (tumbler.h5 with snapshots), or RUN@T0:T1 for that run's
own window. For each run the snapshots in the window (default: --window, else
the scene's [fields] window) are put in their own
flowing-layer frame (z' = 0 where phi first reaches 0.3 from above, y' = 0 at
the middle of the free-surface chord) and binned in depth in the slab
|y'| < half-width (default 5 mm: the paper's 1 cm slice) over the whole
periodic length. phi(z') is computed two ways from the same snapshots:

  split    each sphere's volume split between depth bins exactly (cap volumes)
  centre   each sphere's whole volume counted where its centre is, in a window
           one small diameter tall around each depth (a bin as thin as the split
           profile's would hold a 5 mm sphere's volume in one tenth of its height)

(the paper does not say which it used; they differ where phi changes within a
particle size). f_l(z') and the downhill velocity u_y'(z') come with the split
profile; the flowing-layer bottom is the deepest z' above which u_y' > 0.

Per run and per half of the window (the uncertainty is half the difference
between the halves), the summary gives:
  phi_mixed    mean phi in the flowing layer where 0.4 <= f_l <= 0.85
  phi_peak     the highest phi there, with its z' and f_l
  phi_small    mean phi in the flowing layer under the mixed layer where f_l < 0.1
  phi_large    mean phi above the mixed layer where f_l > 0.9 (the large surface layer)
  excess       phi_mixed / phi_small - 1
  depth        flowing-layer depth (surface to bottom)
  u_surface    the largest u_y' in the flowing layer
For a one-species run only phi_flow (mean phi in the flowing layer), depth and
u_surface are defined.
With the one-species control (d_l/d = 1) among the runs, each mixed layer is
also compared with it at the same depths under the surface (phi rises with
depth in a flowing layer):
  phi_control     the control's phi over the mixed layer's depth range
                  (mixed_bottom..mixed_top)
  excess_control  phi_mixed / phi_control - 1

--keep PROFILES SUMMARY reads the cases of an earlier analysis (the CSVs this
script wrote, e.g. analysis/results/fig4.csv and fig4_summary.csv) and keeps
those whose d_l/d is not among the RUNs: a long run analysed once need not
stay on disk to appear in the figure and table with the runs analysed now.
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
import profiles as P  # noqa: E402
from tumbler_h5 import Run  # noqa: E402

MIXED = (0.4, 0.85)
PAPER_PURE, PAPER_MIXED = 0.55, 0.62
CM = 100.0


def centre_profile(positions, radii, frame: P.Frame, edges, half_width, length, window):
    """phi(z') counting each sphere's whole volume at its centre, in a depth window
    `window` tall centred on each bin (a running sum of whole bins)."""
    p = np.array(positions, dtype=float)
    p[:, 0] = np.mod(p[:, 0], length)
    loc = frame.to_local(p)
    sel = np.abs(loc[:, 1]) < half_width
    vol = P.FOUR_THIRDS_PI * np.asarray(radii, dtype=float)[sel] ** 3
    h, _ = np.histogram(loc[sel, 2], bins=edges, weights=vol)
    dz = edges[1] - edges[0]
    k = max(1, int(round(window / dz)))
    kernel = np.ones(k) / k
    return np.convolve(h, kernel, mode="same") / (dz * 2 * half_width * length)


def snapshot_profiles(run: Run, infos, dz, half_width, z_below, z_above):
    """Per snapshot: time, split phi, phi per species, downhill velocity, centre phi."""
    out = []
    n_species = max(1, len(run.species_names))
    dens = np.array([run.species_density(i) for i in range(n_species)])
    for info in infos:
        s = run.load_snapshot(info)
        r = np.asarray(s["radius"], dtype=float)
        sp = np.asarray(s["species"], dtype=int)
        prof, frame, h = P.snapshot_profile(
            s["position"], r, sp, cyl_radius=run.radius, length=run.length, half_width=half_width, dz=dz,
            z_below=z_below, z_above=z_above, n_species=n_species, weights=r ** 3 * dens[sp],
            velocities=s.get("velocity"))
        if prof is None:
            continue
        centre = centre_profile(s["position"], r, frame, prof.edges, half_width, run.length, run.d_small)
        out.append(dict(time=info.time, edges=prof.edges, phi=prof.phi, phi_species=prof.phi_species,
                        u=prof.velocity[1] if prof.velocity is not None else None, centre=centre))
    return out


def average(profs):
    """Mean profiles of a set of snapshots (velocity weighted by phi)."""
    phi = np.mean([p["phi"] for p in profs], axis=0)
    sp = np.mean([p["phi_species"] for p in profs], axis=0)
    centre = np.mean([p["centre"] for p in profs], axis=0)
    u = None
    if profs[0]["u"] is not None:
        num = np.sum([np.nan_to_num(p["u"]) * p["phi"] for p in profs], axis=0)
        den = np.sum([p["phi"] for p in profs], axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            u = np.where(den > 0, num / den, np.nan)
    edges = profs[0]["edges"]
    return dict(z=0.5 * (edges[1:] + edges[:-1]), phi=phi, phi_species=sp, centre=centre, u=u, n=len(profs))


def f_large(avg, large: int | None):
    if large is None:
        return None
    with np.errstate(invalid="ignore", divide="ignore"):
        f = avg["phi_species"][large] / avg["phi"]
    return np.where(avg["phi"] >= 0.05, f, np.nan)


def flow_bottom(z, u):
    """Deepest z' under the surface (z' <= 0) above which the downhill velocity stays > 0."""
    if u is None:
        return np.nan
    below = np.where(z <= 0)[0][::-1]          # from the surface down
    bottom = np.nan
    for k in below:
        if not np.isfinite(u[k]) or u[k] <= 0:
            break
        bottom = z[k] - 0.5 * (z[1] - z[0])
    return bottom


def summarize(avg, large, phi_key="phi"):
    z, phi = avg["z"], avg[phi_key]
    fl = avg["fl"] if "fl" in avg else f_large(avg, large)
    bottom = flow_bottom(z, avg["u"])
    flow = (z >= bottom) & (z <= 0) & (phi >= 0.3) if np.isfinite(bottom) else np.zeros_like(z, bool)
    out = dict(depth=-bottom if np.isfinite(bottom) else np.nan,
               u_surface=float(np.nanmax(avg["u"][flow])) if avg["u"] is not None and flow.any() else np.nan)
    out["phi_flow"] = float(np.mean(phi[flow])) if flow.any() else np.nan
    for k in ("phi_mixed", "phi_peak", "z_peak", "fl_peak", "phi_small", "phi_large", "excess", "mixed_top",
              "mixed_bottom", "phi_control", "excess_control"):
        out[k] = np.nan
    if fl is None:
        return out
    mixed = flow & (fl >= MIXED[0]) & (fl <= MIXED[1])
    if not mixed.any():
        return out
    k = np.where(mixed)[0][np.argmax(phi[mixed])]
    out.update(phi_mixed=float(np.mean(phi[mixed])), phi_peak=float(phi[k]), z_peak=float(z[k]), fl_peak=float(fl[k]))
    z_lo, z_hi = z[mixed].min(), z[mixed].max()
    out.update(mixed_top=float(z_hi), mixed_bottom=float(z_lo))
    small = flow & (fl < 0.1) & (z < z_lo)
    large_top = (z <= 0) & (z > z_hi) & (phi >= 0.3) & (fl > 0.9)
    if small.any():
        out["phi_small"] = float(np.mean(phi[small]))
        out["excess"] = out["phi_mixed"] / out["phi_small"] - 1
    if large_top.any():
        out["phi_large"] = float(np.mean(phi[large_top]))
    return out


def ratio_label(run: Run) -> str:
    d = sorted(run.species_diameter(i) for i in range(len(run.species_names)))
    return "1" if len(d) < 2 else f"{d[-1] / d[0]:.3g}"


def analyse(path, window, dz, half_width):
    run = Run(path)
    if window is None:
        sc = run.scene.get("fields", {}) if isinstance(run.scene, dict) else {}
        if "start" not in sc:
            raise SystemExit(f"{path}: no [fields] window in the scene; give --window T0 T1")
        window = (float(sc["start"]), float(sc.get("end", run.snapshot_times[-1])))
    infos = [s for s in run.snapshots if window[0] <= s.time <= window[1]]
    if len(infos) < 2:
        raise SystemExit(f"{path}: {len(infos)} snapshot(s) in t = {window[0]:g}..{window[1]:g} s; need at least 2")
    profs = snapshot_profiles(run, infos, dz, half_width, z_below=0.06, z_above=0.01)
    if len(profs) < 2:
        raise SystemExit(f"{path}: fewer than 2 snapshots with a free surface in the window")
    large = run.large_species if len(run.species_names) >= 2 else None
    half = len(profs) // 2
    full, first, second = average(profs), average(profs[:half]), average(profs[half:])
    full["fl"] = f_large(full, large)
    halves = {"phi": [first["phi"], second["phi"]], "centre": [first["centre"], second["centre"]]}
    res = dict(label=ratio_label(run), window=(profs[0]["time"], profs[-1]["time"]), avg=full,
               has_large=large is not None, n=len(profs), halves=halves)
    for key in ("phi", "centre"):
        s_full, s1, s2 = summarize(full, large, key), summarize(first, large, key), summarize(second, large, key)
        res[key] = {k: (v, 0.5 * abs(s1[k] - s2[k])) for k, v in s_full.items()}
    return res


def fmt(v, e, digits=3):
    if not np.isfinite(v):
        return "-"
    return f"{v:.{digits}f} ± {e:.{digits}f}" if np.isfinite(e) else f"{v:.{digits}f}"


def write_csv(results, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["d_l/d", "z_prime_m", "phi_split", "phi_centre", "f_large", "u_downhill_m_per_s", "snapshots",
                    "t_start_s", "t_end_s"])
        for r in results:
            a = r["avg"]
            fl = a["fl"]
            for k in range(len(a["z"])):
                w.writerow([r["label"], f"{a['z'][k]:.5f}", f"{a['phi'][k]:.5f}", f"{a['centre'][k]:.5f}",
                            "" if fl is None or not np.isfinite(fl[k]) else f"{fl[k]:.4f}",
                            "" if a["u"] is None or not np.isfinite(a["u"][k]) else f"{a['u'][k]:.5f}",
                            r["n"], f"{r['window'][0]:.3f}", f"{r['window'][1]:.3f}"])


SUMMARY_KEYS = ("phi_mixed", "phi_peak", "z_peak", "fl_peak", "phi_small", "phi_large", "excess", "phi_flow",
                "depth", "u_surface", "mixed_top", "mixed_bottom", "phi_control", "excess_control")


def write_summary(results, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["d_l/d", "definition", "snapshots", "t_start_s", "t_end_s"] +
                   [x for k in SUMMARY_KEYS for x in (k, k + "_err")])
        for r in results:
            for key, name in (("phi", "split"), ("centre", "centre")):
                w.writerow([r["label"], name, r["n"], f"{r['window'][0]:.3f}", f"{r['window'][1]:.3f}"] +
                           [f"{x:.5g}" for k in SUMMARY_KEYS for x in r[key][k]])


def print_table(results):
    print("| d_l/d | phi | mixed layer (0.4 <= f_l <= 0.85) | peak (z', f_l) | pure small in flow | "
          "pure large at surface | excess | control at the mixed layer's depth | excess over it | "
          "flowing depth (cm) | u_surface (m/s) | snapshots |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        for key, name in (("phi", "split"), ("centre", "centre")):
            s = r[key]
            peak = "-" if not np.isfinite(s["phi_peak"][0]) else \
                f"{s['phi_peak'][0]:.3f} ({s['z_peak'][0] * CM:.2f} cm, {s['fl_peak'][0]:.2f})"
            mixed = fmt(*s["phi_mixed"]) if r["has_large"] else f"flow: {fmt(*s['phi_flow'])}"
            exc = "-" if not np.isfinite(s["excess"][0]) else \
                f"{100 * s['excess'][0]:+.1f} ± {100 * s['excess'][1]:.1f} %"
            exc_c = "-" if not np.isfinite(s["excess_control"][0]) else \
                f"{100 * s['excess_control'][0]:+.1f} ± {100 * s['excess_control'][1]:.1f} %"
            print(f"| {r['label']} | {name} | {mixed} | {peak} | {fmt(*s['phi_small'])} | {fmt(*s['phi_large'])} | "
                  f"{exc} | {fmt(*s['phi_control'])} | {exc_c} | "
                  f"{fmt(s['depth'][0] * CM, s['depth'][1] * CM, 2)} | {fmt(*s['u_surface'], 2)} | "
                  f"{r['n']} ({r['window'][0]:g}-{r['window'][1]:g} s) |")


def figure(results, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 5.5), sharey=True)
    cmap = plt.get_cmap("tab10")
    for i, r in enumerate(results):
        a = r["avg"]
        c = cmap(i % 10)
        w = f"{r['window'][0]:g}-{r['window'][1]:g} s"
        axes[0].plot(a["phi"], a["z"] * CM, color=c, lw=1.4, label=f"d_l/d = {r['label']} (split, {w})")
        axes[0].plot(a["centre"], a["z"] * CM, color=c, lw=0.8, ls=":", label=f"d_l/d = {r['label']} (centres)")
        fl = a["fl"]
        if fl is not None:
            axes[1].plot(fl, a["z"] * CM, color=c, lw=1.4, label=f"d_l/d = {r['label']}")
        d = r["phi"]["depth"][0]
        if np.isfinite(d):
            axes[0].axhline(-d * CM, color=c, lw=0.6, ls="--")
    for v, name in ((PAPER_PURE, "paper: pure layers 0.55"), (PAPER_MIXED, "paper: mixed layer 0.62")):
        axes[0].axvline(v, color="0.4", lw=0.8, ls="-." if v == PAPER_PURE else "--", label=name)
    axes[0].set_xlim(0.3, 0.72)
    axes[0].set_ylim(-5.5, 0.5)
    axes[0].set_xlabel("solid volume fraction phi")
    axes[0].set_ylabel("z' (cm), 0 at the free surface")
    axes[0].legend(fontsize=7, loc="lower left")
    axes[0].set_title("phi(z') at y' = 0 (dashed: flowing-layer bottom)", fontsize=9)
    axes[1].set_xlim(0, 1)
    axes[1].set_xlabel("f_large")
    axes[1].axvspan(*MIXED, color="0.9")
    axes[1].legend(fontsize=7)
    axes[1].set_title("large-particle fraction (shaded: the mixed-layer range)", fontsize=9)
    fig.suptitle(f"D = 18 cm, 15 rpm, half full; snapshots in each scene's window; "
                 f"slab |y'| < {results[0]['half_width'] * CM:g} cm", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def compare_with_control(results):
    """With the one-species control (d_l/d = 1) among the results: its phi over
    the same depths as each mixed layer (mixed_bottom..mixed_top), and the
    mixed layer's excess over it, so that the size mixing is compared with a
    flow of one size at the same depth under the surface (phi rises with
    depth in the flowing layer). Uncertainty: the control's, from its window
    halves where known, added to the mixed layer's. A kept case compared
    while the control's run was still on disk keeps that comparison (the
    halves are not in the CSVs)."""
    control = next((r for r in results if r["label"] == "1"), None)
    if control is None:
        return
    z = control["avg"]["z"]
    for r in results:
        if r is control or not r["has_large"]:
            continue
        for key in ("phi", "centre"):
            s = r[key]
            lo, hi = s["mixed_bottom"][0], s["mixed_top"][0]
            if not (np.isfinite(lo) and np.isfinite(hi)):
                continue
            if r.get("kept") and not control.get("halves") and all(np.isfinite(s["excess_control"])):
                continue
            sel = (z >= lo - 1e-9) & (z <= hi + 1e-9)
            vals = [float(np.mean(prof[sel])) for prof in control.get("halves", {}).get(key, [])]
            c = float(np.mean(control["avg"][key][sel]))
            c_err = 0.5 * abs(vals[0] - vals[1]) if len(vals) == 2 else control[key]["phi_flow"][1]
            m, m_err = s["phi_mixed"]
            s["phi_control"] = (c, c_err)
            s["excess_control"] = (m / c - 1, (m / c) * np.hypot(m_err / m, c_err / c))


def _num(x):
    return float(x) if x != "" else np.nan


def load_kept(profiles_csv, summary_csv, half_width):
    """The cases of an earlier analysis, from the two CSVs write_csv and write_summary wrote."""
    rows = {}
    with open(profiles_csv, newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(row["d_l/d"], []).append(row)
    sums = {}
    with open(summary_csv, newline="") as f:
        for row in csv.DictReader(f):
            sums.setdefault(row["d_l/d"], {})[row["definition"]] = row
    out = []
    for label, rs in rows.items():
        if set(sums.get(label, {})) != {"split", "centre"}:
            raise SystemExit(f"{summary_csv}: no split and centre rows for d_l/d = {label} (in {profiles_csv})")
        fl = np.array([_num(r["f_large"]) for r in rs])
        has_large = label != "1"
        avg = dict(z=np.array([float(r["z_prime_m"]) for r in rs]), phi=np.array([float(r["phi_split"]) for r in rs]),
                   centre=np.array([float(r["phi_centre"]) for r in rs]),
                   u=np.array([_num(r["u_downhill_m_per_s"]) for r in rs]), fl=fl if has_large else None)
        srow = sums[label]
        res = dict(label=label, avg=avg, has_large=has_large, kept=True, n=int(rs[0]["snapshots"]),
                   window=(float(rs[0]["t_start_s"]), float(rs[0]["t_end_s"])), half_width=half_width)
        for key, name in (("phi", "split"), ("centre", "centre")):
            res[key] = {k: (_num(srow[name].get(k, "")), _num(srow[name].get(k + "_err", ""))) for k in SUMMARY_KEYS}
            # what an older summary lacks, from the kept profile (no window halves: no uncertainty)
            again = summarize(avg, 1 if has_large else None, key)
            for k in SUMMARY_KEYS:
                if k not in srow[name] and k in again:
                    res[key][k] = (again[k], np.nan)
        out.append(res)
    return out


def run_and_window(spec, window):
    """RUN or RUN@T0:T1 (that run's own window, e.g. from scripts/fig4), else `window`."""
    path, at, span = spec.rpartition("@") if "@" in spec else (spec, "", "")
    if not at:
        return spec, window
    try:
        t0, t1 = (float(v) for v in span.split(":"))
    except ValueError:
        raise SystemExit(f"{spec}: a run's own window is RUN@T0:T1 (seconds), e.g. runs/fig4/d25/run@20:36")
    return path, (t0, t1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="*")
    ap.add_argument("--window", nargs=2, type=float, metavar=("T0", "T1"))
    ap.add_argument("--dz", type=float, default=5e-4, help="depth bin (m), default 0.5 mm")
    ap.add_argument("--half-width", type=float, default=0.005, help="slab half-width in y' (m), default 5 mm")
    ap.add_argument("--csv", help="profiles CSV (e.g. analysis/results/fig4.csv)")
    ap.add_argument("--summary", help="summary CSV (e.g. analysis/results/fig4_summary.csv)")
    ap.add_argument("--figure", help="PNG (e.g. analysis/gallery/fig4.png)")
    ap.add_argument("--keep", nargs=2, metavar=("PROFILES", "SUMMARY"),
                    help="keep the cases of these earlier CSVs that no RUN replaces")
    a = ap.parse_args(argv)
    if not a.runs and not a.keep:
        ap.error("give at least one RUN (or --keep PROFILES SUMMARY)")
    results = []
    for spec in a.runs:
        path, window = run_and_window(spec, a.window)
        r = analyse(path, window, a.dz, a.half_width)
        r["half_width"] = a.half_width
        results.append(r)
    if a.keep:
        new = {r["label"] for r in results}
        results += [r for r in load_kept(*a.keep, a.half_width) if r["label"] not in new]
    results.sort(key=lambda r: float(r["label"]))
    compare_with_control(results)
    print_table(results)
    if a.csv:
        write_csv(results, a.csv)
    if a.summary:
        write_summary(results, a.summary)
    if a.figure:
        figure(results, a.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
