"""Checks of the /fields reader (tumbler_h5.Fields) and the figures made from it, on a
synthetic run file with analytic content. Run: /usr/bin/python3 analysis/test_fields.py"""

import contextlib
import io
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures as FG  # noqa: E402  (sets the Agg backend)
from testing import run_tests  # noqa: E402
from tumbler_h5 import Run  # noqa: E402

NX, NY, NZ = 4, 5, 80
DX, DY, DZ = 0.01, 0.01, 0.0005
Z_LO = -0.035
SURFACE, BOTTOM = 0.0, -0.01
CENTRE, THETA = np.array([0.02, -0.015]), 0.1       # rigid rotation of the displacement set
NR, NT = 12, 36                                     # cylindrical grid over the drum (R = 0.03)
OMEGA = 2 * np.pi * 15.0 / 60                       # rad/s at the scene's 15 rpm

SCENE = """
seed = 1
[tumbler]
diameter = 0.06
length = 0.04
rpm = 15.0
[species.large]
diameter = 0.004
density = 1308.0
[species.small]
diameter = 0.002
density = 1308.0
"""


def coords():
    x = (np.arange(NX) + 0.5) * DX
    y = (np.arange(NY) - NY // 2) * DY               # the middle cell centred on y' = 0
    z = Z_LO + (np.arange(NZ) + 0.5) * DZ
    return x, y, z


def phi_of(z):
    return np.clip(0.3 - 10 * z, 0, 0.6)             # 0.3 at the surface z' = 0


def f_large_of(z):
    return np.clip(0.5 + 10 * z, 0, 1)               # large on top


def v_down_of(z):
    return 10 * (z - BOTTOM)                         # changes sign at the flowing-layer bottom


def cyl_coords():
    dr, dt = 0.03 / NR, 2 * np.pi / NT
    return (np.arange(NR) + 0.5) * dr, -np.pi + (np.arange(NT) + 0.5) * dt, dr, dt


def section_of(r, theta):
    """The lower half of the drum full (phi 0.6), the upper half empty; large outside
    (f_large = r / R, the radial core); rigid rotation (v_t = omega r)."""
    r, theta = np.broadcast_arrays(r, theta)
    full = np.abs(theta) < 0.5 * np.pi
    phi = np.where(full, 0.6, 0.0)
    return phi, np.where(full, r / 0.03, np.nan), np.where(full, OMEGA * r, np.nan)


def rotate(p, theta):
    c, s = np.cos(theta), np.sin(theta)
    q = p - CENTRE
    return np.column_stack([c * q[:, 0] - s * q[:, 1], s * q[:, 0] + c * q[:, 1]]) + CENTRE


def write_run(directory, fields=True, surface=SURFACE, bottom=BOTTOM, section=True):
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, "tumbler.h5")
    x, y, z = coords()
    with h5py.File(path, "w") as f:
        f.attrs["scene_toml"] = SCENE
        f.attrs["n_particles"] = 1000
        f.attrs["species_names"] = "large,small"
        f.attrs["large_species"] = 0
        s = f.create_group("series")
        t = s.create_dataset("time", data=np.linspace(0, 1, 11))
        t.attrs["units"] = "s"
        s.create_dataset("i_seg", data=np.linspace(0, 0.1, 11)).attrs["units"] = "1"
        if not fields:
            return path
        g = f.create_group("fields")
        attrs = dict(n_samples=31.0, t_start=1.0, t_end=1.6, dx=DX, dy=DY, dz=DZ, surface_z=surface,
                     flow_bottom_z=bottom)
        for k, v in attrs.items():
            g.attrs[k] = v
        g.attrs["frame"] = "x axial; y_down downhill; z_normal along the surface normal"

        def put(name, a, units):
            g.create_dataset(name, data=np.asarray(a, dtype=float)).attrs["units"] = units

        put("x", x, "m")
        put("y_down", y, "m")
        put("z_normal", z, "m")
        phi3 = np.broadcast_to(phi_of(z), (NX, NY, NZ))
        fl3 = np.broadcast_to(f_large_of(z), (NX, NY, NZ))
        vel = np.zeros((NX, NY, NZ, 3))
        vel[..., 1] = v_down_of(z)
        put("phi", phi3, "1")
        put("f_large", fl3, "1")
        for name in ("velocity", "velocity_large", "velocity_small"):
            put(name, vel, "m/s (x, y', z')")
        put("profile_phi", phi_of(z), "1")
        put("profile_f_large", f_large_of(z), "1")
        put("profile_v_down", v_down_of(z), "m/s")
        put("map_phi", phi3[:, NY // 2], "1")
        put("map_f_large", fl3[:, NY // 2], "1")
        zs = z[(phi_of(z) >= 0.3)][::4]
        start = np.array([(xx, zz) for xx in x for zz in zs])
        d_all = np.column_stack([rotate(start, THETA) - start, np.full(len(start), 2.0)])
        d_large = np.column_stack([rotate(start, 0.5 * THETA) - start, np.full(len(start), 2.1)])
        d_small = np.column_stack([rotate(start, -0.5 * THETA) - start, np.full(len(start), 1.9)])
        d_large[3] = np.nan                          # a loop that did not close
        put("displacement_start", start, "m (x, z')")
        put("displacement", d_all, "m, m, s (dx, dz', loop time)")
        put("displacement_large", d_large, "m, m, s (dx, dz', loop time)")
        put("displacement_small", d_small, "m, m, s (dx, dz', loop time)")
        fs = f_large_of(start[:, 1])
        put("weight_large", fs * phi_of(start[:, 1]), "1 (f_large phi at the start)")
        put("weight_small", (1 - fs) * phi_of(start[:, 1]), "1 (f_small phi at the start)")
        if not section:
            return path
        r, theta, dr, dt = cyl_coords()
        g.attrs["dr"], g.attrs["dtheta"] = dr, dt
        phi2, fl2, vt2 = section_of(r[:, None], theta[None, :])
        cvel = np.zeros((NX, NR, NT, 3))
        cvel[..., 0] = 0.01                          # axial drift: not part of the in-plane speed
        cvel[..., 2] = vt2
        cvel[:, phi2 == 0] = np.nan                  # NaN where empty
        put("cyl_r", r, "m")
        put("cyl_theta", theta, "rad (0 at the bottom, +x rotation sense)")
        put("cyl_phi", np.broadcast_to(phi2, (NX, NR, NT)), "1")
        put("cyl_f_large", np.broadcast_to(fl2, (NX, NR, NT)), "1")
        put("cyl_velocity", cvel, "m/s (x, radial, tangential)")
        put("section_phi", phi2, "1 (cylindrical grid averaged over x)")
        put("section_f_large", fl2, "1 (cylindrical grid averaged over x)")
    return path


def assert_png(path):
    assert os.path.isfile(path), f"{path} not written"
    with open(path, "rb") as f:
        head = f.read(8)
    assert head == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 10_000, f"{path}: not a PNG with content"


@contextlib.contextmanager
def quiet():
    """The figure code prints notes; keep the test output short."""
    with contextlib.redirect_stdout(io.StringIO()) as buf:
        yield buf


def test_reader():
    with tempfile.TemporaryDirectory() as d:
        run = Run(write_run(os.path.join(d, "synthetic")))
        assert run.has_fields and run.label == "synthetic"
        F = run.load_fields()
        x, y, z = coords()
        assert F.shape == (NX, NY, NZ)
        assert F.iy0 == NY // 2 and F.y_down[F.iy0] == 0.0
        assert np.allclose(F.x, x) and np.allclose(F.z_normal, z)
        assert F["phi"].shape == (NX, NY, NZ) and F["velocity"].shape == (NX, NY, NZ, 3)
        assert F["map_phi"].shape == (NX, NZ) and F["profile_phi"].shape == (NZ,)
        assert np.allclose(F["profile_phi"], phi_of(z)) and np.allclose(F["map_phi"][2], phi_of(z))
        assert np.allclose(F.map_velocity(1), v_down_of(z)[None, :].repeat(NX, 0))
        assert F.units["velocity"] == "m/s (x, y', z')" and F.units["profile_v_down"] == "m/s"
        assert F.surface_z == SURFACE and F.flow_bottom_z == BOTTOM
        assert F.n_samples == 31 and isinstance(F.n_samples, int) and (F.t_start, F.t_end) == (1.0, 1.6)
        assert isinstance(F.attrs["frame"], str) and "z_normal" in F
        # the displacement set is a rigid rotation: distances to the centre are kept
        start, d = F["displacement_start"], F["displacement"]
        assert start.shape[1] == 2 and d.shape == (len(start), 3)
        r0 = np.hypot(*(start - CENTRE).T)
        r1 = np.hypot(*(start + d[:, :2] - CENTRE).T)
        assert np.allclose(r0, r1, rtol=1e-12)
        assert np.isnan(F["displacement_large"][3]).all() and np.isfinite(F["displacement_small"]).all()
        assert np.allclose(F["weight_large"] + F["weight_small"], phi_of(start[:, 1]))


def test_section_reader():
    with tempfile.TemporaryDirectory() as d:
        F = Run(write_run(d)).load_fields()
        r, theta, dr, dt = cyl_coords()
        assert F.has_section and np.allclose(F.cyl_r, r) and np.allclose(F.cyl_theta, theta)
        assert (F.dr, F.dtheta) == (dr, dt) and F["section_f_large"].shape == (NR, NT)
        assert F.units["section_phi"].startswith("1") and F["cyl_velocity"].shape == (NX, NR, NT, 3)
        # lab frame: theta = 0 at the bottom (z = -r), theta = pi/2 on the +y side
        y, z = F.section_centres()
        assert np.allclose(np.arctan2(y, -z), theta[None, :]) and np.allclose(np.hypot(y, z), r[:, None])
        ye, ze = F.section_corners()
        assert ye.shape == ze.shape == (NR + 1, NT + 1)
        assert np.allclose(np.hypot(ye, ze)[:, 0], np.arange(NR + 1) * dr)
        assert np.allclose(ye[0], 0) and np.allclose(ze[0], 0)                 # the axis
        k = np.argmin(np.abs(theta - 0.5 * np.pi))                           # the +y side
        assert y[-1, k] > 0.99 * r[-1] and abs(z[-1, k]) < dt * r[-1]
        # in-plane speed of the rigid rotation, the axial drift left out; NaN where empty
        speed = F.section_speed()
        full = F["section_phi"] > 0
        assert np.allclose(speed[full], (OMEGA * r[:, None] * np.ones(NT))[full]) and np.isnan(speed[~full]).all()
    with tempfile.TemporaryDirectory() as d:            # a run from before the cylindrical grid
        assert not Run(write_run(d, section=False)).load_fields().has_section


def test_no_fields():
    with tempfile.TemporaryDirectory() as d:
        run = Run(write_run(d, fields=False))
        assert not run.has_fields
        try:
            run.load_fields()
            raise AssertionError("load_fields without /fields should raise KeyError")
        except KeyError:
            pass
        for fn in (FG.fig_layer_maps, FG.fig_displacement, FG.fig_bed_section):
            try:
                fn(run, os.path.join(d, "x.png"))
                raise AssertionError(f"{fn.__name__} should skip a run without /fields")
            except FG.Skip:
                pass
        assert not os.path.exists(os.path.join(d, "x.png"))


def test_summary():
    with tempfile.TemporaryDirectory() as d:
        F = Run(write_run(d)).load_fields()
        s = FG.field_summary(F, below=(0.010, 0.005))
        # linear phi: the layer maximum is at its bottom, the band mean at the band middle
        assert abs(s["z_max"] - BOTTOM) <= DZ and abs(s["phi_max"] - phi_of(BOTTOM)) <= 10 * DZ, s
        assert abs(s["phi_below"] - phi_of(BOTTOM - 0.0075)) < 1e-9, s
        assert abs(s["phi_layer"] - phi_of(0.5 * BOTTOM)) < 10 * DZ, s
        assert abs(s["ratio"] - s["phi_max"] / s["phi_below"]) < 1e-12
        # the mixed layer: the densest cell of the layer with 0.4 <= f_l <= 0.85
        assert FG.MIXED[0] <= s["fl_mixed"] <= FG.MIXED[1], s
        assert abs(s["phi_mixed"] - phi_of(s["z_mixed"])) < 1e-9, s
        assert BOTTOM <= s["z_mixed"] <= 0, s
        line = FG.summary_line(Run(d), s)
        assert "d_l/d_s = 2" in line and "max/below" in line and "mixed layer" in line
    with tempfile.TemporaryDirectory() as d:            # no flowing-layer bottom found
        F = Run(write_run(d, bottom=np.nan)).load_fields()
        s = FG.field_summary(F)
        assert np.isnan(s["phi_max"]) and np.isnan(s["ratio"])


def test_figures():
    with tempfile.TemporaryDirectory() as d:
        a = Run(write_run(os.path.join(d, "ratio2")))
        b = Run(write_run(os.path.join(d, "nan_marks"), surface=np.nan, bottom=np.nan))
        with quiet():
            for run in (a, b):
                FG.fig_layer_maps(run, os.path.join(d, f"{run.label}_layer_maps.png"))
                FG.fig_displacement(run, os.path.join(d, f"{run.label}_displacement.png"))
            lines = FG.fig_field_profile([a, b], os.path.join(d, "field_profile.png"))
            FG.fig_bed_section(a, os.path.join(d, "bed_section.png"))
        assert len(lines) == 2 and lines[0].startswith("field_profile ratio2")
        for name in ("ratio2_layer_maps", "ratio2_displacement", "nan_marks_layer_maps",
                     "nan_marks_displacement", "field_profile", "bed_section"):
            assert_png(os.path.join(d, f"{name}.png"))


def test_bed_section_skip():
    """A run with /fields but no cylindrical sections: bed_section is skipped with a note,
    the other field figures are still made."""
    with tempfile.TemporaryDirectory() as d:
        write_run(os.path.join(d, "old"), section=False)
        out = os.path.join(d, "figs")
        with quiet() as buf:
            rc = FG.main([os.path.join(d, "old"), "--out", out, "--only", "layer_maps,bed_section"])
        assert rc == 0 and sorted(os.listdir(out)) == ["layer_maps.png"]
        assert "note: bed_section.png skipped: /fields has no section_f_large" in buf.getvalue()


def test_driver_only():
    with tempfile.TemporaryDirectory() as d:
        write_run(os.path.join(d, "run"))
        out = os.path.join(d, "figs")
        with quiet() as buf:
            rc = FG.main([os.path.join(d, "run"), "--out", out, "--only",
                          "layer_maps,displacement,field_profile,bed_section"])
        assert rc == 0
        assert sorted(os.listdir(out)) == ["bed_section.png", "displacement.png", "field_profile.png",
                                           "layer_maps.png"]
        assert "field_profile run (d_l/d_s = 2)" in buf.getvalue()
        for p in os.listdir(out):
            assert_png(os.path.join(out, p))
        assert all(n in FG.FIGURES for n in ("layer_maps", "displacement", "field_profile", "bed_section"))


def test_helpers():
    assert [FG.nice_number(v) for v in (0.43, 1.4, 1.6, 3.3, 8e-4)] == [0.5, 1.0, 2.0, 5.0, 1e-3]
    xp, ap = FG.periodic_columns(np.array([0.5, 1.5]), np.array([[1.0], [2.0]]), 2.0)
    assert np.allclose(xp, [-0.5, 0.5, 1.5, 2.5]) and np.allclose(ap[:, 0], [2, 1, 2, 1])
    assert np.allclose(FG.cell_edges(np.array([0.5, 1.5, 2.5]), 1.0), [0, 1, 2, 3])


if __name__ == "__main__":
    sys.exit(run_tests(globals()))
