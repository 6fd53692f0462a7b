#!/usr/bin/python3
"""Checks of analysis/end_walls.py on made-up profiles, fields and beds."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import end_walls as ew  # noqa: E402
from testing import run_tests  # noqa: E402


def test_cells_from_a_profile_with_drift_toward_both_walls():
    # D = 0.06, L = 0.18: toward x = 0 up to 0.3 D, then a counter cell to 1.0 D;
    # toward x = L up to 0.5 D, nothing else
    D, L = 0.06, 0.18
    x = np.linspace(0.001, L - 0.001, 180)
    u = np.where(x < 0.3 * D, -1.0, np.where(x < 1.0 * D, 0.5, 0.0))
    u = np.where(x > L - 0.5 * D, 1.0, u)
    u = u + np.where((x >= 1.0 * D) & (x <= L - 0.5 * D), -0.1, 0.0)  # a weak return in the middle
    c = ew.wall_cells(x, u, L, D)
    assert c["x=0"]["toward_wall"] is True
    assert abs(c["x=0"]["cell_D"] - 0.3) < 0.02, c
    assert abs(c["x=0"]["next_cell_D"] - 0.7) < 0.02, c
    assert c["x=L"]["toward_wall"] is True
    assert abs(c["x=L"]["cell_D"] - 0.5) < 0.02, c
    flipped = ew.wall_cells(x, -u, L, D)
    assert flipped["x=0"]["toward_wall"] is False and flipped["x=L"]["toward_wall"] is False


def test_sign_changes_interpolate_and_skip_nan():
    assert ew.sign_changes([0, 1, 2, 3], [-1, np.nan, 1, 1]) == [1.0]
    assert ew.sign_changes([0, 1, 2], [1, 2, 3]) == []


def test_drift_profiles_select_the_surface_and_the_flowing_layer():
    x = np.array([0.01, 0.02])
    y = np.array([-0.02, 0.0, 0.02])
    z = np.linspace(-0.03, 0.005, 36)  # 1 mm cells
    phi = np.where(z <= 0, 0.6, 0.0)[None, None, :] * np.ones((2, 3, 1))
    # u_x: +1 in the top 4 mm, -1 below it down to -1 cm, 5 deeper (the bed below the flow)
    ux_z = np.where(z > -0.004, 1.0, np.where(z > -0.01, -1.0, 5.0))
    ux = np.broadcast_to(ux_z, (2, 3, 36)).copy()
    ux[:, 0, :] = 100.0  # outside the middle half of the chord (half chord 0.03: |y'| < 0.015)
    surf, flow = ew.drift_profiles(x, y, z, phi, ux, surface_z=0.0, flow_bottom_z=-0.0095, half_chord=0.03, d=0.002)
    assert np.allclose(surf, 1.0), surf                    # z' in [-4 mm, 0]
    n_top = np.sum((z > -0.004) & (z <= 0)); n_low = np.sum((z <= -0.004) & (z >= -0.0095))
    assert np.allclose(flow, (n_top - n_low) / (n_top + n_low)), flow


def test_surface_strip_and_zones():
    rng = np.random.default_rng(3)
    L, D = 0.18, 0.06
    n = 20000
    x = rng.uniform(0, L, n)
    y = rng.uniform(-0.03, 0.03, n)
    z = rng.uniform(-0.03, 0.0, n)
    r = np.where(rng.uniform(size=n) < 0.5, 0.001, 0.0025)
    # the large ones at the surface only near the walls
    large = (r > 0.002) & ((x < D) | (x > L - D))
    r = np.where(large, 0.0025, 0.001)
    frame = ew.surface_frame(0.0, 0.0)  # horizontal surface at z = 0
    xc, f = ew.surface_f_large(x, y, z, r, large, frame, depth=0.01, length=L, bin_width=0.005)
    assert len(xc) == 36
    lo, mid, hi = ew.zone_means(xc, f, L, D)
    assert mid == 0.0 and lo > 0.5 and hi > 0.5, (lo, mid, hi)
    # a particle below the surface layer is not counted
    xc2, f2 = ew.surface_f_large(np.array([0.01]), np.array([0.0]), np.array([-0.02]), np.array([0.0025]),
                                 np.array([True]), frame, 0.01, L, 0.005)
    assert np.all(np.isnan(f2))


def test_clear_from_needs_the_contrast_to_hold_to_the_end():
    t = np.arange(10.0)
    assert ew.clear_from(t, [0, 0, 0.3, 0.1, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3], 0.2) == 4.0
    assert ew.clear_from(t, [0.3] * 9 + [0.1], 0.2) is None
    assert ew.clear_from(t, [0.3] * 10, 0.2) == 0.0


def test_smooth_and_mirror_split():
    x = np.arange(10.0)
    assert np.allclose(ew.smooth(x, x, 2.0)[1:-1], x[1:-1])  # a line is its own running mean
    u = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) + 0.5            # antisymmetric drift + a symmetric offset
    anti, noise = ew.mirror_split(u)
    assert np.allclose(anti, [-2, -1, 0, 1, 2]) and abs(noise - 0.5) < 1e-12


def test_running_mean():
    t = np.arange(5.0)
    assert np.allclose(ew.running_mean(t, [0, 2, 4, 6, 8], 2.0), [0, 1, 3, 5, 7])


if __name__ == "__main__":
    sys.exit(run_tests(globals()))
