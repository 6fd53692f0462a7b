#!/usr/bin/python3
"""Figures of tumbler runs.

    /usr/bin/python3 analysis/figures.py RUN [RUN ...] [--out DIR] [--window T0 T1]
                                         [--only series,spacetime,...]

RUN: a run directory (with tumbler.h5) or an HDF5 file. PNGs go into the first
run's directory unless --out is given. Per-run figures (series, spacetime,
topview, crosssection, depth_profile, layer_maps, displacement, bed_section) are
made for every RUN: the first run's under their plain names, the others' prefixed with
their run name ("<name>_series.png"); iseg.png and field_profile.png overlay
all RUNs. A figure whose data a run lacks is skipped with a note.

Figures from the snapshots and series:
  series.png         kinetic energy, dynamic repose angle, surface/bed speed ratio vs time
  spacetime.png      f_large(x, t) (red: large, blue: small, centred on 0.5)
  iseg.png           I_seg(t), one curve per RUN
  topview.png        the free surface seen from above (last snapshot), particles by species
  crosssection.png   y-z cut (slab of 2 large diameters in the middle) and f_large(y, z)
  depth_profile.png  phi(z'), f_large(z') and the downhill velocity through the flowing
                     layer, in |y'| < half-width around the middle of the free surface,
                     averaged over the snapshots in --window (default: the last half)
Figures from the in-situ time-averaged fields (/fields, the scene's [fields] window):
  layer_maps.png     f_large and phi in the x-z' plane at y' = 0, with the free surface
                     (phi = 0.3) and the flowing-layer bottom (u_y' = 0)
  displacement.png   net displacement (dx, dz') after one loop through the averaged
                     velocity field, from start points on y' = 0: all, large, small
  field_profile.png  phi(z'), f_large(z') and u_y'(z') at y' = 0, one curve per RUN
                     (labelled with d_l/d_s); prints per RUN the max phi in the flowing
                     layer against phi of the bed in a band --below D0 D1 under it
  bed_section.png    the whole bed's cross-section seen from +x (as crosssection.png) on the
                     cylindrical lab-frame grid, averaged over x: f_large (cells with
                     phi < 0.05 blank), phi and the in-plane speed; shows the radial core
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import ListedColormap, Normalize  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import profiles as P  # noqa: E402
from tumbler_h5 import Run  # noqa: E402

FIGURES = ("series", "spacetime", "iseg", "topview", "crosssection", "depth_profile",
           "layer_maps", "displacement", "field_profile", "bed_section")
RED, BLUE = "#d62728", "#1f5fa8"           # large, small
CM = 100.0                                 # m -> cm

plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                     "legend.fontsize": 9, "figure.dpi": 100, "savefig.dpi": 150})


class Skip(Exception):
    """Not enough data for this figure."""


def note(msg: str) -> None:
    print(f"note: {msg}")


def species_colors(run: Run, species: np.ndarray) -> np.ndarray:
    """Red for the large species, blue for the others (a third species: grey)."""
    names = run.species_names
    cols = np.array([RED if i == run.large_species else BLUE for i in range(len(names))] or [BLUE])
    if len(names) > 2:
        order = np.argsort([run.species_diameter(i) for i in range(len(names))])
        cols[order[0]] = BLUE
        for i in order[1:-1]:
            cols[i] = "#999999"
    return cols[np.clip(species, 0, len(cols) - 1)]


def particle_weights(run: Run, radius, species):
    """Masses up to a constant (for the bed centroid)."""
    try:
        dens = np.array([run.species_density(i) for i in range(len(run.species_names))])
        return radius ** 3 * dens[species]
    except (KeyError, IndexError):
        return radius ** 3


def last_moving_snapshot(run: Run):
    """The last snapshot, provided it is not the initial state."""
    if not run.snapshots:
        raise Skip("no snapshots")
    info = run.snapshots[-1]
    if len(run.snapshots) < 2 or info.time <= 0:
        raise Skip(f"only the initial snapshot (t = {info.time:g} s)")
    return run.load_snapshot(info)


def window_snapshots(run: Run, window):
    snaps = run.snapshots
    if window is None:
        chosen = snaps[len(snaps) // 2:] if len(snaps) > 1 else []
    else:
        chosen = [s for s in snaps if window[0] <= s.time <= window[1]]
    chosen = [s for s in chosen if s.time > 0 or window is not None]
    if not chosen:
        raise Skip(f"no snapshot after t = 0 in the window "
                   f"({'last half' if window is None else f'{window[0]:g}..{window[1]:g} s'}; "
                   f"{len(snaps)} snapshots in the run)")
    return chosen


def draw_circles(ax, x, y, r, colors, lw=0.25, zorder=2, alpha=1.0):
    """Circles with radii in data units (aspect must be equal)."""
    ec = EllipseCollection(2 * r, 2 * r, np.zeros(len(r)), units="xy", offsets=np.column_stack([x, y]),
                           offset_transform=ax.transData, facecolors=colors, edgecolors="k",
                           linewidths=lw, zorder=zorder, alpha=alpha)
    ax.add_collection(ec)
    return ec


def species_legend(ax, run: Run, loc="upper right", anchor=None):
    from matplotlib.lines import Line2D
    handles = []
    for i, name in enumerate(run.species_names):
        col = species_colors(run, np.array([i]))[0]
        d = run.species_diameter(i) * 1000
        handles.append(Line2D([], [], ls="", marker="o", mfc=col, mec="k", mew=0.4, ms=8 if i == run.large_species else 5,
                              label=f"{name} ({d:g} mm)"))
    ax.legend(handles=handles, loc=loc, framealpha=0.9, bbox_to_anchor=anchor,
              borderaxespad=0.3 if anchor is None else 0.0)


# ---- series -------------------------------------------------------------------

def fig_series(run: Run, path: str):
    s = run.all_series()
    t = s.get("time")
    if t is None or len(t) < 2:
        raise Skip(f"{0 if t is None else len(t)} series rows")
    fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    late = t >= 0.5 * t[-1]

    ax = axes[0]
    ke = s["kinetic_energy"]
    ax.plot(t, ke, color="k", lw=1.2)
    if np.any(ke > 0) and ke[ke > 0].max() / max(ke[ke > 0].min(), 1e-300) > 30:
        ax.set_yscale("log")
        ax.set_ylim(bottom=ke[ke > 0].min() / 1.5)
        # label the 2, 5 minor ticks too when the axis spans few decades
        if np.log10(ke[ke > 0].max() / ke[ke > 0].min()) < 2.5:
            from matplotlib.ticker import LogFormatterSciNotation, LogLocator
            ax.yaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
            ax.yaxis.set_minor_formatter(LogFormatterSciNotation(labelOnlyBase=False, minor_thresholds=(10, 10)))
    ax.set_ylabel(f"kinetic energy ({run.series_units('kinetic_energy') or 'J'})")

    ax = axes[1]
    ang = s["repose_angle_deg"]
    ax.plot(t, ang, color="C0", lw=1.2)
    mean_late = float(np.mean(ang[late]))
    ax.axhline(mean_late, color="C0", ls=":", lw=1)
    ax.text(0.99, 0.05, f"mean over t ≥ {0.5 * t[-1]:.2g} s: {mean_late:.1f}°", transform=ax.transAxes,
            ha="right", va="bottom", color="C0")
    # the first rows (bed not yet settled) can be far off: keep the late range readable
    lo, hi = np.percentile(ang[late], [0, 100])
    pad = max(5.0, 0.3 * (hi - lo))
    ax.set_ylim(min(lo - pad, max(ang.min(), lo - 30)), max(hi + pad, min(ang.max(), hi + 30)))
    ax.set_ylabel("dynamic repose angle (°)")

    ax = axes[2]
    vs, vb = s["surface_speed"], s["bed_speed"]
    ok = vb > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(ok, vs / np.where(ok, vb, 1), np.nan)
    ax.plot(t, ratio, color="C3", lw=1.2)
    if np.nanmin(ratio) > 0 and np.nanmax(ratio) / np.nanmin(ratio) > 10:
        ax.set_yscale("log")
    ax.set_ylabel("surface / bed speed")
    ax.set_xlabel("time (s)")
    ax2 = ax.twinx()
    ax2.plot(t, vs * CM, color="0.5", lw=0.8, ls="--", label="surface speed")
    ax2.plot(t, vb * CM, color="0.5", lw=0.8, ls=":", label="bed speed")
    ax2.set_ylabel("speed (cm/s)", color="0.4")
    ax2.legend(loc="upper right", frameon=False)
    for a in axes:
        a.grid(alpha=0.3)
    axes[0].set_title(f"{run.label}: {run.attrs.get('n_particles', '?')} particles, "
                      f"D = {run.diameter * CM:g} cm, L = {run.length * CM:g} cm, {run.rpm:g} rpm")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# ---- space-time diagram ----------------------------------------------------------

def fig_spacetime(run: Run, path: str, frange=None):
    if not run.has_series("f_large"):
        raise Skip("no f_large series")
    t = run.series("time")
    f = run.series("f_large")
    if f.ndim != 2 or len(t) < 2:
        raise Skip(f"{len(t)} series rows")
    n_slices = f.shape[1]
    x_edges = np.linspace(0, run.length, n_slices + 1) * CM
    tm = 0.5 * (t[1:] + t[:-1])
    t_edges = np.concatenate([[t[0] - (tm[0] - t[0])], tm, [t[-1] + (t[-1] - tm[-1])]])
    if frange is None:
        dev = np.nanmax(np.abs(f[t > 0] - 0.5)) if np.any(t > 0) else np.nanmax(np.abs(f - 0.5))
        half = float(np.clip(np.ceil(dev * 20) / 20, 0.1, 0.5))
    else:
        half = float(frange)
    fig, ax = plt.subplots(figsize=(6.5, 6))
    m = ax.pcolormesh(x_edges, t_edges, f, cmap="RdBu_r", norm=Normalize(0.5 - half, 0.5 + half),
                      shading="flat")
    cb = fig.colorbar(m, ax=ax, pad=0.02)
    cb.set_label("f_large: volume fraction of large particles")
    ax.set_xlabel("axial position x (cm)")
    ax.set_ylabel("time (s)")
    ax.set_title(f"{run.label}: axial segregation ({n_slices} slices of {run.length / n_slices * 1000:.2g} mm)")
    ax.set_xlim(0, run.length * CM)
    ax.set_ylim(t_edges[0], t_edges[-1])
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# ---- I_seg overlay -------------------------------------------------------------

def fig_iseg(runs: list[Run], path: str):
    have = [r for r in runs if r.has_series("i_seg") and len(r.series("time")) >= 2]
    if not have:
        raise Skip("no run with at least 2 series rows")
    # the waviness of the mixed layer (its growth precedes the bands), where recorded
    wavy = [r for r in have if r.has_series("mixed_layer_amplitude")
            and np.nanmax(np.append(r.series("mixed_layer_amplitude"), 0.0)) > 0]   # a log axis needs a value
    fig, axes = plt.subplots(2 if wavy else 1, 1, figsize=(7, 7.5 if wavy else 4.5), sharex=True, squeeze=False)
    ax = axes[0, 0]
    labels = [r.label for r in have]
    if len(set(labels)) < len(labels):              # same directory names: use more of the path
        labels = [os.path.relpath(r.dir) for r in have]
    for k, (r, lab) in enumerate(zip(have, labels)):
        sp = sorted(r.species_diameter(i) for i in range(len(r.species_names)))
        extra = f" (d_l/d_s = {sp[-1] / sp[0]:.3g})" if len(sp) >= 2 and len(have) > 1 else ""
        ax.plot(r.series("time"), r.series("i_seg"), lw=1.4, color=f"C{k}", label=lab + extra)
        if r in wavy:
            amp = r.series("mixed_layer_amplitude")
            axes[1, 0].plot(r.series("time"), np.where(amp > 0, amp, np.nan) * 1000, lw=1.2, color=f"C{k}")
    ax.set_ylabel("segregation index I_seg")
    ax.set_ylim(bottom=0)
    ax.legend(loc="best")
    ax.set_title("axial segregation index" + (" and the waviness of the mixed layer" if wavy else ""))
    if wavy:
        ax = axes[1, 0]
        ax.set_yscale("log")
        ax.set_ylabel("mixed-layer waviness amplitude (mm)")
    axes[-1, 0].set_xlabel("time (s)")
    for a in axes[:, 0]:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# ---- top view -----------------------------------------------------------------------

def fig_topview(run: Run, path: str):
    s = last_moving_snapshot(run)
    pos, rad, sp = s["position"], s["radius"], s["species"].astype(int)
    L, R, dl = run.length, run.radius, run.d_large
    p = pos.copy()
    p[:, 0] = np.mod(p[:, 0], L)
    frame = P.surface_frame(p, particle_weights(run, rad, sp))
    loc = frame.to_local(p)
    x, yd, h = loc[:, 0], loc[:, 1], loc[:, 2]
    top = P.top_layer_mask(x, yd, h, rad, depth=2 * dl, tile=2 * dl)
    x, yd, h, r, sp_t = x[top], yd[top], h[top], rad[top], sp[top]
    # periodic images across x = 0 and x = L
    lo, hi = x < r, x > L - r
    x = np.concatenate([x, x[lo] + L, x[hi] - L])
    yd, h, r, sp_t = (np.concatenate([a, a[lo], a[hi]]) for a in (yd, h, r, sp_t))
    order = np.argsort(h + r)                 # highest drawn last
    up = -yd                                  # up the slope is up the page
    hs = float(np.percentile((loc[:, 2] + rad)[top], 50))
    chord = np.sqrt(max(R * R - hs * hs, 0.0))
    height = 2 * (chord + 0.5 * dl)                         # extent along the slope
    # a long tumbler is cut into strips stacked top to bottom (x continues in the next strip)
    n_rows = int(max(1, np.ceil(L / height / 4.0)))
    seg = L / n_rows
    aspect = height / seg                                   # height / width of one strip
    w = float(np.clip(8.0 / (aspect * n_rows), 3.5, 15.0))  # axes width (inches)
    h_row = w * aspect
    if h_row * n_rows > 9.0:
        h_row = 9.0 / n_rows
        w = h_row / aspect
    fig, axes = plt.subplots(n_rows, 1, figsize=(w + 3.0, h_row * n_rows + 1.3 + 0.5 * (n_rows - 1)),
                             squeeze=False)
    axes = axes[:, 0]
    # small circles: thinner edges
    px_per_m = w * 150 / seg
    lw = 0.2 if run.d_small * px_per_m > 12 else 0.05
    for i, ax in enumerate(axes):
        x0, x1 = i * seg, (i + 1) * seg
        sel = (x[order] > x0 - 2 * dl) & (x[order] < x1 + 2 * dl)
        o = order[sel]
        draw_circles(ax, x[o] * CM, up[o] * CM, r[o] * CM, species_colors(run, sp_t[o]), lw=lw)
        for yy in (-chord, chord):
            ax.axhline(yy * CM, color="0.4", ls="--", lw=0.8)
        ax.set_xlim(x0 * CM, x1 * CM)
        ax.set_ylim(-0.5 * height * CM, 0.5 * height * CM)
        ax.set_aspect("equal")
        ax.set_ylabel("up-slope (cm)" if n_rows > 1 else "up the slope from the middle of the surface (cm)")
    axes[-1].set_xlabel("axial position x (cm)")
    ax = axes[0]
    ax.annotate("", xy=(1.04, 0.2), xytext=(1.04, 0.8), xycoords="axes fraction",
                arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.text(1.06, 0.5, "downhill", rotation=90, transform=ax.transAxes, va="center", ha="left")
    ax.set_title(f"{run.label}: free surface from above, t = {s['time']:.2f} s\n"
                 f"(top {2:g} large diameters; surface at {frame.angle_deg:.1f}°; dashed: wall)", fontsize=10)
    species_legend(axes[-1], run, loc="lower left", anchor=(1.02, 0.0))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# ---- cross-section --------------------------------------------------------------------

def fig_crosssection(run: Run, path: str, window=None):
    s = last_moving_snapshot(run)
    pos, rad, sp = s["position"], s["radius"], s["species"].astype(int)
    L, R, dl = run.length, run.radius, run.d_large
    x = np.mod(pos[:, 0], L)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.8))

    # left: slab of thickness 2 d_large around the middle of the length
    ax = axes[0]
    dx = np.abs(x - 0.5 * L)
    sel = dx < dl
    order = np.argsort(-dx[sel])              # nearest the mid-plane drawn last
    y, z, r, spp = pos[sel, 1][order], pos[sel, 2][order], rad[sel][order], sp[sel][order]
    draw_circles(ax, y * CM, z * CM, r * CM, species_colors(run, spp), lw=0.25)
    frame = P.surface_frame(np.column_stack([x, pos[:, 1:]]), particle_weights(run, rad, sp))
    decorate_section(ax, run, frame, np.column_stack([x, pos[:, 1:]]), rad)
    ax.set_title(f"slab |x - L/2| < {dl * 1000:g} mm, t = {s['time']:.2f} s")
    species_legend(ax, run, loc="lower left")

    # right: f_large(y, z) over the whole length, averaged over the window's snapshots
    ax = axes[1]
    try:
        snaps = window_snapshots(run, window)
    except Skip:
        snaps = [run.snapshots[-1]]
    nb = max(10, int(round(2 * R / (1.5 * run.d_small))))
    edges = np.linspace(-R, R, nb + 1)
    vol_l = np.zeros((nb, nb))
    vol = np.zeros((nb, nb))
    for info in snaps:
        d = run.load_snapshot(info)
        v = d["radius"] ** 3
        big = d["species"] == run.large_species
        h_all, _, _ = np.histogram2d(d["position"][:, 1], d["position"][:, 2], [edges, edges], weights=v)
        h_l, _, _ = np.histogram2d(d["position"][big, 1], d["position"][big, 2], [edges, edges], weights=v[big])
        vol += h_all
        vol_l += h_l
    cell_v = (edges[1] - edges[0]) ** 2 * L * len(snaps) * 3 / (4 * np.pi)      # so that vol/cell_v ~ phi
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(vol / cell_v > 0.1, vol_l / vol, np.nan)
    m = ax.pcolormesh(edges * CM, edges * CM, f.T, cmap="RdBu_r", norm=Normalize(0, 1))
    cb = fig.colorbar(m, ax=ax, pad=0.02, shrink=0.9)
    cb.set_label("f_large (volume fraction of large)")
    decorate_section(ax, run, frame, None, None)
    tw = f"{snaps[0].time:.2f}-{snaps[-1].time:.2f} s" if len(snaps) > 1 else f"t = {snaps[0].time:.2f} s"
    ax.set_title(f"f_large over the whole length, {len(snaps)} snapshot(s) {tw}")
    fig.suptitle(f"{run.label}: cross-section seen from +x (rotation about +x)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def decorate_section(ax, run: Run, frame, pos, rad, radius=None):
    R = run.radius if radius is None else radius
    ax.add_patch(Circle((0, 0), R * CM, fill=False, lw=1.8, color="k", zorder=3))
    if pos is not None:
        hs = float(np.max(frame.to_local(pos)[:, 2] + rad))
        # free-surface line: through hs * e_up, along e_down
        c = np.sqrt(max(R * R - hs * hs, 0))
        p0 = hs * frame.e_up + c * frame.e_down
        p1 = hs * frame.e_up - c * frame.e_down
        ax.plot([p0[1] * CM, p1[1] * CM], [p0[2] * CM, p1[2] * CM], color="0.3", ls="--", lw=0.9, zorder=3)
        ax.text(0.98, 0.02, f"free surface at {frame.angle_deg:.1f}°\n(normal through the bed centroid)",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=9)
    # rotation direction: positive rpm is counter-clockwise seen from +x (y right, z up)
    sgn = 1 if run.rpm >= 0 else -1
    a0, a1 = np.radians(100), np.radians(140)
    if sgn < 0:
        a0, a1 = a1, a0
    rr = 1.07 * R * CM
    ax.add_patch(FancyArrowPatch((rr * np.cos(a0), rr * np.sin(a0)), (rr * np.cos(a1), rr * np.sin(a1)),
                                 connectionstyle=f"arc3,rad={0.2 * sgn}", arrowstyle="->", mutation_scale=14,
                                 lw=1.4, color="k"))
    ax.annotate("g", xy=(1.05 * R * CM, 0.62 * R * CM), xytext=(1.05 * R * CM, 1.0 * R * CM),
                arrowprops=dict(arrowstyle="->", lw=1.4), ha="center", va="bottom")
    lim = 1.15 * R * CM
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("y (cm)")
    ax.set_ylabel("z (cm)")


# ---- depth profile --------------------------------------------------------------------

def compute_depth_profile(run: Run, window=None, dz=None, half_width=0.005):
    snaps = window_snapshots(run, window)
    dz = dz or run.d_small / 8
    n_species = len(run.species_names) or 2
    dens = [run.species_density(i) for i in range(n_species)]
    dp = P.depth_profile((run.load_snapshot(s) for s in snaps), cyl_radius=run.radius, length=run.length,
                         half_width=half_width, dz=dz, z_below=run.radius, z_above=2 * run.d_large,
                         n_species=n_species, densities=dens)
    if dp is None:
        raise Skip("no free surface found (phi never reaches 0.3)")
    return dp, snaps


def fig_depth_profile(run: Run, path: str, window=None, dz=None, half_width=0.005):
    dp, snaps = compute_depth_profile(run, window, dz, half_width)
    z = dp.z * CM
    bottom = -(run.radius - float(np.mean(dp.surface_heights)))       # the wall below the middle of the surface
    fl = dp.fraction(run.large_species)
    fig, axes = plt.subplots(1, 3, figsize=(11, 6.2), sharey=True)
    ax = axes[0]
    ax.fill_betweenx(z, dp.phi - dp.phi_std, dp.phi + dp.phi_std, color="0.8", lw=0,
                     label="± std between snapshots" if len(dp.times) > 1 else None)
    ax.plot(dp.phi, z, color="k", lw=1.2, label="all")
    for i in range(len(run.species_names)):
        col = species_colors(run, np.array([i]))[0]
        ax.plot(dp.phi_species[i], z, color=col, lw=0.9, label=run.species_names[i])
    ax.axvline(0.3, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("solid volume fraction φ")
    ax.set_ylabel("z' normal to the free surface (cm)")
    ax.set_xlim(0, max(0.8, float(np.nanmax(dp.phi + dp.phi_std)) * 1.05))
    ax.legend(loc="upper right", fontsize=8)

    ax = axes[1]
    ax.plot(fl, z, color=RED, lw=1.2)
    ax.axvline(0.5, color="0.5", ls=":", lw=0.8)
    ax.set_xlim(0, 1)
    ax.set_xlabel("f_large = φ_large / φ")

    ax = axes[2]
    delta = None
    if dp.velocity is not None:
        v = np.where(dp.phi > 0.01, dp.velocity[1], np.nan) * CM     # not in the dilute saltation above
        ax.plot(v, z, color="C2", lw=1.2)
        ax.axvline(0, color="0.5", ls=":", lw=0.8)
        # flowing layer: from the surface down to where the downhill velocity changes sign
        good = (dp.phi > 0.3) & np.isfinite(v)
        below = np.where(good & (z < 0) & (v <= 0))[0]
        if len(below):
            k = below[-1]
            delta = -z[k]
            for a in axes:
                a.axhline(-delta, color="C2", ls="--", lw=0.8)
            ax.text(0.98, -delta, f"flowing layer\n{delta:.2f} cm", transform=ax.get_yaxis_transform(),
                    ha="right", va="bottom", color="C2", fontsize=9)
    ax.set_xlabel("downhill velocity u_y' (cm/s)")
    for a in axes:
        a.axhline(0, color="k", lw=0.6)
        a.grid(alpha=0.3)
    dense = np.where(dp.phi > 0.005)[0]
    top = min(dp.edges[-1], dp.z[dense[-1]] + 0.5 * run.d_small) if len(dense) else dp.edges[-1]
    axes[0].set_ylim(bottom * CM, top * CM)
    tw = f"{dp.times[0]:.2f}-{dp.times[-1]:.2f} s" if len(dp.times) > 1 else f"t = {dp.times[0]:.2f} s"
    fig.suptitle(f"{run.label}: depth profile at the middle of the free surface (|y'| < {half_width * CM:g} cm), "
                 f"{len(dp.times)} snapshots {tw}, bins {(dp.edges[1] - dp.edges[0]) * 1000:.2g} mm\n"
                 f"surface angle {np.mean(dp.angles_deg):.1f}°, z' = 0 where φ = 0.3", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return dp, delta


# ---- in-situ fields (/fields) ----------------------------------------------------------
# Written by the simulator, averaged over every step's particles in its [fields] window,
# so these need no snapshots. z' = 0 at the free surface, y' = 0 at the middle of the chord.

MIXED = (0.4, 0.85)        # f_large range taken as the mixed layer
BELOW = (0.010, 0.005)     # reference band of the bed: this far (m) below the flowing-layer bottom
DILUTE = 0.01              # phi under which f_large and velocities are too noisy to draw (a few grains)


def run_fields(run: Run):
    if not run.has_fields:
        raise Skip("no /fields group (the scene has no [fields] window)")
    F = run.load_fields()
    if F.n_samples == 0:
        raise Skip("/fields has no samples (the run ended before the [fields] window)")
    return F


def size_ratio_label(run: Run) -> str:
    sp = sorted(run.species_diameter(i) for i in range(len(run.species_names))) if run.scene else []
    return f"d_l/d_s = {sp[-1] / sp[0]:.3g}" if len(sp) >= 2 and sp[0] > 0 else ""


def cell_edges(c: np.ndarray, h: float) -> np.ndarray:
    h = h if np.isfinite(h) and h > 0 else (float(np.diff(c).mean()) if len(c) > 1 else 1.0)
    return np.concatenate([c - 0.5 * h, [c[-1] + 0.5 * h]])


def field_zlim(F, lo=-0.04, hi=0.005):
    """z' range (m): [-4 cm, +5 mm] clipped to the cells holding grains (plus one cell)."""
    z, dz = F.z_normal, F.attrs.get("dz", 0.0)
    with np.errstate(invalid="ignore"):
        dense = np.where(np.nanmax(np.nan_to_num(F["map_phi"]), axis=0) > DILUTE)[0]
    if len(dense):
        lo, hi = max(lo, z[dense[0]] - dz), min(hi, z[dense[-1]] + dz)
    for zz in (F.surface_z, F.flow_bottom_z):         # keep the markers in view
        if np.isfinite(zz):
            lo, hi = min(lo, zz - 2 * dz), max(hi, zz + 2 * dz)
    return lo, hi


def periodic_columns(x, a, period):
    """Maps padded by one column at each end (x is periodic) so contours reach x = 0 and L."""
    xp = np.concatenate([[x[-1] - period], x, [x[0] + period]])
    return xp, np.concatenate([a[-1:], a, a[:1]], axis=0)


def mark_layer(ax, F, lw=0.9, color_surface="k", color_bottom="m"):
    """Horizontal lines at the surface and the flowing-layer bottom of the depth profile."""
    if np.isfinite(F.surface_z):
        ax.axhline(F.surface_z * CM, color=color_surface, ls=":", lw=lw)
    if np.isfinite(F.flow_bottom_z):
        ax.axhline(F.flow_bottom_z * CM, color=color_bottom, ls="--", lw=lw)


def layer_handles(F, contours=True):
    from matplotlib.lines import Line2D
    h = []
    if contours:
        h.append(Line2D([], [], color="k", lw=1.3, label="φ = 0.3 contour (free surface)"))
    def at(z):
        return f"{z * CM:.2f} cm" if np.isfinite(z) else "not found"
    h.append(Line2D([], [], color="k", ls=":", lw=0.9, label=f"surface_z {at(F.surface_z)} (depth profile)"))
    if contours:
        h.append(Line2D([], [], color="m", lw=1.3, label="u_y' = 0 contour at y' = 0"))
    h.append(Line2D([], [], color="m", ls="--", lw=0.9,
                    label=f"flowing-layer bottom {at(F.flow_bottom_z)} (profile u_y' = 0)"))
    return h


def window_text(F) -> str:
    return f"averaged t = {F.t_start:.2f}-{F.t_end:.2f} s, {F.n_samples} samples"


def fig_layer_maps(run: Run, path: str):
    F = run_fields(run)
    x, z = F.x, F.z_normal
    xe, ze = cell_edges(x, F.attrs.get("dx", np.nan)) * CM, cell_edges(z, F.attrs.get("dz", np.nan)) * CM
    phi = F["map_phi"]
    fl = np.where(np.nan_to_num(phi) >= DILUTE, F["map_f_large"], np.nan)
    u = F.map_velocity(1)
    period = run.length if run.scene else len(x) * F.attrs.get("dx", 1.0)
    xp, phi_p = periodic_columns(x, np.nan_to_num(phi), period)
    _, u_p = periodic_columns(x, u, period)
    u_p = np.ma.masked_where(~(phi_p >= 0.3) | ~np.isfinite(u_p), u_p)     # the bed and the layer only
    # the surface contour above the layer bottom (or the middle of the bed): phi also
    # falls through 0.3 at the wall
    zlo, zhi = field_zlim(F)
    upper = z > (F.flow_bottom_z if np.isfinite(F.flow_bottom_z) else 0.5 * (zlo + zhi))
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.6), sharey=True)
    with np.errstate(invalid="ignore"):
        phi_top = max(0.7, float(np.nanmax(phi)) if np.any(np.isfinite(phi)) else 0.0)
    panels = [(fl, "RdBu_r", Normalize(0, 1), "f_large (volume fraction of large)"),
              (phi, "viridis", Normalize(0, phi_top), "solid volume fraction φ")]
    for ax, (a, cmap, norm, lab) in zip(axes, panels):
        m = ax.pcolormesh(xe, ze, a.T, cmap=cmap, norm=norm, shading="flat")
        fig.colorbar(m, ax=ax, pad=0.02).set_label(lab)
        ax.contour(xp * CM, z[upper] * CM, phi_p[:, upper].T, levels=[0.3], colors="k", linewidths=1.3)
        if u_p.count() and np.nanmin(u_p) < 0 < np.nanmax(u_p):
            ax.contour(xp * CM, z * CM, u_p.T, levels=[0.0], colors="m", linewidths=1.3)
        mark_layer(ax, F)
        ax.set_xlim(xe[0], xe[-1])
        ax.set_xlabel("axial position x (cm)")
    axes[0].set_ylabel("z' normal to the free surface (cm)")
    axes[0].set_ylim(zlo * CM, zhi * CM)
    axes[0].set_title("large-particle fraction f_large")
    axes[1].set_title("solid volume fraction φ")
    fig.legend(handles=layer_handles(F), loc="lower center", ncol=2, frameon=False)
    fig.suptitle(f"{run.label}: x-z' maps at y' = 0 (cells {F.attrs.get('dx', 0) * CM:.2g} cm x "
                 f"{F.attrs.get('dz', 0) * 1000:.2g} mm, {F.attrs.get('dy', 0) * CM:.2g} cm along the slope), "
                 f"{window_text(F)}", fontsize=10)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(path)
    plt.close(fig)


def nice_number(v: float) -> float:
    """The nearest (in log) of 1, 2, 5 times a power of ten."""
    e = np.floor(np.log10(v))
    cands = np.array([1, 2, 5, 10]) * 10 ** e
    return float(cands[np.argmin(np.abs(np.log(cands / v)))])


def fig_displacement(run: Run, path: str):
    F = run_fields(run)
    if "displacement_start" not in F or F["displacement_start"].size == 0:
        raise Skip("no displacement start points (no cell with phi >= 0.3 on y' = 0)")
    start = F["displacement_start"].reshape(-1, 2)
    w_l, w_s = F["weight_large"], F["weight_small"]
    sets = [("all particles", F["displacement"], w_l + w_s, "φ", "viridis", "loop time (s)"),
            ("large", F["displacement_large"], w_l, "f_l φ", "Reds", "weight f_large φ at the start"),
            ("small", F["displacement_small"], w_s, "f_s φ", "Blues", "weight f_small φ at the start")]
    # one magnification for the three panels, so that arrow lengths compare: the longest
    # arrows (95th percentile) about the spacing of the start points (no overlap)
    lengths = np.concatenate([np.hypot(d[:, 0], d[:, 1]) for _, d, *_ in sets])
    lengths = lengths[np.isfinite(lengths) & (lengths > 0)]
    if not len(lengths):
        raise Skip("no closed loop in the displacement maps")
    spacing = [np.diff(np.unique(start[:, k])) for k in (0, 1)]
    spacing = np.concatenate([s[s > 1e-9] for s in spacing])
    spacing = float(spacing.min()) if len(spacing) else float(np.ptp(start[:, 1]) or 0.01)
    mag = nice_number(spacing / np.percentile(lengths, 95))
    key = nice_number(np.percentile(lengths, 95))                        # m
    lo, hi = field_zlim(F)
    lo, hi = min(lo, start[:, 1].min() - spacing), max(hi, start[:, 1].max() + spacing)
    x0 = 0.0
    x1 = run.length if run.scene else float(start[:, 0].max() + 0.5 * F.attrs.get("dx", spacing))
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.8), sharey=True)
    q = None
    for ax, (name, d, w, wname, cmap, clab) in zip(axes, sets):
        ok = np.all(np.isfinite(d), axis=1)
        c = d[ok, 2] if name == "all particles" else w[ok]
        if name == "all particles":
            norm = Normalize(np.nanmin(c), np.nanmax(c)) if ok.any() else None
        else:      # weight 0 drawn pale but visible
            norm = Normalize(0, max(float(np.max(w, initial=0)), 1e-9))
            cmap = ListedColormap(plt.get_cmap(cmap)(np.linspace(0.2, 1, 256)))
        ax.plot(start[:, 0] * CM, start[:, 1] * CM, ".", color="0.6", ms=2, zorder=1)
        if (~ok).any():
            ax.plot(start[~ok, 0] * CM, start[~ok, 1] * CM, "x", color="0.3", ms=5, mew=0.8, zorder=2)
        if ok.any():
            q = ax.quiver(start[ok, 0] * CM, start[ok, 1] * CM, d[ok, 0] * CM * mag, d[ok, 1] * CM * mag, c,
                          cmap=cmap, norm=norm, angles="xy", scale_units="xy", scale=1, width=0.008,
                          zorder=3)
            fig.colorbar(q, ax=ax, pad=0.02).set_label(clab)
            ww = w[ok]
            if ww.sum() > 0:
                mx, mz = (float(np.sum(ww * d[ok, k]) / ww.sum()) for k in (0, 1))
                mean = f"mean (dx, dz') = ({mx * 1000:+.2f}, {mz * 1000:+.2f}) mm, weight {wname}"
            else:
                mean = "weights all 0"
            stats = (f"{ok.sum()} loops drawn, {(~ok).sum()} not closed (x, not drawn), "
                     f"loop time {np.mean(d[ok, 2]):.2f} s\n{mean}")
        else:
            stats = f"no closed loop ({len(d)} start points)"
        mark_layer(ax, F)
        ax.set_title(f"{name}: {stats}", loc="left", fontsize=8.5)
        ax.set_xlim(x0 * CM, x1 * CM)
        ax.set_xlabel("axial position x (cm)")
    axes[0].set_ylim(lo * CM, hi * CM)
    axes[0].set_ylabel("z' of the start point on y' = 0 (cm)")
    fig.legend(handles=layer_handles(F, contours=False), loc="lower center", ncol=2, frameon=False)
    if q is not None:
        axes[-1].quiverkey(q, 0.93, 0.03, key * CM * mag, f"{key * 1000:g} mm (true length)", labelpos="W",
                           coordinates="figure", color="k")
    fig.suptitle(f"{run.label}: displacement (dx, dz') after one loop through the averaged velocity field, "
                 f"arrows magnified x{mag:g}; {window_text(F)}", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path)
    plt.close(fig)


def field_summary(F, below=BELOW) -> dict:
    """phi in the flowing layer (flow_bottom_z..surface_z) of the depth profile against the
    bed just below it, in z' = flow_bottom_z - below[0] .. flow_bottom_z - below[1]. The
    band is fixed in metres (the same region for every size ratio), starts 5 mm under the
    layer (past the creep, 2.5 small diameters) and spans 5 mm (several layering periods)."""
    z, phi = F.z_normal, F["profile_phi"]
    top, bot = F.surface_z, F.flow_bottom_z
    out = dict(surface=top, bottom=bot, band=(bot - below[0], bot - below[1]), z_max=np.nan, phi_max=np.nan,
               phi_layer=np.nan, phi_below=np.nan, ratio=np.nan)
    if not (np.isfinite(top) and np.isfinite(bot)):
        return out
    layer = (z >= bot) & (z <= top) & np.isfinite(phi)
    if layer.any():
        k = np.where(layer)[0][np.argmax(phi[layer])]
        out.update(z_max=float(z[k]), phi_max=float(phi[k]), phi_layer=float(np.mean(phi[layer])))
    band = (z >= out["band"][0]) & (z <= out["band"][1]) & (phi >= 0.3)    # not the wall
    if band.any():
        out["phi_below"] = float(np.mean(phi[band]))
    if out["phi_below"] > 0:
        out["ratio"] = out["phi_max"] / out["phi_below"]
    # the paper's comparison: the mixed layer (its phi peaks near f_l = 0.72)
    # against the pure small layer flowing under it (f_l < 0.1, same flow)
    fl = F["profile_f_large"]
    out.update(z_mixed=np.nan, phi_mixed=np.nan, fl_mixed=np.nan, phi_small=np.nan, phi_trough=np.nan,
               mixed_ratio=np.nan)
    mixed = layer & (phi >= 0.3) & (fl >= MIXED[0]) & (fl <= MIXED[1])
    if mixed.any():
        k = np.where(mixed)[0][np.argmax(phi[mixed])]
        out.update(z_mixed=float(z[k]), phi_mixed=float(phi[k]), fl_mixed=float(fl[k]))
        small = layer & (fl < 0.1) & (z < z[k])
        if small.any():
            out["phi_small"] = float(np.mean(phi[small]))
            between = layer & (z < z[k]) & (z >= z[small].max())
            out["phi_trough"] = float(np.min(phi[between]))
            out["mixed_ratio"] = out["phi_mixed"] / out["phi_small"]
    return out


def summary_line(run: Run, s: dict) -> str:
    lab = size_ratio_label(run)
    name = f"field_profile {run.label}{f' ({lab})' if lab else ''}"
    if not (np.isfinite(s["surface"]) and np.isfinite(s["bottom"])):
        return (f"{name}: no flowing layer found (surface_z = {s['surface']:.4g} m, "
                f"flow_bottom_z = {s['bottom']:.4g} m)")
    return (f"{name}: flowing layer z' = {s['bottom'] * CM:.2f}.."
            f"{s['surface'] * CM:.2f} cm: phi max {s['phi_max']:.3f} at z' = {s['z_max'] * CM:.2f} cm "
            f"(layer mean {s['phi_layer']:.3f}); bed below, z' = {s['band'][0] * CM:.2f}..{s['band'][1] * CM:.2f} cm: "
            f"phi {s['phi_below']:.3f}; max/below = {s['ratio']:.3f} (excess {100 * (s['ratio'] - 1):+.1f} %); "
            f"mixed layer ({MIXED[0]:g} <= f_l <= {MIXED[1]:g}): phi max {s['phi_mixed']:.3f} at z' = "
            f"{s['z_mixed'] * CM:.2f} cm (f_l {s['fl_mixed']:.2f}); small layer in the flow (f_l < 0.1): phi "
            f"{s['phi_small']:.3f} (lowest {s['phi_trough']:.3f} between them); mixed/small = {s['mixed_ratio']:.3f}")


def fig_field_profile(runs: list[Run], path: str, below=BELOW):
    have = []
    for r in runs:
        try:
            have.append((r, run_fields(r)))
        except Skip as e:
            note(f"field_profile: {r.label} left out: {e}")
    if not have:
        raise Skip("no run with /fields")
    from matplotlib.lines import Line2D
    fig, axes = plt.subplots(1, 3, figsize=(12, 6.4), sharey=True)
    lines, lo, hi = [], 0.0, 0.0
    labels = [r.label for r, _ in have]
    if len(set(labels)) < len(labels):
        labels = [os.path.relpath(r.dir) for r, _ in have]
    for k, ((r, F), lab) in enumerate(zip(have, labels)):
        col = f"C{k}"
        z = F.z_normal * CM
        phi = F["profile_phi"]
        dense = np.nan_to_num(phi) >= DILUTE
        s = field_summary(F, below)
        lines.append(summary_line(r, s))
        rl = size_ratio_label(r)
        axes[0].plot(phi, z, color=col, lw=1.3, label=f"{lab} ({rl})" if rl else lab)
        axes[1].plot(np.where(dense, F["profile_f_large"], np.nan), z, color=col, lw=1.3)
        axes[2].plot(np.where(dense, F["profile_v_down"], np.nan) * CM, z, color=col, lw=1.3)
        if np.isfinite(s["phi_max"]):
            axes[0].plot(s["phi_max"], s["z_max"] * CM, "o", mfc="none", mec=col, ms=7)
        if np.isfinite(s["phi_below"]):
            axes[0].axhspan(s["band"][0] * CM, s["band"][1] * CM, color=col, alpha=0.12, lw=0)
            axes[0].plot([s["phi_below"]] * 2, np.array(s["band"]) * CM, color=col, lw=3, alpha=0.6)
        for a in axes:
            mark_layer(a, F, color_surface=col, color_bottom=col)
        zl = field_zlim(F)
        lo, hi = (zl if k == 0 else (min(lo, zl[0]), max(hi, zl[1])))
        tw = f"t = {F.t_start:.2f}-{F.t_end:.2f} s, {F.n_samples} samples"
        axes[2].text(0.98, 0.02 + 0.05 * k, f"{lab}: {tw}", color=col, transform=axes[2].transAxes,
                     ha="right", va="bottom", fontsize=8)
    ax = axes[0]
    ax.axvline(0.3, color="0.5", ls=":", lw=0.8)
    ax.set_xlim(0, 0.8)
    ax.set_xlabel("solid volume fraction φ")
    ax.set_ylabel("z' normal to the free surface (cm)")
    ax.set_ylim(lo * CM, hi * CM)
    leg = ax.legend(loc="upper right", fontsize=8, title="run")
    ax.add_artist(leg)
    ax.legend(handles=[Line2D([], [], color="0.3", ls=":", lw=0.9, label="free surface (φ = 0.3)"),
                       Line2D([], [], color="0.3", ls="--", lw=0.9, label="flowing-layer bottom (u_y' = 0)"),
                       Line2D([], [], ls="", marker="o", mfc="none", mec="0.3", label="max φ in the layer"),
                       Line2D([], [], color="0.3", lw=3, alpha=0.6,
                              label=f"bed {below[1] * 1000:g}-{below[0] * 1000:g} mm below the layer")],
              loc="lower left", fontsize=8)
    axes[1].axvline(0.5, color="0.5", ls=":", lw=0.8)
    axes[1].set_xlim(0, 1)
    axes[1].set_xlabel("f_large = φ_large / φ")
    axes[2].axvline(0, color="0.5", ls=":", lw=0.8)
    axes[2].set_xlabel("downhill velocity u_y' (cm/s)")
    for a in axes:
        a.grid(alpha=0.3)
    dy = have[0][1].attrs.get("dy", np.nan)
    fig.suptitle(f"depth profiles from the in-situ fields: slab of {dy * CM:.2g} cm around y' = 0, "
                 f"averaged over x", fontsize=11)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return lines


# ---- bed cross-section from the cylindrical grid ------------------------------------------
# /fields also holds a lab-frame grid (x, r, theta) over the whole bed; its x-averaged
# sections show the bed as crosssection.png does (seen from +x, y right, z up), but
# averaged over every step of the window instead of a few snapshots.

SECTION_EMPTY = 0.05       # phi under which a section cell's f_large and speed are left blank


def fig_bed_section(run: Run, path: str):
    F = run_fields(run)
    if not F.has_section:
        raise Skip("/fields has no section_f_large (a run from before the cylindrical grid)")
    ye, ze = (a * CM for a in F.section_corners())
    yc, zc = (a * CM for a in F.section_centres())
    phi = F["section_phi"]
    dense = np.nan_to_num(phi) >= SECTION_EMPTY
    fl = np.where(dense, F["section_f_large"], np.nan)
    R = run.radius if run.scene else float(F.cyl_r[-1] + 0.5 * F.dr)
    with np.errstate(invalid="ignore"):
        phi_top = max(0.7, float(np.nanmax(phi)) if np.any(np.isfinite(phi)) else 0.0)
        dev = float(np.nanmax(np.abs(fl - 0.5))) if dense.any() else 0.1
    half = float(np.clip(np.ceil(dev * 20) / 20, 0.1, 0.5))
    panels = [(fl, "RdBu_r", Normalize(0.5 - half, 0.5 + half), "f_large (volume fraction of large)",
               f"large-particle fraction f_large (blank: φ < {SECTION_EMPTY:g})"),
              (np.where(np.nan_to_num(phi) > 0, phi, np.nan), "viridis", Normalize(0, phi_top),
               "solid volume fraction φ", "solid volume fraction φ")]
    if "cyl_velocity" in F:
        speed = np.where(dense, F.section_speed(), np.nan) * CM
        top = float(np.nanpercentile(speed, 99)) if np.any(np.isfinite(speed)) else 1.0
        panels.append((speed, "magma_r", Normalize(0, max(top, 1e-6)), "in-plane speed (cm/s)",
                       "mean speed √(u_r² + u_θ²) in the section"))
    # free surface: phi = 0.3, away from the outermost ring (grains cannot fill it at the wall)
    inner = np.where(F.cyl_r[:, None] < R - F.dr, np.nan_to_num(phi), np.nan)
    surface = bool(np.nanmax(inner, initial=0) > 0.3)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.3 * len(panels), 5.6))
    for ax, (a, cmap, norm, clab, title) in zip(axes, panels):
        m = ax.pcolormesh(ye, ze, np.ma.masked_invalid(a), cmap=cmap, norm=norm, shading="flat")
        cb = fig.colorbar(m, ax=ax, pad=0.02, shrink=0.85,
                          extend="both" if cmap == "RdBu_r" and half < 0.5 else "neither")
        cb.set_label(clab)
        if surface:
            ax.contour(yc, zc, np.ma.masked_invalid(inner), levels=[0.3], colors="k", linewidths=1.1)
        decorate_section(ax, run, None, None, None, radius=R)
        ax.set_title(title, fontsize=10)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color="k", lw=1.8, label=f"drum wall (D = {2 * R * CM:.3g} cm)")]
    if surface:
        handles.insert(0, Line2D([], [], color="k", lw=1.1, label="φ = 0.3 (free surface)"))
    fig.legend(handles=handles, loc="lower center", ncol=2, frameon=False)
    fig.suptitle(f"{run.label}: bed cross-section seen from +x (rotation about +x), averaged over x "
                 f"(cells {F.dr * 1000:.2g} mm x {np.degrees(F.dtheta):.3g}°), {window_text(F)}", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path)
    plt.close(fig)


# ---- driver ------------------------------------------------------------------------------

def summary_depth(dp, delta, run: Run):
    z = dp.z
    fl = dp.fraction(run.large_species)
    def mean_in(a, lo, hi):
        m = (z >= lo) & (z < hi) & np.isfinite(a)
        return float(np.mean(a[m])) if m.any() else float("nan")
    d = run.d_large
    lines = [f"  depth profile ({len(dp.times)} snapshots): phi max {np.nanmax(dp.phi):.3f}",
             f"    phi  in z' in [-1, 0) d_large: {mean_in(dp.phi, -d, 0):.3f}, [-3, -1) d_large: "
             f"{mean_in(dp.phi, -3 * d, -d):.3f}, deep [-R/2, -3 d_large): {mean_in(dp.phi, -run.radius / 2, -3 * d):.3f}",
             f"    f_large in the same ranges: {mean_in(fl, -d, 0):.3f}, {mean_in(fl, -3 * d, -d):.3f}, "
             f"{mean_in(fl, -run.radius / 2, -3 * d):.3f}"]
    if delta is not None:
        lines.append(f"    flowing layer (downhill velocity > 0): {delta:.2f} cm")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN", help="run directory or HDF5 file")
    ap.add_argument("--out", help="output directory (default: the first run's directory)")
    ap.add_argument("--window", nargs=2, type=float, metavar=("T0", "T1"),
                    help="time window (s) of the snapshots averaged in the depth profile "
                         "(default: the last half of the snapshots)")
    ap.add_argument("--only", help=f"comma-separated subset of: {', '.join(FIGURES)}")
    ap.add_argument("--dz", type=float, help="depth-profile bin width (m), default: small diameter / 8")
    ap.add_argument("--half-width", type=float, default=0.005,
                    help="half-width of the depth-profile slab along the slope (m), default 0.005")
    ap.add_argument("--below", nargs=2, type=float, default=BELOW, metavar=("D0", "D1"),
                    help="field_profile: reference band of the bed from D0 to D1 (m) below the "
                         f"flowing-layer bottom (default {BELOW[0]:g} {BELOW[1]:g})")
    ap.add_argument("--frange", type=float,
                    help="space-time colour range 0.5 ± FRANGE (default: from the data, at least 0.1)")
    args = ap.parse_args(argv)

    wanted = FIGURES if not args.only else tuple(w.strip() for w in args.only.split(",") if w.strip())
    bad = [w for w in wanted if w not in FIGURES]
    if bad:
        ap.error(f"unknown figure(s) {', '.join(bad)}; choose from {', '.join(FIGURES)}")
    try:
        runs = [Run(r) for r in args.runs]
    except (FileNotFoundError, OSError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or runs[0].dir
    os.makedirs(out, exist_ok=True)
    window = tuple(args.window) if args.window else None
    written = []
    t_start = time.perf_counter()

    def make(name, fn, *a, prefix=""):
        path = os.path.join(out, f"{prefix}{name}.png")
        t0 = time.perf_counter()
        try:
            res = fn(*a, path)
        except Skip as e:
            note(f"{prefix}{name}.png skipped: {e}")
            return None
        except Exception as e:  # a run too short or odd for this figure: say so, make the others
            plt.close("all")
            note(f"{prefix}{name}.png skipped: cannot be drawn from this run's data "
                 f"({type(e).__name__}: {str(e).splitlines()[0] if str(e) else 'no detail'})")
            return None
        written.append(path)
        print(f"  wrote {path} ({time.perf_counter() - t0:.1f} s)")
        return res

    for k, run in enumerate(runs):
        prefix = "" if k == 0 else f"{run.label}_"
        print(f"{run}")
        if "series" in wanted:
            make("series", fig_series, run, prefix=prefix)
        if "spacetime" in wanted:
            make("spacetime", lambda r, p: fig_spacetime(r, p, args.frange), run, prefix=prefix)
        if "topview" in wanted:
            make("topview", fig_topview, run, prefix=prefix)
        if "crosssection" in wanted:
            make("crosssection", lambda r, p: fig_crosssection(r, p, window), run, prefix=prefix)
        if "depth_profile" in wanted:
            res = make("depth_profile",
                       lambda r, p: fig_depth_profile(r, p, window, args.dz, args.half_width), run, prefix=prefix)
            if res is not None:
                print(summary_depth(res[0], res[1], run))
                if np.nanmax(res[0].phi) < 0.5 or res[1] is None or res[1] < run.d_small * CM:
                    note(f"{prefix}depth_profile.png: the bed looks unsettled in this window (phi max "
                         f"{np.nanmax(res[0].phi):.2f}, flowing layer {'not found' if res[1] is None else 'found'}); "
                         f"use a later --window or a longer run")
        if "layer_maps" in wanted:
            make("layer_maps", fig_layer_maps, run, prefix=prefix)
        if "displacement" in wanted:
            make("displacement", fig_displacement, run, prefix=prefix)
        if "bed_section" in wanted:
            make("bed_section", fig_bed_section, run, prefix=prefix)
    if "iseg" in wanted:
        make("iseg", fig_iseg, runs)
    if "field_profile" in wanted:
        below = tuple(sorted(args.below, reverse=True))
        for line in make("field_profile", lambda rs, p: fig_field_profile(rs, p, below), runs) or []:
            print(line)

    print(f"files written ({len(written)}, {time.perf_counter() - t_start:.1f} s):")
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
