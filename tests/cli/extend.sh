# tumbler extend: a 3x longer periodic bed from a run, continued with
# --restart on one rank and on two (and a Hertz + epsd2 bed); bad arguments refused with exit 2 and a
# message naming the flag or file.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --max-steps 2000 --out short > short.log 2>&1 || fail "short run: $(tail -3 short.log)"
"$TUMBLER" extend short --copies 3 --out long > ext.log 2>&1 || fail "extend: $(cat ext.log)"
grep -q "1060 particles x 3 copies = 3180 particles, L = 0.03 m -> 0.09 m" ext.log || fail "extend said: $(cat ext.log)"
"$TUMBLER" run --restart long --max-steps 30 > long.log 2>&1 || fail "restart of the extended bed: $(tail -3 long.log)"
grep -q "done: 30 steps of 3180 particles" long.log || fail "$(tail -3 long.log)"
"$PY" - <<'PY' || fail "the extended run's tumbler.h5"
import h5py, tomllib
f = h5py.File("long/tumbler.h5", "r")
scene = tomllib.loads(f.attrs["scene_toml"] if isinstance(f.attrs["scene_toml"], str) else f.attrs["scene_toml"].decode())
assert abs(scene["tumbler"]["length"] - 0.09) < 1e-15, scene["tumbler"]
assert int(f.attrs["n_particles"]) == 3180
PY
MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
"$TUMBLER" extend short --copies 2 --out long2 > /dev/null 2>&1 || fail "extend x2"
OMP_NUM_THREADS=1 $MPIRUN -np 2 "$TUMBLER" run --restart long2 --max-steps 30 > np2.log 2>&1 || fail "np 2: $(tail -5 np2.log)"
grep -q "done: 30 steps of 2120 particles" np2.log || fail "np 2: $(tail -3 np2.log)"
# a Hertz + epsd2 bed (6 history values per contact) extends and continues under its own law
"$TUMBLER" run "$SCENE" --set material.law=hertz --set material.rolling=epsd2 --set material.rolling_friction=0.2 \
  --max-steps 2000 --out hshort > hshort.log 2>&1 || fail "Hertz run: $(tail -3 hshort.log)"
"$TUMBLER" extend hshort --copies 2 --out hlong > hext.log 2>&1 || fail "extend of the Hertz bed: $(cat hext.log)"
"$TUMBLER" run --restart hlong --max-steps 30 > hlong.log 2>&1 || fail "restart of the extended Hertz bed: $(tail -3 hlong.log)"
grep -q "done: 30 steps of 2120 particles" hlong.log || fail "$(tail -3 hlong.log)"
"$PY" - <<'PY' || fail "the extended Hertz run's scene"
import h5py, tomllib
f = h5py.File("hlong/tumbler.h5", "r")
text = f.attrs["scene_toml"]
scene = tomllib.loads(text if isinstance(text, str) else text.decode())
assert scene["material"]["law"] == "hertz" and scene["material"]["rolling"] == "epsd2", scene["material"]
PY
# a Hooke bed (3 history values per contact) run on with epsd2 (6), and the
# Hertz + epsd2 bed back under Hooke: the tangential part carries over
"$TUMBLER" run "$SCENE" --from short --set material.rolling=epsd2 --set material.rolling_friction=0.2 --max-steps 30 \
  --out widen > widen.log 2>&1 || fail "Hooke bed under epsd2: $(tail -3 widen.log)"
grep -q "note: the saved contact histories hold 3 values per contact, this scene's law 6" widen.log || fail "no note: $(head -20 widen.log)"
grep -q "done: 30 steps of 1060 particles" widen.log || fail "$(tail -3 widen.log)"
"$TUMBLER" run "$SCENE" --from hshort --max-steps 30 --out narrow > narrow.log 2>&1 || fail "epsd2 bed under Hooke: $(tail -3 narrow.log)"
grep -q "hold 6 values per contact, this scene's law 3" narrow.log || fail "no note: $(head -20 narrow.log)"

expect_refusal() {  # expected text, then the command
  local want=$1; shift
  local rc=0; "$@" > out.txt 2>&1 || rc=$?
  [ "$rc" = 2 ] || fail "exit $rc (expected 2) for: $* -> $(cat out.txt)"
  grep -q -- "$want" out.txt || fail "message for '$*' lacks '$want': $(cat out.txt)"
}
expect_refusal "--copies 1" "$TUMBLER" extend short --copies 1 --out x1
expect_refusal "--copies -3" "$TUMBLER" extend short --copies -3 --out x2
expect_refusal "copies" "$TUMBLER" extend short --copies three --out x3
expect_refusal "--out long" "$TUMBLER" extend short --copies 2 --out long
expect_refusal "nowhere" "$TUMBLER" extend nowhere --copies 2 --out x4
expect_refusal "--out" "$TUMBLER" extend short --copies 2
"$TUMBLER" run "$SCENE" --set tumbler.ends=walls --max-steps 10 --out walled > /dev/null 2>&1 || fail "walled run"
expect_refusal "periodic" "$TUMBLER" extend walled --copies 2 --out x5
expect_refusal "one process" $MPIRUN -np 2 "$TUMBLER" extend short --copies 2 --out x6
[ ! -e x1 ] && [ ! -e x2 ] && [ ! -e x5 ] || fail "a refused extend wrote its --out"
"$TUMBLER" extend short --copies 2 --out long --force > /dev/null 2>&1 || fail "--force"
echo "extend: OK"
