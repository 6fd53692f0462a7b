# N steps + checkpoint + restart + N steps == 2N steps, bitwise.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight > straight.log
"$TUMBLER" run "$SCENE" --out split --max-steps 5000 > first.log
grep -q "checkpoint (end)" first.log || fail "no checkpoint at the stop"
"$TUMBLER" run --restart split > second.log
grep -q "restarted at step 5000" second.log || fail "did not restart at step 5000"
same_final_state straight split
