# Every exit 1 says why, and what is bad input exits 2 naming it: the paths
# that reached exit 1 (or a crash) with a bare or misleading message, each
# checked for its exit code and for the cause in stderr. (A full disk is
# exit 4: full_disk.sh; a refused scene or flag: bad_input.sh, cli_errors.sh.)
source "$(dirname "$0")/common.sh"
exits() {  # exits CODE NEEDLE CMD...: exit CODE and NEEDLE in stderr
  local code=$1 needle=$2; shift 2
  local rc=0
  "$@" > out.log 2> err.log || rc=$?
  [ "$rc" = "$code" ] || fail "$(echo "$*" | cut -c1-160): exit $rc, expected $code ($(tail -c 300 err.log))"
  grep -qF -- "$needle" err.log || fail "$(echo "$*" | cut -c1-160): stderr lacks '$needle': $(tail -c 300 err.log)"
}
# out of memory (a limit on the address space, below the run's 400 MB): exit
# 1 that says so, from the C++ allocator or from Kokkos'
rc=0
bash -c "ulimit -v 300000; exec \"$TUMBLER\" run \"$SCENE\" --set tumbler.diameter=0.6 --out oom --max-steps 5" \
  > oom.log 2> oom.err || rc=$?
[ "$rc" = 1 ] && grep -qE "out of memory|insufficient memory" oom.err || fail "out of memory: exit $rc: $(tail -c 300 oom.err)"
# a thread count Kokkos cannot use (100000 threads crashed Kokkos; -3 was "needs that device")
exits 2 "--kokkos-threads=100000: give a whole number of threads" "$TUMBLER" check "$SCENE" --kokkos-threads=100000
exits 2 "--kokkos-threads=-3: give a whole number of threads" "$TUMBLER" check "$SCENE" --kokkos-threads=-3
exits 2 "--kokkos-num-threads=x: give a whole number" "$TUMBLER" check "$SCENE" --kokkos-num-threads=x
# paths the file system refuses (too long) as --restart, --from, extend's source and a restart's --out
long=$(head -c 4000 /dev/zero | tr '\0' d)
ck=$TESTS/data/format_v1/checkpoint-000000010000.h5
exits 2 "(File name too long)" "$TUMBLER" run --restart "$long"
exits 2 "(File name too long)" "$TUMBLER" run "$SCENE" --from "$long" --out f
exits 2 "(File name too long)" "$TUMBLER" extend "$long" --copies 2 --out e
exits 2 "cannot be used as the output directory (File name too long)" "$TUMBLER" run --restart "$ck" --out "$long"
# inputs that are not scene files: refused at once, not read for ever
mkfifo fifo
head -c $((17 * 1024 * 1024)) /dev/zero > huge.toml
for cmd in check run; do
  exits 2 "/dev/zero: is not a regular file" timeout 20 "$TUMBLER" $cmd /dev/zero
  exits 2 "/dev/urandom: is not a regular file" timeout 20 "$TUMBLER" $cmd /dev/urandom
  exits 2 "fifo: is not a regular file" timeout 20 "$TUMBLER" $cmd fifo
  exits 2 "$TESTS: is a directory" timeout 20 "$TUMBLER" $cmd "$TESTS"
  exits 2 "huge.toml: is 17825792 bytes, more than a scene file may have (16 MB)" timeout 20 "$TUMBLER" $cmd huge.toml
done
exits 2 "fifo: is not a regular file" timeout 20 "$TUMBLER" run --restart fifo --out r
exits 2 "fifo: is not a regular file" timeout 20 "$TUMBLER" run "$SCENE" --from fifo --out r
# several scenes: one verdict each
rc=0; timeout 20 "$TUMBLER" check "$SCENE" /dev/zero fifo "$TESTS" > batch.log 2>&1 || rc=$?
[ "$rc" = 2 ] && [ "$(grep -c ': refused: ' batch.log)" = 3 ] && grep -q "check: $SCENE: OK" batch.log ||
  fail "a batch with three non-files: exit $rc: $(grep check: batch.log)"
echo "exit_reasons: ok"
