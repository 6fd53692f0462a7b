#!/usr/bin/env bash
# Are two tumbler binaries bitwise the same? The check behind "trajectories
# unchanged" in a refactor: inputs/ci.toml for 0.05 s (10000 steps) in four
# variants (evaluate_pairs once and both, end walls, float), run by each
# binary, and the final snapshots compared by global id
# (tests/cli/compare_runs.py: positions, velocities, spins, ids).
#
#   perf/bitwise_ab.sh OLD_BINARY NEW_BINARY [WORK_DIR]
# Exit 0 when every variant is bitwise equal; the first difference otherwise.
set -euo pipefail
old=${1:?usage: perf/bitwise_ab.sh OLD_BINARY NEW_BINARY [WORK_DIR]} new=${2:?usage: perf/bitwise_ab.sh OLD NEW [WORK_DIR]}
top=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
common=(--set time.duration=0.05 --set output.snapshot_every=0.01 --set output.checkpoint_every=0.02 --force)
for variant in once both walls float; do
  case $variant in
    once) extra=(--set neighbor.evaluate_pairs=once) ;;
    both) extra=(--set neighbor.evaluate_pairs=both) ;;
    walls) extra=(--set 'tumbler.ends="walls"') ;;
    float) extra=(--set 'precision="float"') ;;
  esac
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    OMP_NUM_THREADS=2 "$bin" run "$top/inputs/ci.toml" "${common[@]}" "${extra[@]}" --out "$work/$variant-$side" \
      > "$work/$variant-$side.log" 2>&1 || { echo "bitwise_ab: $variant with $bin failed:"; tail -3 "$work/$variant-$side.log"; exit 1; }
  done
  /usr/bin/python3 "$top/tests/cli/compare_runs.py" "$work/$variant-old" "$work/$variant-new" > /dev/null ||
    { echo "bitwise_ab: $variant differs:"; /usr/bin/python3 "$top/tests/cli/compare_runs.py" "$work/$variant-old" "$work/$variant-new"; exit 1; }
  echo "bitwise_ab: $variant: bitwise the same"
done
