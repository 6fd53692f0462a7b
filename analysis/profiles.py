"""Free-surface frame and depth profiles of a tumbler bed, from particle arrays.

Coordinates: the tumbler axis is the x axis (y = z = 0), gravity along -z.

Frame (see `surface_frame`):
    e_axial  = +x
    e_up     = the free-surface normal, out of the bed. The bed's centroid in the
               y-z plane lies on the normal through the axis, so
               e_up = -(centroid_yz) / |centroid_yz|.
    e_down   = the downhill direction in the surface plane (gravity projected
               onto the plane normal to e_up; in the y-z plane).
    origin   = the point of the axis at x = 0 (optionally shifted along e_up to the
               surface, which puts it at the middle of the free-surface chord).
Local coordinates: x' = p.e_axial, y' = p.e_down, z' = p.e_up - origin.e_up.

`volume_fraction_profile` bins solid volume in z' with each sphere's volume split
between bins exactly (differences of spherical-cap volumes); particles are
selected by their centre in the window |y'| < half_width, x0 <= x' < x1, so the
profile is phi(z') = (volume in bin) / (bin width * window area). For periodic
ends use the whole length as the x window: that is exact, not an estimate.

`depth_profile` averages that over snapshots, each aligned to its own surface
(z' = 0 where phi, coming down from above, first reaches `threshold`, 0.3).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

FOUR_THIRDS_PI = 4.0 * np.pi / 3.0


@dataclass
class Frame:
    origin: np.ndarray                       # (3,) m
    e_axial: np.ndarray                      # (3,) unit
    e_down: np.ndarray                       # (3,) unit, downhill in the surface plane
    e_up: np.ndarray                         # (3,) unit, surface normal, out of the bed
    angle_deg: float = float("nan")          # surface inclination (atan2(cy, -cz)), degree

    def to_local(self, positions: np.ndarray) -> np.ndarray:
        """(N, 3) -> (N, 3) columns x', y' (downhill), z' (up)."""
        d = np.asarray(positions, dtype=float) - self.origin
        return np.stack([d @ self.e_axial, d @ self.e_down, d @ self.e_up], axis=1)

    def shifted_up(self, h: float) -> "Frame":
        """The same frame with the origin moved by h along e_up."""
        return Frame(self.origin + h * self.e_up, self.e_axial, self.e_down, self.e_up, self.angle_deg)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0:
        raise ValueError("zero vector")
    return v / n


def make_frame(e_up, e_axial=(1.0, 0.0, 0.0), gravity=(0.0, 0.0, -1.0), origin=(0.0, 0.0, 0.0)) -> Frame:
    """A frame from a surface normal; e_down = gravity projected onto the plane
    normal to e_up and made orthogonal to e_axial."""
    e_up = _unit(e_up)
    e_axial = np.asarray(e_axial, dtype=float)
    e_axial = _unit(e_axial - (e_axial @ e_up) * e_up)
    g = np.asarray(gravity, dtype=float)
    g = g - (g @ e_up) * e_up - (g @ e_axial) * e_axial
    if np.linalg.norm(g) < 1e-12:            # surface normal along gravity: any direction
        g = np.cross(e_up, e_axial)
    e_down = _unit(g)
    angle = float(np.degrees(np.arctan2(-e_up[1], e_up[2])))
    return Frame(np.asarray(origin, dtype=float), e_axial, e_down, e_up, angle)


def surface_frame(positions: np.ndarray, weights: np.ndarray | None = None,
                  gravity=(0.0, 0.0, -1.0)) -> Frame:
    """Free-surface frame from the bed's weighted centroid in the y-z plane
    (weights: particle masses, or radius**3 for equal densities). The origin is
    on the axis; use `Frame.shifted_up` to move it to the surface."""
    p = np.asarray(positions, dtype=float)
    w = np.ones(len(p)) if weights is None else np.asarray(weights, dtype=float)
    c = (w[:, None] * p).sum(axis=0) / w.sum()
    cyz = np.array([0.0, c[1], c[2]])
    if np.linalg.norm(cyz) == 0:
        cyz = np.array([0.0, 0.0, -1.0])
    f = make_frame(-cyz, gravity=gravity)
    f.angle_deg = float(np.degrees(np.arctan2(c[1], -c[2])))
    return f


# ---- exact sphere-volume binning ---------------------------------------------

def cap_volume_below(z, centre, radius):
    """Volume of the sphere (centre, radius) (along one axis) below the plane at z."""
    h = np.clip(np.asarray(z, dtype=float) - (np.asarray(centre) - radius), 0.0, 2.0 * np.asarray(radius))
    return np.pi * h * h * (3.0 * radius - h) / 3.0


def bin_sphere_volumes(zc: np.ndarray, radii: np.ndarray, edges: np.ndarray,
                       values: np.ndarray | None = None) -> np.ndarray:
    """Split each sphere's volume between the bins [edges[k], edges[k+1]) exactly.

    zc, radii: (N,); edges: (M+1,) increasing. values: optional (Q, N) per-particle
    quantities. Returns (Q, M): sum over particles of value * (volume in bin)
    (Q = 1, value 1, without `values`). Volume outside [edges[0], edges[-1]] is dropped.
    """
    zc = np.asarray(zc, dtype=float)
    r = np.asarray(radii, dtype=float)
    edges = np.asarray(edges, dtype=float)
    m = len(edges) - 1
    vals = np.ones((1, len(zc))) if values is None else np.atleast_2d(np.asarray(values, dtype=float))
    out = np.zeros((vals.shape[0], m))
    if len(zc) == 0 or m <= 0:
        return out
    lo = np.searchsorted(edges, zc - r, side="right") - 1       # last edge <= bottom
    hi = np.searchsorted(edges, zc + r, side="left")            # first edge >= top
    lo = np.clip(lo, 0, m)
    hi = np.clip(hi, 0, m)
    keep = hi > lo
    if not np.any(keep):
        return out
    zc, r, lo, hi, vals = zc[keep], r[keep], lo[keep], hi[keep], vals[:, keep]
    span = int((hi - lo).max())
    below = cap_volume_below(edges[lo], zc, r)
    for k in range(span):
        j = lo + k                                              # bin index
        valid = j < hi
        upper = cap_volume_below(edges[np.minimum(j + 1, m)], zc, r)
        dv = np.where(valid, upper - below, 0.0)
        jj = np.minimum(j, m - 1)
        for q in range(vals.shape[0]):
            out[q] += np.bincount(jj, weights=dv * vals[q], minlength=m)
        below = upper
    return out


@dataclass
class Profile:
    edges: np.ndarray          # (M+1,) z' bin edges, m
    phi: np.ndarray            # (M,) solid volume fraction
    phi_species: np.ndarray    # (S, M) per species
    velocity: np.ndarray | None = None   # (3, M) volume-weighted mean velocity in the frame (x', y', z'), m/s
    n_particles: int = 0       # particles selected by the window

    @property
    def z(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    def fraction(self, species: int, phi_min: float = 0.05) -> np.ndarray:
        """Volume fraction of one species among the solid (NaN where phi < phi_min)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            f = self.phi_species[species] / self.phi
        return np.where(self.phi >= phi_min, f, np.nan)


def volume_fraction_profile(positions, radii, species, frame: Frame, edges,
                            half_width: float, x_range: tuple[float, float],
                            n_species: int | None = None, velocities=None) -> Profile:
    """phi(z') in the window |y'| < half_width, x_range[0] <= x' < x_range[1]
    (particles selected by centre, volume split exactly in z')."""
    p = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    sp = np.asarray(species, dtype=int)
    edges = np.asarray(edges, dtype=float)
    if n_species is None:
        n_species = int(sp.max()) + 1 if len(sp) else 1
    loc = frame.to_local(p)
    sel = (np.abs(loc[:, 1]) < half_width) & (loc[:, 0] >= x_range[0]) & (loc[:, 0] < x_range[1])
    area = (x_range[1] - x_range[0]) * 2.0 * half_width
    width = np.diff(edges)
    onehot = np.zeros((n_species, int(sel.sum())))
    onehot[sp[sel], np.arange(int(sel.sum()))] = 1.0
    rows = [onehot]
    if velocities is not None:
        v = np.asarray(velocities, dtype=float)[sel]
        rows.append(np.stack([v @ frame.e_axial, v @ frame.e_down, v @ frame.e_up]))
    sums = bin_sphere_volumes(loc[sel, 2], r[sel], edges, np.vstack(rows))
    vol_sp = sums[:n_species]
    vol = vol_sp.sum(axis=0)
    phi_sp = vol_sp / (area * width)
    vel = None
    if velocities is not None:
        with np.errstate(invalid="ignore", divide="ignore"):
            vel = np.where(vol > 0, sums[n_species:] / vol, np.nan)
    return Profile(edges, phi_sp.sum(axis=0), phi_sp, vel, int(sel.sum()))


def find_surface(z: np.ndarray, phi: np.ndarray, threshold: float = 0.3) -> float:
    """Coming down from the top, the first z where phi reaches `threshold`
    (linear interpolation between bin centres). NaN if it never does."""
    z = np.asarray(z, dtype=float)
    phi = np.asarray(phi, dtype=float)
    order = np.argsort(z)[::-1]
    z, phi = z[order], phi[order]
    above = phi >= threshold
    if not above.any():
        return float("nan")
    k = int(np.argmax(above))
    if k == 0:
        return float(z[0])
    z0, z1, p0, p1 = z[k - 1], z[k], phi[k - 1], phi[k]
    return float(z0 + (threshold - p0) * (z1 - z0) / (p1 - p0))


# ---- averaged depth profile over snapshots -----------------------------------

@dataclass
class DepthProfile:
    z: np.ndarray                 # bin centres, z' (m), 0 at the surface
    edges: np.ndarray
    phi: np.ndarray               # mean over snapshots
    phi_species: np.ndarray       # (S, M)
    velocity: np.ndarray | None   # (3, M) mean velocity (x', y' downhill, z' up), m/s
    phi_std: np.ndarray           # spread between snapshots
    times: list[float] = field(default_factory=list)
    surface_heights: list[float] = field(default_factory=list)   # h_s above the axis, m
    angles_deg: list[float] = field(default_factory=list)
    n_selected: list[int] = field(default_factory=list)

    def fraction(self, species: int, phi_min: float = 0.05) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            f = self.phi_species[species] / self.phi
        return np.where(self.phi >= phi_min, f, np.nan)


def snapshot_profile(positions, radii, species, *, cyl_radius: float, length: float,
                     half_width: float, dz: float, z_below: float, z_above: float,
                     n_species: int, weights=None, velocities=None, threshold: float = 0.3,
                     gravity=(0.0, 0.0, -1.0)):
    """One snapshot: frame from the centroid, surface from phi = threshold, then the
    profile on z' in [-z_below, z_above] relative to that surface.
    Returns (Profile, Frame shifted to the surface, h_s)."""
    p = np.array(positions, dtype=float)
    p[:, 0] = np.mod(p[:, 0], length)
    frame = surface_frame(p, weights, gravity)
    coarse = np.arange(-cyl_radius - 2 * dz, cyl_radius + 2 * dz + 0.5 * dz, dz)
    prof0 = volume_fraction_profile(p, radii, species, frame, coarse, half_width, (0.0, length), n_species)
    h = find_surface(prof0.z, prof0.phi, threshold)
    if not np.isfinite(h):
        return None, frame, h
    # align the fine grid to this snapshot's surface
    edges = np.arange(-z_below, z_above + 0.5 * dz, dz)
    f2 = frame.shifted_up(h)
    prof = volume_fraction_profile(p, radii, species, f2, edges, half_width, (0.0, length),
                                   n_species, velocities)
    return prof, f2, h


def depth_profile(snapshots: Iterable[dict], *, cyl_radius: float, length: float,
                  half_width: float = 0.005, dz: float = 2e-4, z_below: float | None = None,
                  z_above: float | None = None, n_species: int = 2,
                  densities: Sequence[float] | None = None, threshold: float = 0.3,
                  gravity=(0.0, 0.0, -1.0)) -> DepthProfile | None:
    """Average phi(z'), phi_s(z') and velocity(z') over snapshots (dicts with
    'position', 'radius', 'species', optionally 'velocity' and 'time'), each
    aligned to its own free surface. None if no snapshot had a surface."""
    z_below = cyl_radius if z_below is None else z_below
    z_above = 0.25 * cyl_radius if z_above is None else z_above
    acc_phi, acc_sp, acc_v, acc_vol = [], [], [], []
    out = dict(times=[], surface_heights=[], angles_deg=[], n_selected=[])
    edges = None
    for s in snapshots:
        r = np.asarray(s["radius"], dtype=float)
        sp = np.asarray(s["species"], dtype=int)
        w = r ** 3 if densities is None else r ** 3 * np.asarray(densities)[sp]
        prof, frame, h = snapshot_profile(
            s["position"], r, sp, cyl_radius=cyl_radius, length=length, half_width=half_width,
            dz=dz, z_below=z_below, z_above=z_above, n_species=n_species, weights=w,
            velocities=s.get("velocity"), threshold=threshold, gravity=gravity)
        if prof is None:
            continue
        edges = prof.edges
        acc_phi.append(prof.phi)
        acc_sp.append(prof.phi_species)
        if prof.velocity is not None:
            acc_v.append(np.nan_to_num(prof.velocity) * prof.phi)
            acc_vol.append(prof.phi)
        out["times"].append(float(s.get("time", np.nan)))
        out["surface_heights"].append(h)
        out["angles_deg"].append(frame.angle_deg)
        out["n_selected"].append(prof.n_particles)
    if not acc_phi:
        return None
    phi_all = np.array(acc_phi)
    vel = None
    if acc_v:
        vsum = np.sum(acc_v, axis=0)
        wsum = np.sum(acc_vol, axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            vel = np.where(wsum > 0, vsum / wsum, np.nan)
    z = 0.5 * (edges[1:] + edges[:-1])
    return DepthProfile(z, edges, phi_all.mean(axis=0), np.mean(acc_sp, axis=0), vel,
                        phi_all.std(axis=0), **out)


# ---- top layer selection (for the top view) ----------------------------------

def top_layer_mask(x, y, h, radii, depth: float, tile: float) -> np.ndarray:
    """Particles whose top (h + r) is within `depth` of the local highest top, the
    maximum taken over tiles of size `tile` in (x, y) and their neighbours
    (so a gently curved surface is followed)."""
    x, y, h, r = (np.asarray(a, dtype=float) for a in (x, y, h, radii))
    top = h + r
    ix = np.floor((x - x.min()) / tile).astype(int)
    iy = np.floor((y - y.min()) / tile).astype(int)
    nx, ny = ix.max() + 1, iy.max() + 1
    grid = np.full((nx + 2, ny + 2), -np.inf)
    np.maximum.at(grid, (ix + 1, iy + 1), top)
    # 3x3 neighbourhood maximum
    nb = grid.copy()
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            nb[1:-1, 1:-1] = np.maximum(nb[1:-1, 1:-1], grid[1 + dx:nx + 1 + dx, 1 + dy:ny + 1 + dy])
    local = nb[ix + 1, iy + 1]
    return top >= local - depth
