# A full disk at several fill points: the run ends with exit 4 and a message
# naming the file, the system's reason and the last valid checkpoint (no
# signal, no HDF5 crash, no empty or temporary file left), and a restart on
# a disk with room continues from that checkpoint, drops the rows and
# snapshots past it and ends bitwise as an uninterrupted run. The disk is
# $TUMBLER_ENOSPC_SHIM (tests/fault/enospc_shim.c, LD_PRELOAD): writes into
# the run directory fail with ENOSPC after a set number of bytes.
source "$(dirname "$0")/common.sh"
SHIM=${TUMBLER_ENOSPC_SHIM:?the test needs the shim library (tests/CMakeLists.txt sets it)}
args=(--set tumbler.fill=0.15 --set time.duration=0.02 --set output.series_every=0.001
      --set output.snapshot_every=0.002 --set output.checkpoint_every=0.004)
on_disk() {  # on_disk BYTES CMD...: CMD with a disk of BYTES under $WORK
  env LD_PRELOAD="$SHIM" TUMBLER_DISK_DIR="$(realpath "$WORK")" TUMBLER_DISK_BYTES="$1" TUMBLER_DISK_REPORT="$WORK/used" "${@:2}"
}
# the uninterrupted run, on a disk that never fills: what it writes in all
on_disk 1000000000000 "$TUMBLER" run "$SCENE" "${args[@]}" --out straight > straight.log 2>&1 ||
  fail "the run on an endless disk: $(tail -3 straight.log)"
total=$(cat used)
[ "$total" -gt 100000 ] || fail "the shim counted $total bytes: it does not see the run's writes"
echo "an uninterrupted run writes $total bytes"
seen=""
for percent in 3 20 45 70 93; do
  bytes=$((total * percent / 100))
  d=full$percent
  rc=0
  on_disk "$bytes" "$TUMBLER" run "$SCENE" "${args[@]}" --out $d > $d.log 2> $d.err || rc=$?
  [ "$rc" = 4 ] || fail "disk of $bytes bytes ($percent %): exit $rc, expected 4: $(tail -c 600 $d.err)"
  grep -q "^tumbler: cannot write $d/[^:]*: No space left on device" $d.err ||
    fail "$percent %: the message does not name the file and the reason: $(cat $d.err)"
  file=$(sed -n "s/^tumbler: cannot write \($d\/[^:]*\):.*/\1/p" $d.err)
  seen="$seen ${file##*/}"
  # nothing left that a restart would trip on
  [ -z "$(find $d -name '*.tmp')" ] || fail "$percent %: temporary files left: $(find $d -name '*.tmp')"
  [ -z "$(find $d -type f -empty)" ] || fail "$percent %: empty files left: $(find $d -type f -empty)"
  if ls $d/checkpoint-*.h5 > /dev/null 2>&1; then
    ck=$(ls $d/checkpoint-*.h5 | tail -1)
    grep -q "its last valid checkpoint is $ck: free space on the disk, then continue with: tumbler run --restart $d" $d.err ||
      fail "$percent %: the message does not name the last checkpoint $ck: $(cat $d.err)"
    step=$((10#$(basename "$ck" .h5 | sed 's/checkpoint-//')))
    "$TUMBLER" run --restart $d > $d.restart.log 2> $d.restart.err ||
      fail "$percent %: the restart on a disk with room: $(tail -c 600 $d.restart.err)"
    grep -q "restarted at step $step " $d.restart.log || fail "$percent %: did not restart at step $step: $(head -5 $d.restart.log)"
    if grep -q "dropped" $d.restart.log; then grep -q "written after step $step (the checkpoint)" $d.restart.log ||
      fail "$percent %: $(grep dropped $d.restart.log)"; fi
    same_final_state straight $d || fail "$percent %: the continued run's state differs from the uninterrupted one"
    same_series straight $d || fail "$percent %: /series of the continued run differs from the uninterrupted one"
  else
    grep -q "no checkpoint was written yet" $d.err || fail "$percent %: $(cat $d.err)"
    "$TUMBLER" run "$SCENE" "${args[@]}" --out $d --force --max-steps 10 > /dev/null 2>&1 ||
      fail "$percent %: a new run in the directory with --force"
  fi
done
echo "files whose write failed:$seen"
# the state at a fault, on a full disk: exit 4 naming the fault dump (the
# run's last write: the disk ends half way through it)
fault_args=("${args[@]}" --set guards.max_overlap_fraction=1e-6)
on_disk 1000000000000 "$TUMBLER" run "$SCENE" "${fault_args[@]}" --out fault_room > fault_room.log 2>&1 && fail "no fault"
dump=$(du -b fault_room/fault/checkpoint-*.h5 | cut -f1)
written=$(cat used)
[ "$written" -gt "$dump" ] || fail "the fault run wrote $written bytes, its dump alone $dump"
rc=0
on_disk $((written - dump / 2)) "$TUMBLER" run "$SCENE" "${fault_args[@]}" --out fault > fault.log 2> fault.err || rc=$?
grep -q "^tumbler: run stopped: overlap" fault.err || fail "the fault scene did not fault: $(tail -c 400 fault.err)"
[ "$rc" = 4 ] && grep -q "^tumbler: cannot write fault/fault/checkpoint-[0-9]*.h5.tmp: No space left on device" fault.err ||
  fail "a fault dump on a full disk: exit $rc: $(cat fault.err)"
[ -z "$(find fault -name '*.tmp')" ] || fail "the fault dump left $(find fault -name '*.tmp')"
echo "full_disk: ok"
