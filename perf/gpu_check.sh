#!/usr/bin/env bash
# The prepared GPU check, for a lent device machine (15 minutes of
# GPU time in all, so one call of about 5 minutes with room to rerun it):
#  1. backend parity: the CUDA build runs inputs/ci.toml for 20000 steps and
#     its final state is compared with this machine's OpenMP run of the same;
#     (GPU_CHECK_SCENES, GPU_CHECK_SETTLE, GPU_CHECK_1M=0, GPU_CHECK_TESTS=0 trim the rest, for a dry run)
#  2. speed: bench_20k and bench_50k settled on the GPU (0.25 s), then 2000
#     steps timed with evaluate_pairs = both and = once (--profile splits);
#  3. scale: the paper's 1 m tumbler, 25 copies of a settled 4 cm bed carried
#     in the kit (GPU_KIT_BED=runs/fig4_d25 scripts/gpu-kit), or paper_1m
#     (about 970k particles) inserted, run 1000 steps;
#  and first the Catch2 suite on the GPU (when the kit has it), then a
#  kernel's launch cost at the demo's and bench_20k's sizes
#  (tumbler_launch_cost, when the kit has it).
# Logs and a summary go to $OUT (the device tool's folder) or runs/gpu-check.
#
# Here (no GPU needed):   TUMBLER_CUDA=1 scripts/test     (builds build-cuda/tumbler)
#                         scripts/gpu-kit                  (.gpu-kit: the binary and its libraries)
#                         perf/gpu_check.sh --reference    (.gpu-kit/ref: the OpenMP run to compare with)
# On the device machine:  bash perf/gpu_check.sh           (carry .gpu-kit)
set -uo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
kit=${TUMBLER_GPU_KIT:-$top/.gpu-kit}
ref_steps=20000  # 0.1 s: the bed has formed, most particles touch
scenes=${GPU_CHECK_SCENES-bench_20k bench_50k}
settle=${GPU_CHECK_SETTLE:-0.25}
million=${GPU_CHECK_1M:-1}
common=(--set output.snapshot_every=0 --set output.checkpoint_every=0 --set output.checkpoint_wall_seconds=0)

if [ "${1:-}" = "--reference" ]; then
  ref_bin=${TUMBLER_REFERENCE_BINARY:-build/tumbler}  # the OpenMP build
  [ -x "$ref_bin" ] || { echo "gpu_check: $ref_bin missing (scripts/build)" >&2; exit 1; }
  [ -d "$kit" ] || { echo "gpu_check: run scripts/gpu-kit first" >&2; exit 1; }
  OMP_PROC_BIND=spread OMP_PLACES=threads "$ref_bin" run inputs/ci.toml --out "$kit/ref" --force \
    --max-steps $ref_steps --set time.duration=1 --set output.series_every=1 "${common[@]}" | tail -2
  exit
fi

out=${OUT:-$top/runs/gpu-check}
work=/tmp/tumbler-gpu-check
mkdir -p "$out" "$work"
tum() { "$kit/run" tumbler "$@"; }
log() { echo "$*" | tee -a "$out/summary.txt"; }
[ -x "$kit/run" ] || { echo "gpu_check: $kit missing (scripts/gpu-kit here, then carry .gpu-kit)" >&2; exit 1; }
: >"$out/summary.txt"
log "== $(date -u '+%F %T') $(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null | head -1)"
tum info 2>&1 | tee "$out/info.txt" | grep -E "^(tumbler|Kokkos|backends|default)" | tee -a "$out/summary.txt"

# a kernel's launch and join against its work (perf/launch_cost.cpp)
if [ -x "$kit/bin/tumbler_launch_cost" ]; then
  for n in 3415 19322; do
    "$kit/run" tumbler_launch_cost $n 20000 >"$work/launch.log" 2>&1
    cat "$work/launch.log" >>"$out/launch_cost.log"
    log "launch cost, n = $n (us per call): $(grep -E '^\| [a-z].*\| [0-9.]+ \|$' "$work/launch.log" | awk -F'|' '{printf "%s:%s;", $2, $3}')"
  done
fi

# 0. the Catch2 suite on the GPU (every backend of the build: Cuda, and Serial
# and OpenMP on the host), first, at most 4 minutes
if [ "${GPU_CHECK_TESTS:-1}" = 0 ]; then
  log "test suite: skipped (GPU_CHECK_TESTS=0)"
elif [ -x "$kit/bin/tumbler_tests" ]; then
  TUMBLER_SOURCE_DIR=$top OMP_PROC_BIND=false OMP_NUM_THREADS=2 timeout 240 "$kit/run" tumbler_tests \
    --reporter compact >"$out/tests.log" 2>&1
  rc=$?
  log "test suite on the GPU: exit $rc ($([ $rc = 124 ] && echo 'cut at 240 s' || tail -1 "$out/tests.log"))"
  log "tests that skip themselves on the GPU (reason in tests.log): $(grep -c 'skipped on' "$out/tests.log")"
else
  log "test suite: not in the kit (build-cuda with TUMBLER_BUILD_TESTS=ON, then scripts/gpu-kit)"
fi

# 1. parity with the OpenMP reference
tum run inputs/ci.toml --out "$work/ci" --force --max-steps $ref_steps --set time.duration=1 \
  --set output.series_every=1 "${common[@]}" >"$out/ci.log" 2>&1
# (the CUDA run's final state also goes to $OUT, so the comparison can be
# made back here if the device machine has no Python with h5py)
mkdir -p "$out/ci-final" && cp "$(ls "$work"/ci/checkpoint-*.h5 | tail -1)" "$out/ci-final/" 2>/dev/null
py=""
for candidate in /usr/bin/python3 python3; do
  if "$candidate" -c "import h5py, numpy" 2>/dev/null; then py=$candidate; break; fi
done
if [ -n "$py" ]; then
  "$py" perf/parity.py "$kit/ref" "$work/ci" 2>&1 | tee -a "$out/summary.txt"
else
  log "parity: no Python with h5py here; back on the build machine: perf/parity.py .gpu-kit/ref OUT/ci-final"
fi

# 2. speed, both strategies, from beds settled on the GPU
for scene in $scenes; do
  tum run inputs/$scene.toml --out "$work/$scene-settled" --force --set time.duration=$settle \
    --set output.snapshot_every=$settle --set output.series_every=$settle >"$out/$scene-settle.log" 2>&1 \
    || { log "$scene: settling failed (see $scene-settle.log)"; continue; }
  for mode in both once both once; do
    tum run --restart "$work/$scene-settled" --out "$work/$scene-t" --force --max-steps 2000 --profile \
      --set time.duration=1e6 --set output.series_every=1e6 --set neighbor.evaluate_pairs=$mode "${common[@]}" \
      >"$work/t.log" 2>&1
    cat "$work/t.log" >>"$out/$scene-$mode.log"
    log "$scene $mode: $(grep -E '^stepping' "$work/t.log")"
  done
done

# 3. a million particles: the paper's 1 m tumbler laid end to end from a
# settled short bed in the kit (scripts/gpu-kit with GPU_KIT_BED; tumbler
# extend, GPU_CHECK_COPIES copies), else a fresh insertion of paper_1m
bed=${GPU_CHECK_BED:-$kit/bed}
if [ "$million" = 1 ] && ls "$bed"/checkpoint-*.h5 > /dev/null 2>&1; then
  copies=${GPU_CHECK_COPIES:-25}
  tum extend "$bed" --copies "$copies" --out "$work/p1m-bed" --force >"$out/extend.log" 2>&1 \
    || log "extend failed (see extend.log)"
  tum run --restart "$work/p1m-bed" --out "$work/p1m" --force --max-steps 1000 --profile \
    --set time.duration=1e6 --set output.series_every=1e6 "${common[@]}" >"$out/paper_1m.log" 2>&1
  log "settled bed x $copies: $(grep -E '^(stepping|done)' "$out/paper_1m.log" | tr '\n' ' ')"
elif [ "$million" = 1 ]; then
  tum run inputs/paper_1m.toml --out "$work/p1m" --force --max-steps 1000 --profile "${common[@]}" >"$out/paper_1m.log" 2>&1
  log "paper_1m (fresh insertion): $(grep -E '^(stepping|done)' "$out/paper_1m.log" | tr '\n' ' ')"
fi
log "== done $(date -u '+%T')"
