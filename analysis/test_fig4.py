#!/usr/bin/python3
"""Checks of analysis/fig4.py on profiles with known answers."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fig4  # noqa: E402
import profiles as P  # noqa: E402
from testing import run_tests  # noqa: E402


def layered_profile():
    """Flowing layer z' in [-4, 0] cm: pure large on top (0 .. -0.5 cm, phi 0.55),
    mixed (-0.5 .. -1 cm, f_l 0.6, phi 0.62), pure small below (phi 0.55); the bed
    under -4 cm moves uphill (u < 0) and packs at 0.6."""
    dz = 5e-4
    edges = np.arange(-0.06, 0.01 + 0.5 * dz, dz)
    z = 0.5 * (edges[1:] + edges[:-1])
    phi = np.where(z > 0, 0.0, np.where(z < -0.04, 0.60, 0.55))
    fl = np.where(z > -0.005, 1.0, np.where(z > -0.01, 0.6, 0.0))
    phi = np.where((z <= -0.005) & (z > -0.01), 0.62, phi)
    sp = np.stack([phi * (1 - fl), phi * fl])          # species 0 small, 1 large
    u = np.where(z > -0.04, 0.3 * (1 + z / 0.04), -0.05)
    return dict(z=z, phi=phi, phi_species=sp, centre=phi.copy(), u=u, n=1)


def test_summary_of_a_layered_profile():
    s = fig4.summarize(layered_profile(), large=1)
    assert abs(s["depth"] - 0.04) < 1e-9, s["depth"]
    assert abs(s["phi_mixed"] - 0.62) < 1e-12 and abs(s["phi_small"] - 0.55) < 1e-12, s
    assert abs(s["phi_large"] - 0.55) < 1e-12, s["phi_large"]
    assert abs(s["excess"] - (0.62 / 0.55 - 1)) < 1e-12, s["excess"]
    assert -0.01 < s["z_peak"] < -0.005 and abs(s["fl_peak"] - 0.6) < 1e-12
    assert abs(s["u_surface"] - 0.3 * (1 - 2.5e-4 / 0.04)) < 1e-12, s["u_surface"]   # the top bin's centre


def test_one_species_has_only_the_flow():
    s = fig4.summarize(layered_profile(), large=None)
    assert np.isnan(s["phi_mixed"]) and np.isnan(s["excess"])
    assert 0.55 < s["phi_flow"] < 0.6 and abs(s["depth"] - 0.04) < 1e-9


def test_centre_counting_of_a_lattice():
    """Simple cubic lattice of spheres (phi = pi/6): counting whole volumes at the
    centres over a window of one lattice period gives pi/6 inside the bed."""
    a, L, hw = 1e-3, 0.02, 0.005
    g = np.arange(0.5 * a, L, a)
    gy = np.arange(-hw + 0.5 * a, hw, a)
    gz = np.arange(-0.02 + 0.5 * a, 0, a)
    X, Y, Z = np.meshgrid(g, gy, gz, indexing="ij")
    pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    frame = P.make_frame((0, 0, 1))
    edges = np.arange(-0.03, 0.005 + 1e-12, a / 4)
    phi = fig4.centre_profile(pos, np.full(len(pos), 0.5 * a), frame, edges, hw, L, window=a)
    z = 0.5 * (edges[1:] + edges[:-1])
    inner = (z > -0.018) & (z < -0.002)
    assert np.allclose(phi[inner], np.pi / 6, rtol=1e-9), phi[inner]
    assert np.all(phi[z < -0.0215] == 0) and np.all(phi[z > 0.0015] == 0)


def test_kept_cases_read_back_what_was_written():
    """--keep: the profiles and summary written for a case read back as that case."""
    import tempfile
    avg = layered_profile()
    avg["fl"] = fig4.f_large(avg, 1)
    res = dict(label="2.5", avg=avg, has_large=True, n=17, window=(12.0, 20.0))
    for key in ("phi", "centre"):
        s = fig4.summarize(avg, 1, key)
        res[key] = {k: (v, 0.01) for k, v in s.items()}
    with tempfile.TemporaryDirectory() as d:
        prof, summ = os.path.join(d, "p.csv"), os.path.join(d, "s.csv")
        fig4.write_csv([res], prof)
        fig4.write_summary([res], summ)
        kept = fig4.load_kept(prof, summ, half_width=0.005)
    assert len(kept) == 1 and kept[0]["label"] == "2.5" and kept[0]["n"] == 17 and kept[0]["window"] == (12.0, 20.0)
    k = kept[0]
    assert np.allclose(k["avg"]["phi"], avg["phi"], atol=1e-5) and np.allclose(k["avg"]["z"], avg["z"], atol=1e-5)
    assert np.allclose(np.nan_to_num(k["avg"]["fl"]), np.nan_to_num(avg["fl"]), atol=1e-4)
    for key in ("phi", "centre"):
        assert abs(k[key]["excess"][0] - res[key]["excess"][0]) < 1e-4, (k[key]["excess"], res[key]["excess"])
        assert abs(k[key]["depth"][0] - 0.04) < 1e-9 and k[key]["depth"][1] == 0.01


def test_excess_over_the_control_at_the_same_depth():
    """The control's phi over the mixed layer's depths, and the excess over it."""
    mixed = layered_profile()
    mixed["fl"] = fig4.f_large(mixed, 1)
    control = layered_profile()
    control["phi"] = np.where(control["z"] > 0, 0.0, 0.56)   # one size: 0.56 all through the flow
    control["centre"] = control["phi"].copy()
    control["fl"] = None
    runs = []
    for label, avg, large in (("1", control, None), ("2.5", mixed, 1)):
        r = dict(label=label, avg=avg, has_large=large is not None, n=2, window=(0.0, 1.0))
        for key in ("phi", "centre"):
            r[key] = {k: (v, 0.0) for k, v in fig4.summarize(avg, large, key).items()}
        runs.append(r)
    runs[0]["halves"] = {"phi": [control["phi"], control["phi"]], "centre": [control["centre"], control["centre"]]}
    fig4.compare_with_control(runs)
    s = runs[1]["phi"]
    assert abs(s["phi_control"][0] - 0.56) < 1e-12 and s["phi_control"][1] == 0, s["phi_control"]
    assert abs(s["excess_control"][0] - (0.62 / 0.56 - 1)) < 1e-12, s["excess_control"]
    assert -0.01 <= s["mixed_bottom"][0] < s["mixed_top"][0] <= -0.005


if __name__ == "__main__":
    sys.exit(run_tests(globals()))
