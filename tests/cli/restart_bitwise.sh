# N steps + checkpoint + restart + N steps == 2N steps, bitwise (Hooke, Hertz with epsd2 rolling, and
# end plates turning with the drum).
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out straight > straight.log
"$TUMBLER" run "$SCENE" --out split --max-steps 5000 > first.log
grep -q "checkpoint (end)" first.log || fail "no checkpoint at the stop"
"$TUMBLER" run --restart split > second.log
grep -q "restarted at step 5000" second.log || fail "did not restart at step 5000"
same_final_state straight split
# the same with the Hertz law and epsd2 rolling (its pair and wall histories, tangential and
# rolling, 6 values per contact, carried through the checkpoint)
"$TUMBLER" run "$SCENE" --set material.law=hertz --set material.rolling=epsd2 --set material.rolling_friction=0.2 --out hertz_straight > hertz_straight.log
"$TUMBLER" run "$SCENE" --set material.law=hertz --set material.rolling=epsd2 --set material.rolling_friction=0.2 --out hertz_split --max-steps 5000 > hertz_first.log
"$TUMBLER" run --restart hertz_split > hertz_second.log
grep -q "restarted at step 5000" hertz_second.log || fail "Hertz: did not restart at step 5000"
same_final_state hertz_straight hertz_split
# end plates that turn with the drum, with their own friction (each particle's two plate
# histories carried through the checkpoint)
plates=(--set tumbler.ends=walls --set tumbler.end_plates=rotating --set material.plate_friction=0.3)
"$TUMBLER" run "$SCENE" "${plates[@]}" --out plates_straight > plates_straight.log
"$TUMBLER" run "$SCENE" "${plates[@]}" --out plates_split --max-steps 5000 > plates_first.log
"$TUMBLER" run --restart plates_split > plates_second.log
grep -q "restarted at step 5000" plates_second.log || fail "plates: did not restart at step 5000"
same_final_state plates_straight plates_split
