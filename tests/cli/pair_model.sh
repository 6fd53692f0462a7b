# perf/pair_model.cpp, the standalone model of the host pair kernel, reads a
# checkpoint and times each of its variants; a bad path is a clear error.
source "$(dirname "$0")/common.sh"
MODEL=$(dirname "$TUMBLER")/tumbler_pair_model
[ -x "$MODEL" ] || fail "$MODEL was not built"
"$TUMBLER" run "$SCENE" --out bed --max-steps 200 > run.log
CKPT=$(ls bed/checkpoint-*.h5 | tail -1)
if ! "$MODEL" "$CKPT" 1 > model.log 2>&1; then
  grep -q "without a GPU backend" model.log && exit 0  # a GPU build has no host lanes to model
  fail "the model failed: $(tail -5 model.log)"
fi
rows=$(grep -Ec '^\| [a-z.].* \| [0-9]+\.[0-9] \|$' model.log)
[ "$rows" -eq 13 ] || fail "expected 13 timed variants, got $rows: $(cat model.log)"
if "$MODEL" no-such-file.h5 > bad.log 2>&1; then fail "a missing checkpoint was accepted"; fi
grep -q "no-such-file.h5" bad.log || fail "the error does not name the file: $(cat bad.log)"
