# The force path GPU builds take, on the host: a tumbler built without the
# host simd lanes (-DTUMBLER_HOST_LANES=1: one pair at a time, one row per
# thread, as on a GPU) running the GPU's pair strategy ("both") ends in
# bitwise the state of the default build (simd lanes, "once"). Run by
# scripts/test:  bash tests/gpu_path_bitwise.sh LANES_TUMBLER NO_LANES_TUMBLER
set -euo pipefail
lanes=$1 single=$2
tests=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$single" info | grep -q "contact law on the host: 1 pairs at a time in double" ||
  fail "$single was built with simd lanes: $("$single" info | grep 'contact law')"
"$lanes" info | grep -q "contact law on the host: 1 pairs" && echo "note: $lanes has no simd lanes either on this CPU"
scene=$tests/../inputs/ci.toml
common=(--set time.duration=0.1 --set output.snapshot_every=0.01)
OMP_NUM_THREADS=2 "$lanes" run "$scene" "${common[@]}" --set neighbor.evaluate_pairs=once --out "$work/lanes" > "$work/lanes.log" 2>&1 ||
  fail "lanes run: $(tail -3 "$work/lanes.log")"
OMP_NUM_THREADS=2 "$single" run "$scene" "${common[@]}" --set neighbor.evaluate_pairs=both --out "$work/single" > "$work/single.log" 2>&1 ||
  fail "one-pair run: $(tail -3 "$work/single.log")"
/usr/bin/python3 "$tests/cli/compare_runs.py" "$work/lanes" "$work/single" || fail "the two builds' final states differ"
echo "gpu_path_bitwise: the one-pair-at-a-time build (strategy both) is bitwise the lanes build (once) after 20000 steps"
