# The time-averaged fields: written at the window's end; a run stopped inside
# the window and restarted from its checkpoint, and the same run on 2 and 3
# ranks (restarted across rank counts), give the fields of the straight run.
source "$(dirname "$0")/common.sh"
W=(--set fields.start=0.01 --set fields.end=0.04)
"$TUMBLER" run "$SCENE" --out straight "${W[@]}" > straight.log
grep -q "fields: 7 samples averaged" straight.log || { cat straight.log; fail "no fields line for 7 samples"; }
"$TUMBLER" run "$SCENE" --out split --max-steps 5000 "${W[@]}" > first.log
"$TUMBLER" run --restart split > second.log
OMP_NUM_THREADS=1 $MPIRUN -np 2 "$TUMBLER" run "$SCENE" --out np2 --max-steps 5000 "${W[@]}" > np2.log 2>&1 || { cat np2.log; fail "2-rank run"; }
OMP_NUM_THREADS=1 $MPIRUN -np 3 "$TUMBLER" run --restart np2 > np3.log 2>&1 || { cat np3.log; fail "3-rank restart"; }
# a restart with another fields grid is refused with the reason (input error: exit 2)
set +e
"$TUMBLER" run --restart split --out mismatch --set fields.dz=0.001 > mismatch.log 2>&1
rc=$?
set -e
[ "$rc" = 2 ] || { cat mismatch.log; fail "restart with another fields grid: exit $rc, expected 2"; }
grep -q "do not fit this scene's fields grid" mismatch.log || { cat mismatch.log; fail "no fields-grid message"; }
"$PY" - <<'PY'
import h5py, numpy as np, sys
ref = h5py.File("straight/tumbler.h5", "r")["fields"]
assert ref.attrs["n_samples"] == 7, ref.attrs["n_samples"]
assert ref["phi"].shape == (ref["x"].shape[0], ref["y_down"].shape[0], ref["z_normal"].shape[0])
assert 0.05 < np.nanmax(ref["profile_phi"][:]) < 0.75  # the ci bed is still falling in
for run in ("split", "np2"):
    f = h5py.File(run + "/tumbler.h5", "r")["fields"]
    assert f.attrs["n_samples"] == 7, (run, f.attrs["n_samples"])
    for name in ("phi", "f_large", "velocity", "profile_phi", "profile_f_large", "profile_v_down"):
        a, b = ref[name][:], f[name][:]
        # sums are taken with atomics: equal up to rounding
        if not np.allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True):
            sys.exit(f"{run}: fields/{name} differs from the straight run by {np.nanmax(np.abs(a - b)):.3e}")
print("fields: restart and 2/3-rank runs match the straight run")
PY
