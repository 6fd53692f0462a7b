# One owner per run directory: a second writer (run --force, run --restart,
# extend --out, an MPI run) is refused with exit 2 naming the directory and the
# holder's pid and host, and deletes nothing; the lock dies with its holder,
# so a restart right after kill -9 succeeds.
source "$(dirname "$0")/common.sh"
MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
in_use() {  # in_use CMD...: exit 2 and a message naming R and the holder
  local rc=0
  "$@" > busy.log 2> busy.err || rc=$?
  [ "$rc" = 2 ] || fail "$* against a live run: exit $rc, expected 2 ($(tail -c 300 busy.err))"
  grep -q "run directory R is in use by another tumbler (pid $holder on host $(hostname))" busy.err ||
    fail "$*: the message does not name R and the holder (pid $holder): $(tail -c 400 busy.err)"
}
"$TUMBLER" run "$SCENE" --out R --set time.duration=0.4 --set output.checkpoint_every=0.002 > a.log 2>&1 &
holder=$!
for _ in $(seq 600); do ls R/checkpoint-*.h5 > /dev/null 2>&1 && break; sleep 0.1; done
ls R/checkpoint-*.h5 > /dev/null 2>&1 || fail "the first run wrote no checkpoint in 60 s: $(tail -3 a.log)"
in_use "$TUMBLER" run "$SCENE" --out R --force --max-steps 50
in_use "$TUMBLER" run "$SCENE" --out R --max-steps 50
in_use "$TUMBLER" run --restart R --max-steps 50
in_use "$TUMBLER" run --restart "$(ls R/checkpoint-*.h5 | tail -1)" --max-steps 50
in_use "$TUMBLER" extend R --copies 2 --out R --force
in_use env OMP_NUM_THREADS=1 $MPIRUN -np 2 "$TUMBLER" run --restart R --max-steps 50
kill -0 $holder 2> /dev/null || fail "the first run ended before it was killed: $(tail -3 a.log)"
kill -9 $holder
wait $holder 2> /dev/null || true
# the refused writers left the first run's output alone: its rows run on past
# the 2 a 50-step --force run would have written
"$PY" - <<'PY' || fail "the first run's tumbler.h5 was overwritten"
import h5py, numpy as np
with h5py.File("R/tumbler.h5", "r", locking=False) as f:
    s = f["series/step"][:]
    assert len(s) > 2 and np.all(np.diff(s) > 0) and s[-1] >= 400, s
PY
# the lock died with its holder: the restart right away continues the run
"$TUMBLER" run --restart R --max-steps 100 > r.log 2> r.err || fail "restart after kill -9: $(tail -3 r.err)"
grep -q "restarted at step" r.log || fail "restart after kill -9 did not restart: $(tail -3 r.log)"
[ ! -e R/tumbler.lock ] || fail "the lock file outlived a run that ended"

# two extend --out at once: one writes E, the other is refused (in use, or E already written)
"$TUMBLER" extend R --copies 2 --out E > e1.log 2>&1 & p1=$!
"$TUMBLER" extend R --copies 2 --out E > e2.log 2>&1 & p2=$!
r1=0; wait $p1 || r1=$?
r2=0; wait $p2 || r2=$?
[ "$((r1 + r2))" = 2 ] && [ "$((r1 * r2))" = 0 ] || fail "two extends into E: exits $r1 and $r2, expected 0 and 2"
grep -qE "is in use by another tumbler|exists and is not empty" e1.log e2.log || fail "the refused extend said: $(cat e1.log e2.log)"
[ "$(ls E/checkpoint-*.h5 | wc -l)" = 1 ] || fail "E holds $(ls E) after two extends"
"$TUMBLER" run --restart E --max-steps 10 > e.log 2>&1 || fail "restart of E: $(tail -3 e.log)"
# a held lock stops extend --out and run --force before they delete anything
mkdir -p X && touch X/tumbler.h5 && echo "pid 1 on host elsewhere" > X/tumbler.lock
flock X/tumbler.lock sleep 30 & locker=$!
for _ in $(seq 50); do flock -n X/tumbler.lock true 2> /dev/null || break; sleep 0.1; done
for cmd in "extend R --copies 2 --out X --force" "run $SCENE --out X --force --max-steps 10"; do
  rc=0; "$TUMBLER" $cmd > x.log 2> x.err || rc=$?
  [ "$rc" = 2 ] && grep -q "run directory X is in use by another tumbler (pid 1 on host elsewhere)" x.err ||
    fail "$cmd on a locked X: exit $rc: $(cat x.err)"
  [ -f X/tumbler.h5 ] || fail "$cmd deleted a file in a locked directory"
done
kill $locker; wait $locker 2> /dev/null || true
echo "run_lock: ok"
