# run SCENE --from CHECKPOINT: a new run from a saved state and its time. At
# the same dt it continues bitwise as --restart does; another dt is accepted
# and restarts like any run; another tumbler or species is refused.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight > straight.log
"$TUMBLER" run "$SCENE" --out split --max-steps 6000 > first.log
"$TUMBLER" run "$SCENE" --from split --set time.duration=0.02 --out from > from.log
grep -q "started from a saved state of .* particles at t = 0.03" from.log || fail "did not start at t = 0.03"
grep -q "(t = 0.03 to 0.05 s)" from.log || fail "header does not give the run's time span"
same_final_state straight from --any-name
"$PY" - <<'PY' || fail "the --from run's series does not start at the saved time"
import h5py
t = h5py.File("from/tumbler.h5", "r")["series/time"][:]
assert abs(t[0] - 0.03) < 1e-12 and abs(t[-1] - 0.05) < 1e-12, (t[0], t[-1])
PY
# another time step, stopped and restarted: time goes on from the saved time
"$TUMBLER" run "$SCENE" --from split --set time.dt=1e-5 --set time.duration=0.01 --out coarse --max-steps 400 > coarse.log
"$TUMBLER" run --restart coarse > coarse2.log
grep -q "restarted at step 400 (t = 0.034 s)" coarse2.log || fail "restart of a --from run: $(grep restarted coarse2.log)"
grep -q "done: 600 steps" coarse2.log || fail "restart of a --from run did not end at t = 0.04"
# refused: another tumbler, time.start by hand, --from with --restart
rc=0; "$TUMBLER" run "$SCENE" --from split --set tumbler.length=0.04 --out bad 2> bad.err || rc=$?
[ "$rc" = 2 ] && grep -q "tumbler.length = 0.04 differs from the saved state's 0.03" bad.err || fail "length change: rc $rc, $(cat bad.err)"
rc=0; "$TUMBLER" run "$SCENE" --from split --set time.start=1 --out bad2 2> bad2.err || rc=$?
[ "$rc" = 2 ] && grep -q "time.start is the saved state's time" bad2.err || fail "time.start: rc $rc, $(cat bad2.err)"
rc=0; "$TUMBLER" run "$SCENE" --from split --restart split 2> bad3.err || rc=$?
[ "$rc" != 0 ] && grep -q "give one of them" bad3.err || fail "--from with --restart: rc $rc, $(cat bad3.err)"
[ ! -e bad ] && [ ! -e bad2 ] || fail "a refused run wrote output"
# on 2 ranks: the same run (every rank takes part in each collective from the first one on)
MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
OMP_NUM_THREADS=1 timeout 300 $MPIRUN -np 2 "$TUMBLER" run "$SCENE" --from split --set time.duration=0.02 --out from2 \
  > from2.log 2>&1 || fail "--from on 2 ranks: $(tail -3 from2.log)"
same_final_state from from2
echo "start_from: ok"
