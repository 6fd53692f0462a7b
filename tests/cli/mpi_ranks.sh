# The same run on 1, 2 and 3 MPI ranks (slabs along the axis) ends in bitwise
# the same state, with either contact strategy and with turning end plates;
# so does a 2-rank run restarted from its checkpoint on 3 ranks, and every
# particle (by global id) is still there after many slab crossings. $MPIRUN
# carries the launcher and its flags.
source "$(dirname "$0")/common.sh"
export OMP_NUM_THREADS=1
"$TUMBLER" run "$SCENE" --out np1 > np1.log
for np in 2 3; do
  $MPIRUN -np $np "$TUMBLER" run "$SCENE" --out np$np > np$np.log 2>&1 || { cat np$np.log; fail "np $np run"; }
  grep -q "MPI: $np ranks" np$np.log || fail "np $np did not run distributed"
  same_final_state np1 np$np
done
# the single-kernel contact strategy ("both"; CPU builds default to "once") on 2 ranks
$MPIRUN -np 2 "$TUMBLER" run "$SCENE" --out both --set neighbor.evaluate_pairs=both > both.log 2>&1 || { cat both.log; fail "np 2 both run"; }
same_final_state np1 both
# GPU-aware path (device buffers straight to MPI; here device memory is host memory)
$MPIRUN -np 2 "$TUMBLER" run "$SCENE" --out aware --set parallel.gpu_aware_mpi=true > aware.log 2>&1 || { cat aware.log; fail "gpu-aware run"; }
same_final_state np1 aware
$MPIRUN -np 2 "$TUMBLER" run "$SCENE" --out split --max-steps 5000 > split1.log 2>&1 || { cat split1.log; fail "2-rank part"; }
$MPIRUN -np 3 "$TUMBLER" run --restart split > split2.log 2>&1 || { cat split2.log; fail "3-rank restart"; }
grep -q "restarted at step 5000" split2.log || fail "3-rank restart did not continue at step 5000"
same_final_state np1 split
# the Hertz law with epsd2 rolling on 2 ranks (histories of 6 values migrating with their
# particles) against 1
"$TUMBLER" run "$SCENE" --set material.law=hertz --set material.rolling=epsd2 --set material.rolling_friction=0.2 --out hertz1 > hertz1.log
$MPIRUN -np 2 "$TUMBLER" run "$SCENE" --set material.law=hertz --set material.rolling=epsd2 --set material.rolling_friction=0.2 --out hertz2 > hertz2.log 2>&1 || { cat hertz2.log; fail "np 2 Hertz run"; }
same_final_state hertz1 hertz2
# end plates turning with the drum, on 1, 2 and 3 ranks (the plates' histories migrating with
# their particles), and a 2-rank part restarted on 3
plates=(--set tumbler.ends=walls --set tumbler.end_plates=rotating --set material.plate_friction=0.3)
"$TUMBLER" run "$SCENE" "${plates[@]}" --out plates1 > plates1.log
for np in 2 3; do
  $MPIRUN -np $np "$TUMBLER" run "$SCENE" "${plates[@]}" --out plates$np > plates$np.log 2>&1 || { cat plates$np.log; fail "np $np plates run"; }
  same_final_state plates1 plates$np
done
$MPIRUN -np 2 "$TUMBLER" run "$SCENE" "${plates[@]}" --out plates_split --max-steps 5000 > plates_split1.log 2>&1 || { cat plates_split1.log; fail "2-rank plates part"; }
$MPIRUN -np 3 "$TUMBLER" run --restart plates_split > plates_split2.log 2>&1 || { cat plates_split2.log; fail "3-rank plates restart"; }
same_final_state plates1 plates_split
# more ranks than slabs wider than the interaction range: a clear error
rc=0; $MPIRUN -np 6 "$TUMBLER" run "$SCENE" --out six > six.log 2>&1 || rc=$?
[ "$rc" != 0 ] && grep -q "too many MPI ranks" six.log && grep -q "at most 5 ranks" six.log || fail "6 ranks: $(cat six.log)"
# one file written by all ranks (parallel HDF5: one integrity part per rank),
# and diagnostics from global reductions equal to the single-rank ones
"$PY" - np1 np3 split <<'PYEOF'
import sys, glob
import h5py, numpy as np
one, three, split = sys.argv[1:4]
ck = sorted(glob.glob(three + "/checkpoint-*.h5"))[-1]
assert len(h5py.File(ck, "r")["part_checksum"]) == 3, "checkpoint not written by 3 ranks"
a, b = h5py.File(one + "/tumbler.h5", "r")["series"], h5py.File(three + "/tumbler.h5", "r")["series"]
for key in ("i_seg", "f_large", "kinetic_energy", "repose_angle_deg", "contacts", "max_overlap"):
    x, y = a[key][...], b[key][...]
    assert x.shape == y.shape, key
    scale = max(1e-300, float(np.nanmax(np.abs(x))))
    err = float(np.nanmax(np.abs(x - y))) / scale
    assert err < 1e-9, f"{key}: 1 vs 3 ranks differ by {err:.2e} (relative)"
print("parallel HDF5 and global diagnostics OK")
PYEOF
