# Stopping an MPI run: SIGUSR1 to mpirun reaches every rank (mpirun forwards
# it and lets the ranks finish); they agree on a step, write one checkpoint
# together and exit 138, and the run continues with --restart. (A SIGTERM to
# mpirun is followed by SIGKILL after odls_base_sigkill_timeout, 1 s by
# default: README, "Several ranks"; the SIGTERM loop below checks that no
# more than a checkpoint interval is lost.)
source "$(dirname "$0")/common.sh"
MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
mpi=($MPIRUN -np 2)
"${mpi[@]}" "$TUMBLER" run "$SCENE" --set time.duration=10 --out m > m.log 2>&1 &
pid=$!
# (up to 2 min for the ranks to start: a loaded machine starts them slowly;
# mpirun gives the ranks a terminal, so progress lines begin with a carriage return)
for _ in $(seq 1200); do grep -aq "t = [0-9]" m.log 2>/dev/null && break; sleep 0.1; done
grep -aq "t = [0-9]" m.log || fail "the 2-rank run did not start in 2 min: $(tail -5 m.log)"
sleep 1
kill -USR1 $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 138 ] || fail "mpirun exit $rc after SIGUSR1 (expected 138): $(tail -5 m.log)"
grep -q "checkpoint (SIGUSR1)" m.log || fail "no checkpoint at the signal: $(tail -5 m.log)"
ls m/checkpoint-*.h5 > /dev/null || fail "no checkpoint file"
"${mpi[@]}" "$TUMBLER" run --restart m --max-steps 20 > r.log 2>&1 || fail "restart: $(tail -5 r.log)"
grep -q "restarted at step" r.log || fail "did not restart"

# SIGTERM to mpirun, at random times, in a loop: mpirun forwards it and
# kills the ranks 1 s later, so the run loses at most the time since its last
# checkpoint, and the run continued from kill to kill ends bitwise as an
# uninterrupted one on one rank (np 1 and 2 are bitwise equal).
RANDOM=${SEED:-5}
args=(--set output.checkpoint_every=0.002 --set output.series_every=0.001)
"$TUMBLER" run "$SCENE" "${args[@]}" --out straight > straight.log 2>&1 || fail "straight run"
for k in 1 2 3; do
  if [ "$k" = 1 ]; then
    "${mpi[@]}" "$TUMBLER" run "$SCENE" "${args[@]}" --out t > "t$k.log" 2>&1 &
  else
    "${mpi[@]}" "$TUMBLER" run --restart t > "t$k.log" 2>&1 &
  fi
  pid=$!
  for _ in $(seq 1200); do ls t/checkpoint-*.h5 > /dev/null 2>&1 && break; sleep 0.1; done
  sleep "0.$(( RANDOM % 9 + 1 ))"
  kill -TERM $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  "$TUMBLER" run --restart t --out "probe$k" --max-steps 0 > "probe$k.log" 2>&1 ||
    fail "no valid checkpoint after SIGTERM $k: $(tail -3 probe$k.log)"
done
"${mpi[@]}" "$TUMBLER" run --restart t > final.log 2>&1 || fail "final restart: $(tail -3 final.log)"
same_final_state straight t
same_series straight t steps || fail "/series after the SIGTERMs"
echo "mpi_signal: ok"
