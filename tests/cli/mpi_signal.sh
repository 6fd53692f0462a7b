# Stopping an MPI run: SIGUSR1 to mpirun reaches every rank (mpirun forwards
# it and lets the ranks finish); they agree on a step, write one checkpoint
# together and exit 138, and the run continues with --restart. (A SIGTERM to
# mpirun is followed by SIGKILL after odls_base_sigkill_timeout, 1 s by
# default: README, "Several ranks".)
source "$(dirname "$0")/common.sh"
MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
mpi=($MPIRUN -np 2)
"${mpi[@]}" "$TUMBLER" run "$SCENE" --set time.duration=10 --out m > m.log 2>&1 &
pid=$!
for _ in $(seq 300); do grep -q "^t = " m.log 2>/dev/null && break; sleep 0.1; done
sleep 1
kill -USR1 $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 138 ] || fail "mpirun exit $rc after SIGUSR1 (expected 138): $(tail -5 m.log)"
grep -q "checkpoint (SIGUSR1)" m.log || fail "no checkpoint at the signal: $(tail -5 m.log)"
ls m/checkpoint-*.h5 > /dev/null || fail "no checkpoint file"
"${mpi[@]}" "$TUMBLER" run --restart m --max-steps 20 > r.log 2>&1 || fail "restart: $(tail -5 r.log)"
grep -q "restarted at step" r.log || fail "did not restart"
echo "mpi_signal: ok"
