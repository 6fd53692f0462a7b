# Kill a run with SIGTERM mid-way, restart from its checkpoint, finish with
# the same state as an uninterrupted run.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight > straight.log
"$TUMBLER" run "$SCENE" --out killed --set time.duration=0.5 > killed.log 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  ls killed/checkpoint-*.h5 >/dev/null 2>&1 && break
  sleep 0.1
done
sleep 0.5
kill -TERM $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 143 ] || fail "expected exit code 143 after SIGTERM, got $rc"
grep -q "checkpoint (SIGTERM)" killed.log || fail "no checkpoint written on SIGTERM"
# continue with the original duration
"$TUMBLER" run --restart killed --set time.duration=0.05 > resumed.log
same_final_state straight killed
