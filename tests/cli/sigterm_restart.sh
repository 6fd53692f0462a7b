# Kill a run with SIGTERM mid-way, restart from its checkpoint, finish with
# the same state as an uninterrupted run.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight --set time.duration=0.2 > straight.log
"$TUMBLER" run "$SCENE" --out killed --set time.duration=0.2 > killed.log 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  ls killed/checkpoint-*.h5 >/dev/null 2>&1 && break
  sleep 0.1
done
kill -TERM $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 143 ] || fail "expected exit code 143 after SIGTERM, got $rc"
grep -q "checkpoint (SIGTERM)" killed.log || fail "no checkpoint written on SIGTERM"
step=$(sed -n 's/^stopped by signal at step \([0-9]*\).*/\1/p' killed.log)
[ -n "$step" ] && [ "$step" -lt 40000 ] || fail "killed too late (step $step)"
"$TUMBLER" run --restart killed > resumed.log
grep -q "restarted at step $step" resumed.log || fail "did not continue from the SIGTERM checkpoint"
same_final_state straight killed
