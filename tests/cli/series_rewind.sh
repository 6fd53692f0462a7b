# A run killed after its last checkpoint has series rows and snapshots past
# it. The restart drops them and writes them again: /series stays monotonic
# with no step twice, and the run ends bitwise as an uninterrupted one.
# (The kill is emulated exactly: the newest checkpoint is removed.)
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight > straight.log
"$TUMBLER" run "$SCENE" --out killed --max-steps 7000 > first.log    # checkpoints at 4000 and 7000
rm killed/checkpoint-000000007000.h5                                   # as if killed just before step 7000's
"$TUMBLER" run --restart killed > second.log
grep -q "restarted at step 4000" second.log || fail "did not restart at step 4000"
same_final_state straight killed
"$PY" - <<'PY' || fail "/series or /snapshots not as in the uninterrupted run"
import h5py, numpy as np
a, b = h5py.File("straight/tumbler.h5", "r"), h5py.File("killed/tumbler.h5", "r")
sa, sb = a["series/step"][:], b["series/step"][:]
assert np.all(np.diff(sb) > 0), f"steps not increasing: {sb}"
assert np.array_equal(sa, sb), (sa, sb)
for k in a["series"]:
    assert b["series"][k].shape == a["series"][k].shape, k
assert sorted(a["snapshots"]) == sorted(b["snapshots"]), (sorted(a["snapshots"]), sorted(b["snapshots"]))
PY
echo "series_rewind: ok"
