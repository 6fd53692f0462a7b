"""Unit checks of analysis/profiles.py. Run: /usr/bin/python3 analysis/test_profiles.py"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import profiles as P  # noqa: E402
from testing import run_tests  # noqa: E402

IDENTITY = P.Frame(np.zeros(3), np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0]))


def rotation_x(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def lattice(kind, a, n):
    """Points of a simple cubic or FCC lattice with cube edge a filling [0, n a)^3,
    offset by a/4 so no point sits on a cell face; radius of touching spheres."""
    basis = {"sc": [[0, 0, 0]], "fcc": [[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]}[kind]
    g = np.arange(n)
    cells = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    pts = (cells[:, None, :] + np.array(basis)[None]).reshape(-1, 3) * a + 0.25 * a
    r = 0.5 * a if kind == "sc" else a / (2 * np.sqrt(2))
    return pts, np.full(len(pts), r)


def check_lattice(kind, expected, tilt=0.0):
    a, n = 2e-3, 12
    pts, r = lattice(kind, a, n)
    centre = np.full(3, 0.5 * n * a)
    rot = rotation_x(tilt)
    pts = (pts - centre) @ rot.T                     # rotate the lattice about x ...
    frame = P.Frame(np.zeros(3), rot[:, 0], rot[:, 1], rot[:, 2])   # ... and the frame with it
    half = 0.5 * n * a
    edges = np.arange(-half, half + 1e-12, a / 20)
    prof = P.volume_fraction_profile(pts, r, np.zeros(len(pts), int), frame, edges,
                                     half_width=4 * a, x_range=(-half, half))
    inside = (prof.z > -half + 2 * a) & (prof.z < half - 2 * a)      # whole periods, away from faces
    phi_mean = prof.phi[inside].mean()
    assert abs(phi_mean / expected - 1) < 0.01, f"{kind} tilt {tilt}: phi {phi_mean:.4f} vs {expected:.4f}"
    # bins one layer period thick give the bulk value in every bin, whatever their offset
    period = a if kind == "sc" else a / 2
    for offset in (0.0, 0.137 * period, 0.5 * period):
        e = np.arange(-half + 2 * a + offset, half - 2 * a, period)
        pr = P.volume_fraction_profile(pts, r, np.zeros(len(pts), int), frame, e,
                                       half_width=4 * a, x_range=(-half, half))
        err = np.max(np.abs(pr.phi / expected - 1))
        assert err < 0.01, f"{kind} period bins offset {offset}: max rel error {err:.4f}"
    # thin bins resolve the layering: phi must dip well below the mean between layers
    lo, hi = prof.phi[inside].min(), prof.phi[inside].max()
    assert lo < 0.95 * expected and hi > 1.03 * expected, f"{kind}: no layering seen ({lo:.3f}..{hi:.3f})"
    return phi_mean


def test_single_sphere_exact():
    r, c = 1.0, 0.3
    edges = np.linspace(-2, 2, 81)
    v = P.bin_sphere_volumes(np.array([c]), np.array([r]), edges)[0]
    assert abs(v.sum() - 4 / 3 * np.pi) < 1e-12, v.sum()
    z = 0.5 * (edges[1:] + edges[:-1])
    dz = edges[1] - edges[0]
    analytic = np.pi * np.clip(r * r - (z - c) ** 2, 0, None) * dz    # midpoint rule of pi (r^2 - z^2)
    inner = np.abs(z - c) < r - dz
    assert np.allclose(v[inner], analytic[inner], rtol=2e-3), "cap volumes vs cross-section area"
    # partly outside the edges: only the part inside is counted
    v2 = P.bin_sphere_volumes(np.array([1.5]), np.array([r]), edges)[0]
    expect = 4 / 3 * np.pi - np.pi * 0.5 ** 2 * (3 - 0.5) / 3            # cap of height 0.5 above z = 2
    assert abs(v2.sum() - expect) < 1e-12, (v2.sum(), expect)


def test_simple_cubic():
    for tilt in (0.0, np.radians(23.0)):
        phi = check_lattice("sc", np.pi / 6, tilt)
        print(f"  simple cubic, tilt {np.degrees(tilt):4.1f} deg: phi = {phi:.4f} (pi/6 = {np.pi / 6:.4f})")


def test_fcc():
    expected = np.pi / (3 * np.sqrt(2))
    for tilt in (0.0, np.radians(23.0)):
        phi = check_lattice("fcc", expected, tilt)
        print(f"  FCC,          tilt {np.degrees(tilt):4.1f} deg: phi = {phi:.4f} (pi/sqrt(18) = {expected:.4f})")


def tilted_bed(theta_deg, fill_height, R=0.03, L=0.036, d=1.5e-3, seed=0):
    """A bed in a cylinder of radius R: one sphere (diameter 0.9 d) at a random place in
    each cubic cell of edge d (stratified random, so no lattice aliasing with the
    tilted frame; overlaps do not matter for volume), centres below the plane with
    normal (0, -sin t, cos t) at height fill_height above the axis. phi = pi/6 0.9^3."""
    rng = np.random.default_rng(seed)
    g = np.arange(-R, R, d) + 0.5 * d
    gx = np.arange(0, L, d) + 0.5 * d
    X, Y, Z = np.meshgrid(gx, g, g, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    pts[:, 1:] += rng.uniform(-0.5, 0.5, (len(pts), 2)) * d
    t = np.radians(theta_deg)
    up = np.array([0.0, -np.sin(t), np.cos(t)])
    keep = (np.hypot(pts[:, 1], pts[:, 2]) < R - 0.5 * d) & (pts @ up < fill_height)
    pts = pts[keep]
    return pts, np.full(len(pts), 0.45 * d), up


def test_tilted_bed_angle():
    for theta in (0.0, 30.0, -22.0, 41.0):
        for h in (0.0, -0.008):
            pts, r, up = tilted_bed(theta, h)
            f = P.surface_frame(pts, r ** 3)
            assert abs(f.angle_deg - theta) < 0.5, f"angle {f.angle_deg:.2f} vs {theta}"
            assert np.degrees(np.arccos(np.clip(f.e_up @ up, -1, 1))) < 0.5
            # downhill: in the surface plane, with a downward (-z) component when tilted
            assert abs(f.e_down @ f.e_up) < 1e-12 and abs(f.e_down[0]) < 1e-12
            if abs(theta) > 1:
                assert f.e_down[2] < 0 and np.sign(f.e_down[1]) == -np.sign(theta)
            # the surface from phi = 0.3 lies within a particle diameter of the true plane
            prof, f2, hs = P.snapshot_profile(pts, r, np.zeros(len(pts), int), cyl_radius=0.03,
                                              length=0.036, half_width=0.005, dz=2e-4, z_below=0.02,
                                              z_above=0.005, n_species=1)
            assert abs(hs - h) < 1.5e-3, f"surface height {hs:.4f} vs plane {h:.4f}"
            deep = (prof.z < -0.003) & (prof.z > -0.018)
            phi_bed = np.pi / 6 * 0.9 ** 3
            assert abs(prof.phi[deep].mean() / phi_bed - 1) < 0.06, prof.phi[deep].mean()   # sampling noise
    print("  tilted beds: angles and surfaces recovered")


def test_find_surface():
    z = np.linspace(-1, 1, 201)
    phi = np.where(z < 0.2, 0.6, 0.0) + np.where(np.abs(z - 0.5) < 0.01, 0.2, 0)   # a stray grain above
    assert abs(P.find_surface(z, phi, 0.3) - 0.2) < 0.011


def test_top_layer():
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 1, (2, 2000))
    h = 0.1 * y + rng.uniform(-0.5, 0.0, 2000)         # gently inclined (curved in reality), rough
    m = P.top_layer_mask(x, y, h, np.full(2000, 0.01), depth=0.05, tile=0.1)
    depth_below_plane = 0.1 * y - h                    # 0 at the (local) top of the bed
    # selected: near the top (the local maximum is taken over 3 x 3 tiles, slope 0.1)
    assert m.sum() > 50 and np.all(depth_below_plane[m] < 0.05 + 0.1 * 0.2 + 0.02), depth_below_plane[m].max()
    # and the very top ones are all kept
    assert np.all(m[depth_below_plane < 0.02])


if __name__ == "__main__":
    sys.exit(run_tests(globals()))
