#!/usr/bin/env bash
# Are two tumbler binaries bitwise the same? The check behind "trajectories
# unchanged" in a refactor: inputs/ci.toml for 0.05 s (10000 steps) in its
# variants (evaluate_pairs once and both, end walls, float, and rotating end
# plates), run by each binary, and the final snapshots compared by global id
# (tests/cli/compare_runs.py: positions, velocities, spins, ids).
#
#   perf/bitwise_ab.sh OLD_BINARY NEW_BINARY [WORK_DIR]
# Exit 0 when every variant is bitwise equal; the first difference otherwise.
#
# "walls" is static end plates on both sides: a binary that knows
# tumbler.end_plates (whose walled default turns the plates) gets
# end_plates = "static", one from before the key gets ends = "walls" alone
# (its plates stood still). "rotating" (turning plates) runs only when both
# binaries know the key.
set -euo pipefail
old=${1:?usage: perf/bitwise_ab.sh OLD_BINARY NEW_BINARY [WORK_DIR]} new=${2:?usage: perf/bitwise_ab.sh OLD NEW [WORK_DIR]}
top=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
common=(--set time.duration=0.05 --set output.snapshot_every=0.01 --set output.checkpoint_every=0.02 --force)
walls=(--set 'tumbler.ends="walls"')
knows_plates() { "$1" check "$top/inputs/ci.toml" "${walls[@]}" --set 'tumbler.end_plates="static"' > /dev/null 2>&1; }
plates_old=false plates_new=false
knows_plates "$old" && plates_old=true
knows_plates "$new" && plates_new=true
variants=(once both walls float)
if $plates_old && $plates_new; then variants+=(rotating); else echo "bitwise_ab: rotating end plates skipped (a binary without tumbler.end_plates)"; fi
for variant in "${variants[@]}"; do
  for side in old new; do
    bin=$old knows=$plates_old
    [ $side = new ] && bin=$new knows=$plates_new
    case $variant in
      once) extra=(--set neighbor.evaluate_pairs=once) ;;
      both) extra=(--set neighbor.evaluate_pairs=both) ;;
      walls) extra=("${walls[@]}"); $knows && extra+=(--set 'tumbler.end_plates="static"') ;;
      float) extra=(--set 'precision="float"') ;;
      rotating) extra=("${walls[@]}" --set 'tumbler.end_plates="rotating"') ;;
    esac
    OMP_NUM_THREADS=2 "$bin" run "$top/inputs/ci.toml" "${common[@]}" "${extra[@]}" --out "$work/$variant-$side" \
      > "$work/$variant-$side.log" 2>&1 || { echo "bitwise_ab: $variant with $bin failed:"; tail -3 "$work/$variant-$side.log"; exit 1; }
  done
  /usr/bin/python3 "$top/tests/cli/compare_runs.py" "$work/$variant-old" "$work/$variant-new" > /dev/null ||
    { echo "bitwise_ab: $variant differs:"; /usr/bin/python3 "$top/tests/cli/compare_runs.py" "$work/$variant-old" "$work/$variant-new"; exit 1; }
  echo "bitwise_ab: $variant: bitwise the same"
done
