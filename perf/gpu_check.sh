#!/usr/bin/env bash
# The prepared GPU check, for a session lent a device machine (15 minutes of
# GPU time in all, so one call of about 5 minutes with room to rerun it):
#  1. backend parity: the CUDA build runs inputs/ci.toml for 20000 steps and
#     its final state is compared with this machine's OpenMP run of the same;
#     (GPU_CHECK_SCENES, GPU_CHECK_SETTLE, GPU_CHECK_1M=0 trim the rest, for a dry run)
#  2. speed: bench_20k and bench_50k settled on the GPU (0.25 s), then 2000
#     steps timed with evaluate_pairs = both and = once (--profile splits);
#  3. scale: paper_1m (about 970k particles) inserted and run 1000 steps.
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
  [ -x build/tumbler ] || { echo "gpu_check: build/tumbler missing (scripts/build)" >&2; exit 1; }
  [ -d "$kit" ] || { echo "gpu_check: run scripts/gpu-kit first" >&2; exit 1; }
  OMP_PROC_BIND=spread OMP_PLACES=threads build/tumbler run inputs/ci.toml --out "$kit/ref" --force \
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

# 1. parity with the OpenMP reference
tum run inputs/ci.toml --out "$work/ci" --force --max-steps $ref_steps --set time.duration=1 \
  --set output.series_every=1 "${common[@]}" >"$out/ci.log" 2>&1
python3 - "$kit/ref" "$work/ci" <<'PY' 2>&1 | tee -a "$out/summary.txt"
import glob, sys, h5py, numpy as np
def final(run):  # the end-of-run checkpoint, in global-id order
    path = sorted(glob.glob(run + "/checkpoint-*.h5"))[-1]
    f = h5py.File(path, "r"); order = np.argsort(f["gid"][:])
    return {k: f[k][:][order] for k in ("x", "v", "w")}, path.rsplit("-", 1)[1].split(".")[0]
a, sa = final(sys.argv[1]); b, sb = final(sys.argv[2])
print(f"parity ci.toml step {int(sa)} (OpenMP) vs {int(sb)} (CUDA): " + ", ".join(
    f"max |d{k}| = {np.abs(a[k] - b[k]).max():.3g}" for k in a) + f" (max |v| = {np.abs(a['v']).max():.3g} m/s)")
PY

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

# 3. a million particles
[ "$million" = 1 ] && tum run inputs/paper_1m.toml --out "$work/p1m" --force --max-steps 1000 --profile "${common[@]}" >"$out/paper_1m.log" 2>&1
[ "$million" = 1 ] && log "paper_1m: $(grep -E '^(stepping|done)' "$out/paper_1m.log" | tr '\n' ' ')"
log "== done $(date -u '+%T')"
