# A corrupt newest checkpoint is refused with a clear message; the previous
# one is used and the run finishes.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out run --max-steps 9000 > first.log
ls run/checkpoint-*.h5 | wc -l | grep -q 2 || fail "expected two checkpoints"
newest=$(ls run/checkpoint-*.h5 | sort | tail -1)
truncate -s 2000 "$newest"
"$TUMBLER" run --restart run > second.log 2> second.err
grep -q "not a readable checkpoint\|checksum" second.err || fail "no message about the corrupt checkpoint"
grep -q "restart from .*checkpoint-000000008000.h5" second.log || fail "previous checkpoint not used"
grep -q "^done" second.log || fail "restarted run did not finish"
