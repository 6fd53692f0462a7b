# The run file holds the series and snapshots with units; the XDMF is
# well-formed and points at datasets that exist with the right shapes.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out run > run.log
"$PY" - run <<'PYEOF'
import sys, xml.etree.ElementTree as ET
import h5py
d = sys.argv[1]
f = h5py.File(d + "/tumbler.h5", "r")
for key in ("time", "kinetic_energy", "max_overlap", "contacts", "wall_torque", "particle_steps_per_second",
            "i_seg", "f_large", "repose_angle_deg"):
    assert key in f["series"], key
    assert "units" in f["series"][key].attrs, key
assert f["series/time"].shape[0] == 11, f["series/time"].shape
assert "scene_toml" in f.attrs
tree = ET.parse(d + "/tumbler.xdmf")
grids = tree.getroot().findall(".//Grid[@GridType='Uniform']")
assert len(grids) == len(f["snapshots"]) == 3, (len(grids), len(f["snapshots"]))
for g in grids:
    for item in g.iter("DataItem"):
        file, path = item.text.split(":")
        dims = tuple(int(x) for x in item.attrib["Dimensions"].split())
        assert f[path].shape == dims, (path, f[path].shape, dims)
    assert f[g.find("Geometry/DataItem").text.split(":")[1]].attrs["units"] == "m"
print("HDF5 and XDMF OK:", len(grids), "snapshots")
PYEOF
