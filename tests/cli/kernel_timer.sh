# perf/kernel_timer.cpp, loaded through Kokkos' profiling hooks, prints the
# time of every pipeline kernel at exit, and the run it times ends in
# bitwise the state of an untimed one.
source "$(dirname "$0")/common.sh"
TIMER=$(dirname "$TUMBLER")/libtumbler_kernel_timer.so
[ -f "$TIMER" ] || fail "$TIMER was not built"
"$TUMBLER" run "$SCENE" --out plain --max-steps 400 > plain.log
KOKKOS_PROFILE_LIBRARY=$TIMER "$TUMBLER" run "$SCENE" --out timed --max-steps 400 > timed.log 2>&1
grep -q "^kernel times (s, fenced)" timed.log || fail "no kernel table: $(tail -5 timed.log)"
# (a step's kernels; the unfused second half kick runs only at the end of each
# stretch of steps run_steps is given)
for k in tumbler::forces::pairs tumbler::forces::sum tumbler::integrate::both_halves; do
  grep -Eq " calls +[0-9.]+  $k\$" timed.log || fail "kernel $k missing from the table: $(grep -A30 '^kernel times' timed.log)"
done
same_final_state plain timed
