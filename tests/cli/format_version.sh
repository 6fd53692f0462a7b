# Versioned files: checkpoints and tumbler.h5 record format_version and the
# writing tumbler_version; the checkpoint of format version 1 kept in
# tests/data still continues; a newer version is refused with exit 2 naming
# both versions (docs/output.md, "Format versions").
source "$(dirname "$0")/common.sh"
kept=$TESTS/data/format_v1/checkpoint-000000010000.h5
"$TUMBLER" run --restart "$kept" --out k --max-steps 50 > k.log 2>&1 || fail "restart of the kept checkpoint: $(tail -3 k.log)"
grep -q "restarted at step 10000" k.log || fail "$(head -5 k.log)"
"$PY" - <<'PY' || fail "the version attributes"
import h5py, glob
for path in ["k/tumbler.h5"] + glob.glob("k/checkpoint-*.h5"):
    with h5py.File(path, "r") as f:
        assert int(f.attrs["format_version"]) == 1, path
        assert f.attrs["tumbler_version"], path
PY
refused() {  # refused NEEDLE CMD...
  local needle=$1; shift
  local rc=0
  "$@" > out.log 2> err.log || rc=$?
  [ "$rc" = 2 ] || fail "$*: exit $rc, expected 2 ($(tail -c 300 err.log))"
  grep -qF -- "$needle" err.log || fail "$*: message lacks '$needle': $(tail -c 400 err.log)"
}
bump() {  # bump FILE: format version 2, written by "9.9.9"
  "$PY" -c "
import h5py, sys, numpy as np
with h5py.File(sys.argv[1], 'r+') as f:
    f.attrs['format_version'] = np.int64(2)
    f.attrs['tumbler_version'] = '9.9.9'" "$1"
}
mkdir newer && cp "$kept" newer/ && bump newer/checkpoint-000000010000.h5
refused "checkpoint format version 2, written by tumbler 9.9.9; this tumbler (" "$TUMBLER" run --restart newer --out n
refused "reads checkpoint format versions up to 1" "$TUMBLER" run --restart newer/checkpoint-000000010000.h5 --out n
refused "checkpoint format version 2" "$TUMBLER" extend newer --copies 2 --out x
cp -r k k2 && bump k2/tumbler.h5
refused "k2/tumbler.h5: output file format version 2, written by tumbler 9.9.9" "$TUMBLER" run --restart k2 --max-steps 5
echo "format_version: ok"
