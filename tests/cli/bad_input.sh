# Bad input and foreign files: exit 2 with a message naming the key, flag or
# file, and nothing deleted that tumbler did not write (issue: nothing a user
# types may crash tumbler, hang it, lose data or run silently wrong).
source "$(dirname "$0")/common.sh"
refused() {  # refused NEEDLE CMD...: exit 2 and NEEDLE in stderr
  local needle=$1; shift
  local rc=0
  "$@" > out.log 2> err.log || rc=$?
  [ "$rc" = 2 ] || fail "$* : exit $rc, expected 2 ($(tail -c 300 err.log))"
  grep -qF -- "$needle" err.log || fail "$* : message lacks '$needle': $(tail -c 300 err.log)"
}
# scenes that cannot run: no particle, more memory than the machine, a run of no step or too many
for cmd in check run; do
  out=(); [ "$cmd" = run ] && out=(--out z)
  refused "tumbler.fill" "$TUMBLER" $cmd "$SCENE" --set tumbler.fill=1e-6 "${out[@]}"
  refused "fields.dz" "$TUMBLER" $cmd "$SCENE" --set fields.start=0.01 --set fields.dx=1e-6 --set fields.dy=1e-6 --set fields.dz=1e-7 "${out[@]}"
  refused "more than this machine" "$TUMBLER" $cmd "$SCENE" --set tumbler.diameter=100 "${out[@]}"
  refused "time.duration" "$TUMBLER" $cmd "$SCENE" --set time.duration=1e300 "${out[@]}"
  refused "output.axial_slices" "$TUMBLER" $cmd "$SCENE" --set output.axial_slices=100000 "${out[@]}"
done
[ ! -e z ] || fail "a refused run wrote its output directory"
refused "time.turns" "$TUMBLER" check "$SCENE" --set time.turns=2 --set time.duration=0 --set tumbler.rpm=1e-300
refused "out of the range of a double" "$TUMBLER" check "$SCENE" --set tumbler.rpm=1e309
refused "did you mean 'rpm'" "$TUMBLER" check "$SCENE" --set tumbler.RPM=5
refused "line break" "$TUMBLER" check "$SCENE" --set "$(printf 'tumbler.rpm=15\nseed=3')"
refused "empty part" "$TUMBLER" check "$SCENE" --set .rpm=5
long=$(head -c 100000 /dev/zero | tr '\0' k)
refused "(100000 characters)" "$TUMBLER" check "$SCENE" --set "$long=5"
[ "$(wc -c < err.log)" -lt 1000 ] || fail "a 100 kB key is echoed in full"

# output paths that cannot be made: under a regular file, or too long
touch afile
refused "--out afile/run" "$TUMBLER" run "$SCENE" --out afile/run
refused "choose another --out" "$TUMBLER" run "$SCENE" --out "$(head -c 4000 /dev/zero | tr '\0' d)"

# --force replaces tumbler's own files only, and never removes the directory
mkdir keep && echo precious > keep/notes.txt && touch keep/series.png
"$TUMBLER" run "$SCENE" --out keep --force --max-steps 20 > /dev/null
[ -f keep/notes.txt ] && [ -f keep/tumbler.h5 ] || fail "--force removed a file tumbler did not write"
mkdir cwd && (cd cwd && echo mine > data.txt && "$TUMBLER" run "$SCENE" --out . --force --max-steps 20 > /dev/null)
[ -f cwd/data.txt ] && [ -f cwd/tumbler.h5 ] || fail "--out . --force wiped the working directory"

# restarts: the scene is the run's own; foreign, renamed, edited and corrupt checkpoints are refused or skipped
"$TUMBLER" run "$SCENE" --out a --max-steps 3000 > /dev/null
"$TUMBLER" run "$SCENE" --set tumbler.diameter=0.05 --out b --max-steps 100 > /dev/null
refused "does not read" "$TUMBLER" run "$SCENE" --restart a
mkdir full && touch full/x
refused "--out full" "$TUMBLER" run --restart a --out full
cp b/checkpoint-000000000100.h5 a/checkpoint-000000009000.h5    # another run's, under a newer step
"$TUMBLER" run --restart a --max-steps 10 > r1.log 2> r1.err || fail "restart with a foreign file in the directory: $(cat r1.err)"
grep -q "file name says step 9000" r1.err || fail "a renamed checkpoint was not reported"
grep -q "restart from a/checkpoint-000000003000.h5" r1.log || fail "did not fall back to the run's own checkpoint"
mv a/checkpoint-000000009000.h5 a/checkpoint-000000000100.h5     # the same file under its own step
refused "not a checkpoint of the run in a" "$TUMBLER" run --restart a/checkpoint-000000000100.h5
rm a/checkpoint-000000000100.h5
ck=$(ls a/checkpoint-*.h5 | tail -1)
cp "$ck" edited.h5
"$PY" - <<'PY'
import h5py
with h5py.File("edited.h5", "r+") as f:
    f.attrs["scene_toml"] = f.attrs["scene_toml"].replace("rpm = 15.0", "rpm = 95.0")
PY
refused "stored scene" "$TUMBLER" run --restart edited.h5 --out e
cp "$ck" shape.h5
"$PY" - <<'PY'
# a flipped bit in the shape of x: (n, 3) -> (n, 3 + 2**54)
import struct
data = bytearray(open("shape.h5", "rb").read())
import h5py
with h5py.File("shape.h5", "r") as f:
    n = f["x"].shape[0]
pat = struct.pack("<QQ", n, 3)
k = data.find(pat)
assert k >= 0, "dataspace of x not found"
data[k + 8:k + 16] = struct.pack("<Q", 3 + 2 ** 54)
open("shape.h5", "wb").write(bytes(data))
PY
refused "shape.h5" "$TUMBLER" run --restart shape.h5 --out s
echo "bad_input: ok"
