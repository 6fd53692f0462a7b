"""Small reader for tumbler run output (DIR/tumbler.h5).

    from tumbler_h5 import Run
    run = Run("/tmp/demo_full")          # a run directory or an .h5 file
    run.scene["tumbler"]["diameter"]     # the resolved scene (TOML -> dict)
    run.series("time"), run.series("f_large")   # numpy arrays
    run.series_units("wall_torque")      # "N m"
    for snap in run.snapshots: print(snap.name, snap.time, snap.step)
    s = run.load_snapshot(-1)            # dict of arrays + attrs (time, step, ...)
    if run.has_fields:                   # time-averaged fields in the flowing-layer frame
        fl = run.load_fields()
        fl.z_normal, fl["map_phi"], fl.surface_z, fl.units["velocity"]
        if fl.has_section:               # the cylindrical lab-frame grid, averaged over x
            y, z = fl.section_corners()  # (nr+1, nt+1) cell corners in the y-z plane
            fl["section_f_large"], fl["section_phi"], fl.section_speed()   # (nr, nt)

Species are indexed in alphabetical order of their names in the scene
(run.species_names); run.large_species is the index of the species with the
largest nominal diameter (the one f_large refers to).
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass

# A running tumbler holds its tumbler.h5 open for writing (and flushes it at
# every series row); HDF5's file lock would refuse every reader until the run
# ends. Reading without the lock lets a user follow a run's series and figures
# while it runs. Must be set before h5py loads HDF5; a value the user set wins.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import numpy as np

H5_NAME = "tumbler.h5"


def _text(v) -> str:
    """HDF5 string attributes come back as bytes, numpy bytes or str."""
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _text(v[()])
    return str(v)


def resolve_path(path: str) -> str:
    """A run directory (containing tumbler.h5) or an HDF5 file -> the file path."""
    if os.path.isdir(path):
        f = os.path.join(path, H5_NAME)
        if not os.path.isfile(f):
            raise FileNotFoundError(f"{path}: no {H5_NAME} in this directory")
        return f
    if os.path.isfile(path):
        return path
    raise FileNotFoundError(f"{path}: no such run directory or HDF5 file")


def run_label(path: str) -> str:
    """A short name for legends: the run directory's name (or the file stem)."""
    p = os.path.abspath(path.rstrip("/"))
    if os.path.isdir(p):
        return os.path.basename(p)
    stem = os.path.splitext(os.path.basename(p))[0]
    if stem == os.path.splitext(H5_NAME)[0]:
        return os.path.basename(os.path.dirname(p)) or stem
    return stem


def _attr_value(v):
    """Numeric attrs as Python floats/ints, text as str."""
    if isinstance(v, (bytes, np.bytes_, str)):
        return _text(v)
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    return v.item() if isinstance(v, np.generic) else v


@dataclass
class Fields:
    """The /fields group: time-averaged fields in the flowing-layer frame
    (x axial, y' downhill, z' along the surface normal, 0 at the free surface).
    arrays: every dataset by name (x, y_down, z_normal, phi, f_large, velocity*,
    profile_*, map_*, displacement*, weight_*); attrs: n_samples, t_start, t_end,
    dx, dy, dz, surface_z, flow_bottom_z (NaN when not found), frame.
    Newer runs also hold a cylindrical lab-frame grid over the whole bed (dr, dtheta
    attrs): cyl_r (nr,), cyl_theta (nt,) in -pi..pi (0 at the bottom of the drum, growing
    in the rotation sense about +x: theta = atan2(y, -z)), cyl_phi, cyl_f_large (nx, nr, nt),
    cyl_velocity* (nx, nr, nt, 3: x, radial, tangential) and the x-averaged sections
    section_phi, section_f_large (nr, nt); NaN where empty."""
    arrays: dict
    units: dict
    attrs: dict

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def __contains__(self, name: str) -> bool:
        return name in self.arrays

    def _attr(self, name: str) -> float:
        return float(self.attrs.get(name, float("nan")))

    @property
    def x(self) -> np.ndarray:
        return self.arrays["x"]

    @property
    def y_down(self) -> np.ndarray:
        return self.arrays["y_down"]

    @property
    def z_normal(self) -> np.ndarray:
        return self.arrays["z_normal"]

    @property
    def shape(self) -> tuple:
        """(nx, ny, nz)"""
        return len(self.x), len(self.y_down), len(self.z_normal)

    @property
    def iy0(self) -> int:
        """Index of the y' = 0 cell (the one the maps and profiles are taken in)."""
        return len(self.y_down) // 2

    @property
    def surface_z(self) -> float:
        return self._attr("surface_z")

    @property
    def flow_bottom_z(self) -> float:
        return self._attr("flow_bottom_z")

    @property
    def n_samples(self) -> int:
        return int(self._attr("n_samples")) if np.isfinite(self._attr("n_samples")) else 0

    @property
    def t_start(self) -> float:
        return self._attr("t_start")

    @property
    def t_end(self) -> float:
        return self._attr("t_end")

    def map_velocity(self, component: int, which: str = "velocity") -> np.ndarray:
        """(nx, nz) map at y' = 0 of one velocity component (0: x, 1: y', 2: z')."""
        return self.arrays[which][:, self.iy0, :, component]

    # ---- cylindrical lab-frame grid --------------------------------------------
    @property
    def has_section(self) -> bool:
        """Whether the run holds the x-averaged cylindrical sections (newer runs)."""
        return all(k in self.arrays for k in ("cyl_r", "cyl_theta", "section_phi", "section_f_large"))

    @property
    def cyl_r(self) -> np.ndarray:
        """(nr,) radii of the cell centres (m)."""
        return self.arrays["cyl_r"]

    @property
    def cyl_theta(self) -> np.ndarray:
        """(nt,) angles of the cell centres (rad, -pi..pi, 0 at the bottom of the drum)."""
        return self.arrays["cyl_theta"]

    @property
    def dr(self) -> float:
        d = self._attr("dr")
        return d if np.isfinite(d) and d > 0 else float(np.diff(self.cyl_r).mean())

    @property
    def dtheta(self) -> float:
        d = self._attr("dtheta")
        return d if np.isfinite(d) and d > 0 else 2 * np.pi / len(self.cyl_theta)

    def section_corners(self) -> tuple[np.ndarray, np.ndarray]:
        """Corners of the cylindrical cells in the lab y-z plane (y horizontal, z up, seen
        from +x): (y, z), each (nr+1, nt+1), for pcolormesh with the (nr, nt) sections."""
        r = np.concatenate([self.cyl_r - 0.5 * self.dr, [self.cyl_r[-1] + 0.5 * self.dr]])
        t = np.concatenate([self.cyl_theta - 0.5 * self.dtheta, [self.cyl_theta[-1] + 0.5 * self.dtheta]])
        return to_yz(np.maximum(r, 0.0)[:, None], t[None, :])

    def section_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """Cell centres of the sections in the lab y-z plane: (y, z), each (nr, nt)."""
        return to_yz(self.cyl_r[:, None], self.cyl_theta[None, :])

    def section_speed(self, which: str = "cyl_velocity") -> np.ndarray:
        """(nr, nt) in-plane speed sqrt(v_r^2 + v_t^2) averaged over x, each x cell weighted
        by its solid volume fraction (cyl_phi, when stored); NaN where empty."""
        v = self.arrays[which]
        speed = np.hypot(v[..., 1], v[..., 2])                          # (nx, nr, nt)
        w = self.arrays.get("cyl_phi")
        w = np.ones_like(speed) if w is None else np.nan_to_num(w)
        w = np.where(np.isfinite(speed), w, 0.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(w.sum(0) > 0, np.sum(w * np.nan_to_num(speed), 0) / w.sum(0), np.nan)


def to_yz(r, theta) -> tuple[np.ndarray, np.ndarray]:
    """Polar (r, theta) of the cylindrical grid -> lab (y, z): theta = 0 at the bottom
    (y = 0, z = -r), growing in the rotation sense about +x (towards +y)."""
    return r * np.sin(theta), -r * np.cos(theta)


@dataclass(frozen=True)
class SnapshotInfo:
    name: str      # group name under /snapshots (zero-padded step)
    time: float    # s
    step: int


class Run:
    """Read-only view of one run's HDF5 output. Opens the file per call, so a
    file being appended to by a running simulation can be re-read."""

    def __init__(self, path: str):
        self.path = resolve_path(path)
        self.dir = os.path.dirname(os.path.abspath(self.path))
        self.label = run_label(path)
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: (_text(v) if isinstance(v, (bytes, np.bytes_, str)) else v)
                          for k, v in f.attrs.items()}
            self._series_names = sorted(f["series"].keys()) if "series" in f else []
            self._units = {k: _text(f["series"][k].attrs.get("units", ""))
                           for k in self._series_names}
            # a running run appends one dataset after another: the rows every
            # series has when this view opened are the consistent ones
            self._rows = min((f["series"][k].shape[0] for k in self._series_names), default=0)
            snaps = []
            if "snapshots" in f:
                for name, g in f["snapshots"].items():
                    t = float(g.attrs["time"]) if "time" in g.attrs else float("nan")
                    step = int(g.attrs["step"]) if "step" in g.attrs else int(name)
                    snaps.append(SnapshotInfo(name, t, step))
            snaps.sort(key=lambda s: s.step)
            self.snapshots: list[SnapshotInfo] = snaps
            self.has_fields = "fields" in f and isinstance(f["fields"], h5py.Group)
        toml_text = self.attrs.get("scene_toml", "")
        self.scene: dict = tomllib.loads(toml_text) if toml_text else {}

    # ---- scene helpers -------------------------------------------------
    @property
    def diameter(self) -> float:
        return float(self.scene["tumbler"]["diameter"])

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def length(self) -> float:
        return float(self.scene["tumbler"]["length"])

    @property
    def species_names(self) -> list[str]:
        return sorted(self.scene.get("species", {}).keys())

    def species_diameter(self, index: int) -> float:
        return float(self.scene["species"][self.species_names[index]]["diameter"])

    def species_density(self, index: int) -> float:
        return float(self.scene["species"][self.species_names[index]]["density"])

    @property
    def large_species(self) -> int:
        names = self.species_names
        return int(np.argmax([self.species_diameter(i) for i in range(len(names))])) if names else 0

    @property
    def d_large(self) -> float:
        return self.species_diameter(self.large_species)

    @property
    def d_small(self) -> float:
        names = self.species_names
        return min(self.species_diameter(i) for i in range(len(names)))

    @property
    def rpm(self) -> float:
        return float(self.scene["tumbler"].get("rpm", 0.0))

    # ---- series ----------------------------------------------------------
    @property
    def series_names(self) -> list[str]:
        return list(self._series_names)

    def has_series(self, name: str) -> bool:
        return name in self._units

    def series(self, name: str) -> np.ndarray:
        with h5py.File(self.path, "r") as f:
            return np.asarray(f["series"][name][:self._rows], dtype=float)

    def series_units(self, name: str) -> str:
        return self._units.get(name, "")

    def all_series(self) -> dict[str, np.ndarray]:
        with h5py.File(self.path, "r") as f:
            return {k: np.asarray(f["series"][k][:self._rows], dtype=float) for k in self._series_names}

    # ---- snapshots ---------------------------------------------------------
    @property
    def snapshot_times(self) -> np.ndarray:
        return np.array([s.time for s in self.snapshots])

    def load_snapshot(self, which) -> dict:
        """which: list index (int, negative allowed), a SnapshotInfo or a group name.
        Returns {'position','velocity','angular_velocity','radius','species','id',
        'time','step','wall_angle','n_particles','name'} (whatever is stored)."""
        if isinstance(which, SnapshotInfo):
            name = which.name
        elif isinstance(which, (int, np.integer)):
            name = self.snapshots[which].name
        else:
            name = str(which)
        with h5py.File(self.path, "r") as f:
            g = f["snapshots"][name]
            out = {k: g[k][()] for k in g.keys()}
            for k, v in g.attrs.items():
                out[k] = v.item() if isinstance(v, np.generic) else v
        out["name"] = name
        return out

    # ---- time-averaged fields ------------------------------------------------
    def load_fields(self) -> Fields:
        """The /fields group (KeyError if the run has none: see has_fields)."""
        with h5py.File(self.path, "r") as f:
            if "fields" not in f:
                raise KeyError(f"{self.path}: no /fields group (no [fields] window in the scene?)")
            g = f["fields"]
            arrays = {k: np.asarray(d[()], dtype=float) for k, d in g.items() if isinstance(d, h5py.Dataset)}
            units = {k: _text(d.attrs.get("units", "")) for k, d in g.items() if isinstance(d, h5py.Dataset)}
            attrs = {k: _attr_value(v) for k, v in g.attrs.items()}
        return Fields(arrays, units, attrs)

    def __repr__(self) -> str:
        return (f"Run({self.path!r}: {self.attrs.get('n_particles', '?')} particles, "
                f"{len(self.series('time')) if self.has_series('time') else 0} series rows, "
                f"{len(self.snapshots)} snapshots)")


def open_run(path: str) -> Run:
    return Run(path)
