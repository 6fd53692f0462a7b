# kill -9 at random times, again and again, with a short checkpoint interval:
# after every kill a valid checkpoint is there, and the run continued from
# one kill to the next ends bitwise as an uninterrupted run, with /series
# monotonic and the same rows. KILLS (default 6) and SEED set the loop.
source "$(dirname "$0")/common.sh"
KILLS=${KILLS:-6}
RANDOM=${SEED:-7}
args=(--set output.checkpoint_every=0.002 --set output.series_every=0.001)
"$TUMBLER" run "$SCENE" "${args[@]}" --out straight > straight.log
for k in $(seq "$KILLS"); do
  if [ "$k" = 1 ]; then   # the first kill hits a fresh run, after its first checkpoint (400 steps)
    "$TUMBLER" run "$SCENE" "${args[@]}" --out killed > "kill$k.log" 2>&1 &
    pid=$!
    for _ in $(seq 200); do ls killed/checkpoint-*.h5 > /dev/null 2>&1 && break; sleep 0.05; done
  else
    "$TUMBLER" run --restart killed > "kill$k.log" 2>&1 &
    pid=$!
  fi
  sleep "0.$(( RANDOM % 9 + 1 ))"
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  ls killed/checkpoint-*.h5 > /dev/null 2>&1 || fail "no checkpoint after kill $k"
  # the checkpoint a restart takes is valid: continue it elsewhere for 0 steps (killed/ is untouched)
  "$TUMBLER" run --restart killed --out "probe$k" --max-steps 0 > "check$k.log" 2>&1 ||
    fail "no valid checkpoint after kill $k: $(tail -3 check$k.log)"
  grep -q "restart from killed/checkpoint-" "check$k.log" || fail "probe $k: $(head -3 check$k.log)"
done
"$TUMBLER" run --restart killed > final.log 2>&1 || fail "final restart: $(tail -3 final.log)"
same_final_state straight killed
same_series straight killed || fail "/series after the kills differs from the uninterrupted run's"
echo "kill_loop: ok ($KILLS kills)"
