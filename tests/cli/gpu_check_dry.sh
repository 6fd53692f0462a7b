# The prepared GPU procedure (perf/README.md, "GPU"), dry-run with the OpenMP binary:
# scripts/gpu-kit packs it, perf/gpu_check.sh --reference makes the OpenMP
# reference, and the check itself (without the timed scenes) times a kernel
# launch and finds parity 0 against the reference (same backend: bitwise).
source "$(dirname "$0")/common.sh"
top=$TESTS/..
"$TUMBLER" run "$SCENE" --max-steps 200 --out bed > bed.log 2>&1 || fail "bed: $(tail -3 bed.log)"
GPU_KIT_BED=bed bash "$top/scripts/gpu-kit" "$TUMBLER" "$WORK/kit" > kit.log 2>&1 || fail "gpu-kit failed: $(tail -5 kit.log)"
ls "$WORK"/kit/bed/checkpoint-*.h5 > /dev/null || fail "the kit lacks the bed"
[ -x "$WORK/kit/run" ] || fail "the kit has no run wrapper"
if [ -x "$(dirname "$TUMBLER")/tumbler_launch_cost" ]; then
  [ -x "$WORK/kit/bin/tumbler_launch_cost" ] || fail "the kit lacks tumbler_launch_cost"
fi
TUMBLER_GPU_KIT=$WORK/kit TUMBLER_REFERENCE_BINARY=$TUMBLER bash "$top/perf/gpu_check.sh" --reference > ref.log 2>&1 || fail "--reference failed: $(tail -5 ref.log)"
if [ -x "$(dirname "$TUMBLER")/tests/tumbler_tests" ]; then
  [ -x "$WORK/kit/bin/tumbler_tests" ] || fail "the kit lacks the test suite"
fi
TUMBLER_GPU_KIT=$WORK/kit GPU_CHECK_SCENES= GPU_CHECK_COPIES=2 GPU_CHECK_TESTS=0 OUT=$WORK/out \
  bash "$top/perf/gpu_check.sh" > check.log 2>&1 || fail "the check failed: $(tail -5 check.log)"
grep -q "parity step 20000 .* max |dx| = 0, max |dv| = 0, max |dw| = 0" out/summary.txt \
  || fail "no bitwise parity in the summary: $(cat out/summary.txt)"
ls out/ci-final/checkpoint-*.h5 > /dev/null || fail "the final checkpoint was not kept in OUT"
grep -q "settled bed x 2: done: 1000 steps of 2120 particles" out/summary.txt \
  || fail "the extended bed did not run: $(grep -i 'bed\|extend' out/summary.txt; tail -3 out/paper_1m.log)"
"$PY" "$top/perf/parity.py" "$WORK/kit/ref" out/ci-final | grep -q "max |dx| = 0," || fail "parity.py on the kept checkpoint"
if [ -x "$WORK/kit/bin/tumbler_launch_cost" ]; then
  grep -q "launch cost, n = 3415 (us per call):  empty parallel_for : [0-9.]* ;" out/summary.txt \
    || fail "no launch cost in the summary: $(cat out/summary.txt)"
fi
if "$PY" "$top/perf/parity.py" "$WORK/kit/ref" no-such-run > bad.log 2>&1; then fail "a missing run was accepted"; fi
grep -q "no checkpoint-\*.h5 in no-such-run" bad.log || fail "the error does not name the run: $(cat bad.log)"
