#!/usr/bin/python3
"""End-wall effects in a walled tumbler (issue #31): the axial drift of a
one-size flow and the end-wall bands of a bidisperse one.

    /usr/bin/python3 analysis/end_walls.py drift RUN [RUN ...] [--smooth 0.1] [--csv-dir DIR] [--figure FILE]
    /usr/bin/python3 analysis/end_walls.py bands RUN [RUN ...] [--threshold 0.2] [--bin D_L]
                                           [--csv-dir DIR] [--figure FILE]
    /usr/bin/python3 analysis/end_walls.py cost RUN [RUN ...] [--after T]

RUN: a run directory (tumbler.h5) of a walled scene (inputs/endwalls_mono.toml,
inputs/endwalls_d25.toml and their named variations).

drift: the axial velocity u_x(x) of the flowing layer from the run's
[fields] window (time-averaged, volume-weighted, lab frame): over the middle
half of the surface chord (|y'| < a quarter of the chord, from the series'
mean surface_height over the window), in the surface layer (z' within two
diameters below the free surface phi = 0.3) and over the whole flowing layer
(z' from the bottom of the flow, v_y' = 0, to the surface). Drift toward a
wall is u_x < 0 at x = 0 and u_x > 0 at x = L. A wall's cell extends from the
wall to the first change of sign of the surface u_x (linear between cells,
after a running mean over --smooth D, default 0.1), in units of D; the next
change of sign, if any, bounds the adjacent, counter-rotating cell. The drum
is its own mirror image in x = L/2 (u_x changing sign): the antisymmetric
part of u_x gives the cells of both walls together, and the rms of the
symmetric part, which would be zero without noise, is the profile's noise.
Writes end_walls_drift.csv (x / D, u_x of each run and layer, raw and
smoothed) and end_walls_cells.csv (per run and wall, and for the
antisymmetric part: the drift's sense next to the wall, the cells'
extents, the noise).

bands: from the series, I_seg(t) and the large share f_l (volume) within one
D of each wall and in the middle (farther than one D from both); from the
snapshots, f_l at the free surface against x and t (the centres within two
large diameters below the surface, the frame of the series row at the
snapshot's time; axial bins of --bin, default one large diameter), the strip
of the paper's Fig. 1. An end band counts as clear from the first time after
which the surface f_l within one D of that wall stays at least --threshold
above the middle's, over a running mean of one turn, to the end of the
record; the script reports it in turns after the rotation starts (None: not
by the end). Writes end_walls_bands.csv (time series per run), end_walls_strip_RUN.csv
(the strip) and end_walls_bands_summary.csv.

cost: particles, simulated time, steps, wall time, steps/s and
particle-steps/s of each run (from its series; --after T: the rows after t =
T only, past the settling), and the wall time of one simulated second.
"""
from __future__ import annotations

import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tumbler_h5 import Run  # noqa: E402


# ---- pure functions (tests: analysis/test_end_walls.py) ----------------------------

def running_mean(t, y, width):
    """Mean of y over (t - width, t] at every t (NaN-aware)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    out = np.full_like(y, np.nan)
    for i, ti in enumerate(t):
        sel = (t > ti - width) & (t <= ti) & np.isfinite(y)
        if sel.any():
            out[i] = np.mean(y[sel])
    return out


def sign_changes(x, u):
    """The x where u changes sign, in order of x (linear between samples; NaN samples skipped)."""
    x, u = np.asarray(x, float), np.asarray(u, float)
    ok = np.isfinite(u)
    x, u = x[ok], u[ok]
    out = []
    for i in range(len(u) - 1):
        if u[i] == 0:
            out.append(float(x[i]))
        elif u[i] * u[i + 1] < 0:
            out.append(float(x[i] - u[i] * (x[i + 1] - x[i]) / (u[i + 1] - u[i])))
    return out


def wall_cells(x, u, length, diameter):
    """Per wall ("x=0", "x=L"): whether the drift next to it points toward it, and the
    extent of its cell and of the next one (both from the wall, in units of D; NaN where
    u does not change sign). The first finite sample from the wall gives the sense."""
    x, u = np.asarray(x, float), np.asarray(u, float)
    out = {}
    for wall, order, toward in (("x=0", slice(None), -1.0), ("x=L", slice(None, None, -1), 1.0)):
        xs, us = x[order], u[order]
        dist = xs if wall == "x=0" else length - xs
        finite = np.isfinite(us)
        first = us[finite][0] if finite.any() else np.nan
        crossings = sign_changes(dist, us)
        out[wall] = {
            "toward_wall": bool(np.sign(first) == toward) if np.isfinite(first) else None,
            "cell_D": crossings[0] / diameter if crossings else float("nan"),
            "next_cell_D": (crossings[1] - crossings[0]) / diameter if len(crossings) > 1 else float("nan"),
        }
    return out


def smooth(x, u, width):
    """Running mean of u over |x' - x| <= width / 2 (NaN-aware; width 0: u itself)."""
    x, u = np.asarray(x, float), np.asarray(u, float)
    if width <= 0:
        return u.copy()
    out = np.full_like(u, np.nan)
    for i, xi in enumerate(x):
        sel = (np.abs(x - xi) <= 0.5 * width + 1e-12) & np.isfinite(u)
        if sel.any():
            out[i] = np.mean(u[sel])
    return out


def mirror_split(u):
    """The drum is its own mirror image in the plane x = L/2 (u_x changing sign), so on
    cells symmetric about it u(x) = (a(x) + s(x)) with the antisymmetric a(x) = (u(x) -
    u(L - x)) / 2 the drift and the symmetric s(x) = (u(x) + u(L - x)) / 2 zero but for
    noise: (a, rms of s)."""
    u = np.asarray(u, float)
    a, s = 0.5 * (u - u[::-1]), 0.5 * (u + u[::-1])
    return a, float(np.sqrt(np.nanmean(s ** 2)))


def layer_mean(values, weight, mask):
    """Weighted mean over the masked (y', z') cells of each x: values, weight (nx, ny, nz)."""
    w = np.where(mask & np.isfinite(values) & np.isfinite(weight), weight, 0.0)
    num = np.sum(w * np.nan_to_num(values), axis=(1, 2))
    den = np.sum(w, axis=(1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / den, np.nan)


def drift_profiles(x, y_down, z_normal, phi, u_x, surface_z, flow_bottom_z, half_chord, d):
    """u_x(x) in the surface layer (z' in [surface_z - 2 d, surface_z]) and over the
    flowing layer (z' in [flow_bottom_z, surface_z]), |y'| < half_chord / 2, phi-weighted."""
    yy = np.abs(np.asarray(y_down))[None, :, None]
    zz = np.asarray(z_normal)[None, None, :]
    middle = yy < 0.5 * half_chord
    surface = middle & (zz <= surface_z) & (zz >= surface_z - 2 * d)
    flowing = middle & (zz <= surface_z) & (zz >= flow_bottom_z)
    return layer_mean(u_x, phi, surface), layer_mean(u_x, phi, flowing)


def surface_frame(theta_deg, height):
    """The outward surface normal (uy, uz) of a series row's repose angle, and its height."""
    th = np.radians(theta_deg)
    return -np.sin(th), np.cos(th), height


def surface_f_large(x, y, z, radius, is_large, frame, depth, length, bin_width):
    """f_l (volume share of the large class) per axial bin of the centres within `depth`
    below the free surface (frame: uy, uz, height): (bin centres, f_l), NaN where empty."""
    uy, uz, h = frame
    zp = uy * y + uz * z
    top = (zp <= h) & (zp > h - depth)
    n = max(1, int(round(length / bin_width)))
    edges = np.linspace(0.0, length, n + 1)
    vol = radius ** 3
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, n - 1)
    all_v = np.bincount(idx[top], weights=vol[top], minlength=n)
    large_v = np.bincount(idx[top & is_large], weights=vol[top & is_large], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        return 0.5 * (edges[1:] + edges[:-1]), np.where(all_v > 0, large_v / all_v, np.nan)


def zone_means(xc, f, length, diameter):
    """Mean of f over the bins within one D of x = 0, within one D of x = L, and farther
    than one D from both (NaN-aware): (lo, middle, hi). f: (..., n_bins)."""
    xc = np.asarray(xc)
    lo, hi = xc < diameter, xc > length - diameter
    mid = ~lo & ~hi
    with np.errstate(invalid="ignore"):
        return tuple(np.nanmean(np.asarray(f)[..., m], axis=-1) if m.any() else np.full(np.shape(f)[:-1], np.nan)
                     for m in (lo, mid, hi))


def clear_from(t, contrast, threshold):
    """First time after which contrast >= threshold for good (None if not at the end)."""
    t, c = np.asarray(t, float), np.asarray(contrast, float)
    below = ~(c >= threshold)
    if not len(c) or below[-1]:
        return None
    if not below.any():
        return float(t[0])
    return float(t[np.nonzero(below)[0][-1] + 1])


# ---- reading runs ------------------------------------------------------------------

def nearest_rows(t_series, times):
    return np.array([int(np.argmin(np.abs(t_series - t))) for t in times], dtype=int)


def run_drift(run: Run):
    if not run.has_fields:
        raise SystemExit(f"{run.path}: no /fields (the scene needs a [fields] window)")
    fl = run.load_fields()
    t = run.series("time")
    window = (t >= fl.t_start) & (t <= fl.t_end)
    h = float(np.mean(run.series("surface_height")[window]))
    half_chord = float(np.sqrt(max(0.0, run.radius ** 2 - h ** 2)))
    d = min(run.species_diameter(i) for i in range(len(run.species_names)))
    bottom = fl.flow_bottom_z
    if not np.isfinite(bottom):
        raise SystemExit(f"{run.path}: the fields found no bottom of the flow (flow_bottom_z is NaN)")
    surf, flow = drift_profiles(fl.x, fl.y_down, fl.z_normal, fl["phi"], fl["velocity"][..., 0],
                                fl.surface_z, bottom, half_chord, d)
    return {"x": fl.x, "surface": surf, "flowing": flow, "window": (fl.t_start, fl.t_end),
            "depth": fl.surface_z - bottom}


def plate_description(run: Run) -> str:
    tb, mat = run.scene.get("tumbler", {}), run.scene.get("material", {})
    wall_mu = mat.get("wall_friction", mat.get("friction"))
    return (f"{tb.get('end_plates', 'rotating')} plates, mu {mat.get('plate_friction', wall_mu)}"
            f" (cylinder {wall_mu})")


def run_bands(run: Run, threshold: float, bin_width: float | None):
    t = run.series("time")
    rpm = float(run.scene["tumbler"].get("rpm", 0.0))
    t0 = float(run.scene["tumbler"].get("rotation_start", 0.0))
    turns = (t - t0) * abs(rpm) / 60.0
    f_vol = run.series("f_large")
    n_slices = f_vol.shape[1]
    xs = (np.arange(n_slices) + 0.5) * run.length / n_slices
    vol_lo, vol_mid, vol_hi = zone_means(xs, f_vol, run.length, run.diameter)
    large = run.large_species
    d_l = run.species_diameter(large)
    r_max = max(0.5 * run.species_diameter(i) * (1 + float(run.scene["species"][n].get("spread", 0.05)))
                for i, n in enumerate(run.species_names))
    bin_width = bin_width or d_l
    snaps = [s for s in run.snapshots]
    rows = nearest_rows(t, [s.time for s in snaps])
    theta, height = run.series("repose_angle_deg"), run.series("surface_height")
    strip, t_strip = [], []
    xc = None
    for s, row in zip(snaps, rows):
        p = run.load_snapshot(s.name)
        pos = p["position"]
        xc, f = surface_f_large(pos[:, 0], pos[:, 1], pos[:, 2], p["radius"], p["species"] == large,
                                surface_frame(theta[row], height[row]), 4 * r_max, run.length, bin_width)
        strip.append(f)
        t_strip.append(s.time)
    strip, t_strip = np.array(strip), np.array(t_strip)
    period = 60.0 / abs(rpm) if rpm else float("nan")
    out = {"t": t, "turns": turns, "i_seg": run.series("i_seg"), "vol_lo": vol_lo, "vol_mid": vol_mid,
           "vol_hi": vol_hi, "strip": strip, "t_strip": t_strip, "x_strip": xc, "period": period, "t0": t0,
           "rpm": rpm}
    if len(t_strip):
        s_lo, s_mid, s_hi = zone_means(xc, strip, run.length, run.diameter)
        out.update(surf_lo=s_lo, surf_mid=s_mid, surf_hi=s_hi)
        clear = {}
        for wall, zone in (("x=0", s_lo), ("x=L", s_hi)):
            c = running_mean(t_strip, zone - s_mid, period) if np.isfinite(period) else zone - s_mid
            tc = clear_from(t_strip, c, threshold)
            clear[wall] = None if tc is None else (tc - t0) * abs(rpm) / 60.0
        out["clear_turns"] = clear
    return out


def run_cost(run: Run, after: float = 0.0):
    """The stepping cost of the series rows after `after` s (each row's rate covers the
    interval since the row before; the first row has none)."""
    t, step = run.series("time"), run.series("step")
    rate = run.series("particle_steps_per_second")
    n = int(run.attrs.get("n_particles", 0))
    steps = np.diff(step, prepend=step[0])
    dt_rows = np.diff(t, prepend=t[0])
    ok = np.isfinite(rate) & (rate > 0) & (steps > 0) & (t - dt_rows >= after)
    wall = float(np.sum(steps[ok] * n / rate[ok])) if n and ok.any() else float("nan")
    sim = float(np.sum(dt_rows[ok]))
    return {"particles": n, "simulated_s": sim, "steps": int(np.sum(steps[ok])), "wall_s": wall,
            "particle_steps_per_s": float(np.sum(steps[ok]) * n / wall) if wall > 0 else float("nan"),
            "steps_per_s": float(np.sum(steps[ok]) / wall) if wall > 0 else float("nan"),
            "wall_s_per_simulated_s": wall / sim if sim > 0 else float("nan")}


# ---- commands ----------------------------------------------------------------------

def cmd_drift(a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows, cells = [], []
    fig, ax = (plt.subplots(2, 1, figsize=(8, 6), sharex=True) if a.figure else (None, None))
    for k, path in enumerate(a.runs):
        run = Run(path)
        r = run_drift(run)
        D, L = run.diameter, run.length
        smoothed = {layer: smooth(r["x"], r[layer], a.smooth * D) for layer in ("surface", "flowing")}
        for layer in ("surface", "flowing"):
            for x, u, us in zip(r["x"], r[layer], smoothed[layer]):
                rows.append([run.label, layer, f"{x / D:.6g}", f"{u:.6g}", f"{us:.6g}"])
        anti, noise = mirror_split(smoothed["surface"])
        print(f"{run.label} ({plate_description(run)}): fields {r['window'][0]:g}-{r['window'][1]:g} s, "
              f"flowing layer {100 * r['depth']:.2f} cm deep; surface u_x over {a.smooth:g} D, "
              f"mirror-symmetric part (noise) {1000 * noise:.2f} mm/s rms")
        for source, profile in (("each wall", smoothed["surface"]), ("antisymmetric part", anti)):
            c = wall_cells(r["x"], profile, L, D)
            for wall, v in c.items():
                if source == "antisymmetric part" and wall == "x=L":
                    continue  # the same as at x = 0
                sense = {True: "toward the wall", False: "away from the wall", None: "undefined"}[v["toward_wall"]]
                print(f"  {wall} ({source}): surface drift {sense}; cell {v['cell_D']:.3f} D, "
                      f"next cell {v['next_cell_D']:.3f} D")
                cells.append([run.label, plate_description(run), wall if source == "each wall" else "both (antisymmetric)",
                              v["toward_wall"], f"{v['cell_D']:.4g}", f"{v['next_cell_D']:.4g}", f"{noise:.4g}"])
        if ax is not None:
            for i, layer in enumerate(("surface", "flowing")):
                ax[i].plot(r["x"] / D, 1000 * r[layer], color=f"C{k}", lw=0.5, alpha=0.5)
                ax[i].plot(r["x"] / D, 1000 * smoothed[layer], color=f"C{k}", label=f"{run.label}: {plate_description(run)}")
    if a.csv_dir:
        os.makedirs(a.csv_dir, exist_ok=True)
        with open(os.path.join(a.csv_dir, "end_walls_drift.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "layer", "x_over_D", "u_x_m_per_s", "u_x_smoothed_m_per_s"])
            w.writerows(rows)
        with open(os.path.join(a.csv_dir, "end_walls_cells.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "plates", "wall", "surface_drift_toward_wall", "cell_over_D", "next_cell_over_D",
                        "noise_m_per_s"])
            w.writerows(cells)
        print("wrote", os.path.join(a.csv_dir, "end_walls_drift.csv"), "and end_walls_cells.csv")
    if ax is not None:
        for axis, name in zip(ax, ("surface layer", "flowing layer")):
            axis.axhline(0, color="k", lw=0.6)
            axis.set_ylabel(f"$u_x$ (mm/s), {name}")
        ax[1].set_xlabel("x / D")
        ax[0].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("wrote", a.figure)


def cmd_bands(a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    results = []
    for path in a.runs:
        run = Run(path)
        r = run_bands(run, a.threshold, a.bin)
        results.append((run, r))
        clear = r.get("clear_turns", {})
        print(f"{run.label} ({plate_description(run)}): {len(r['t_strip'])} snapshots, "
              f"{r['turns'][-1]:.1f} turns; I_seg {r['i_seg'][-1]:.3f} at the end")
        for wall in ("x=0", "x=L"):
            v = clear.get(wall)
            print(f"  end band at {wall}: " + ("not clear by the end" if v is None else f"clear after {v:.1f} turns")
                  + f" (surface f_l within one D at least {a.threshold:g} above the middle's, one-turn mean, to the end)")
    if a.csv_dir:
        os.makedirs(a.csv_dir, exist_ok=True)
        with open(os.path.join(a.csv_dir, "end_walls_bands.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "time_s", "turns", "i_seg", "f_large_vol_lo", "f_large_vol_middle", "f_large_vol_hi"])
            for run, r in results:
                for row in zip(r["t"], r["turns"], r["i_seg"], r["vol_lo"], r["vol_mid"], r["vol_hi"]):
                    w.writerow([run.label] + [f"{v:.6g}" for v in row])
        with open(os.path.join(a.csv_dir, "end_walls_bands_summary.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "plates", "turns", "threshold", "clear_turns_x0", "clear_turns_xL"])
            for run, r in results:
                c = r.get("clear_turns", {})
                w.writerow([run.label, plate_description(run), f"{r['turns'][-1]:.4g}", a.threshold,
                            c.get("x=0"), c.get("x=L")])
        for run, r in results:
            name = os.path.join(a.csv_dir, f"end_walls_strip_{run.label}.csv")
            with open(name, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["time_s"] + [f"x={x:.5g}" for x in (r["x_strip"] if r["x_strip"] is not None else [])])
                for ts, fs in zip(r["t_strip"], r["strip"]):
                    w.writerow([f"{ts:.6g}"] + [f"{v:.4g}" for v in fs])
        print("wrote", a.csv_dir + "/end_walls_bands*.csv and end_walls_strip_*.csv")
    if a.figure:
        n = len(results)
        fig, ax = plt.subplots(3, n, figsize=(5 * n, 9), squeeze=False)
        for k, (run, r) in enumerate(results):
            D = run.diameter
            if len(r["t_strip"]):
                turns = (r["t_strip"] - r["t0"]) * abs(r["rpm"]) / 60.0
                im = ax[0, k].pcolormesh(r["x_strip"] / D, turns, r["strip"], vmin=0, vmax=1, cmap="viridis",
                                         shading="nearest")
                fig.colorbar(im, ax=ax[0, k], label="surface $f_l$")
            ax[0, k].set_xlabel("x / D")
            ax[0, k].set_ylabel("turns")
            ax[0, k].set_title(f"{run.label}: {plate_description(run)}", fontsize=9)
            ax[1, k].plot(r["turns"], r["i_seg"], color="k", lw=0.8)
            ax[1, k].set_ylabel("$I_{seg}$")
            if "surf_lo" in r:
                turns = (r["t_strip"] - r["t0"]) * abs(r["rpm"]) / 60.0
                for key, label, color in (("surf_lo", "within D of x = 0", "C0"), ("surf_mid", "middle", "C7"),
                                          ("surf_hi", "within D of x = L", "C3")):
                    ax[2, k].plot(turns, r[key], color=color, label=label)
            ax[2, k].set_ylabel("surface $f_l$")
            ax[2, k].set_xlabel("turns")
            ax[2, k].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("wrote", a.figure)


def cmd_cost(a):
    for path in a.runs:
        run = Run(path)
        c = run_cost(run, a.after)
        print(f"{run.label}: {c['particles']} particles; after t = {a.after:g} s: {c['simulated_s']:.4g} s simulated "
              f"in {c['steps']} steps, {c['wall_s']:.4g} s of stepping, {c['steps_per_s']:.4g} steps/s, "
              f"{c['particle_steps_per_s']:.4g} particle-steps/s, {c['wall_s_per_simulated_s']:.4g} s per simulated s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    d = sub.add_parser("drift")
    b = sub.add_parser("bands")
    c = sub.add_parser("cost")
    for p in (d, b, c):
        p.add_argument("runs", nargs="+")
    for p in (d, b):
        p.add_argument("--csv-dir")
        p.add_argument("--figure")
    d.add_argument("--smooth", type=float, default=0.1, help="running mean of u_x over this many D (0: none)")
    c.add_argument("--after", type=float, default=0.0, help="only the rows after this time (s): past the settling")
    b.add_argument("--threshold", type=float, default=0.2)
    b.add_argument("--bin", type=float, help="axial bin of the surface strip (m), default one large diameter")
    a = ap.parse_args(argv)
    {"drift": cmd_drift, "bands": cmd_bands, "cost": cmd_cost}[a.command](a)


if __name__ == "__main__":
    main()
