# The memory `check` and `run` estimate (src/sim/memory_estimate.cpp, from
# the kernels' own field sizes and the neighbors of a packed bed) against the
# peak of the Kokkos allocations that perf/kernel_timer.cpp measures: a run
# that settles the ci bed, then a restart of it (whose first list reaches
# twice the skin). The estimate models a packed bed with uniform density
# around each sphere (about 10 % fewer neighbors than a settled bed's lists,
# perf/results/memory_estimate.md) plus every buffer's growth margin of a
# quarter: it must land within 0.8x to 1.5x of what was allocated.
source "$(dirname "$0")/common.sh"
TIMER=$(dirname "$TUMBLER")/libtumbler_kernel_timer.so
[ -f "$TIMER" ] || fail "$TIMER was not built"
export OMP_NUM_THREADS=1
KOKKOS_PROFILE_LIBRARY=$TIMER "$TUMBLER" run "$SCENE" --set time.duration=0.3 --out settled > fresh.log 2>&1 ||
  fail "settling run: $(tail -3 fresh.log)"
KOKKOS_PROFILE_LIBRARY=$TIMER "$TUMBLER" run --restart settled --set time.duration=0.31 --out restart > restart.log 2>&1 ||
  fail "restart: $(tail -3 restart.log)"
"$PY" - fresh.log restart.log <<'PY'
import re, sys
unit = {"MB": 1e6, "GB": 1e9}
def read(path):
    text = open(path).read()
    m = re.search(r"device memory about ([0-9.]+) (MB|GB) \(([0-9.]+) (MB|GB) after a restart\)", text)
    peak = re.search(r"kokkos allocations: peak (\d+) bytes", text)
    assert m and peak, f"{path}: no estimate or no allocation peak:\n{text[-1500:]}"
    return float(m[1]) * unit[m[2]], float(m[3]) * unit[m[4]], float(peak[1])
fresh, _, fresh_peak = read(sys.argv[1])
_, restart, restart_peak = read(sys.argv[2])
for what, est, got in (("fresh run", fresh, fresh_peak), ("restart", restart, restart_peak)):
    ratio = est / got
    print(f"{what}: estimate {est:.4g} B, Kokkos peak {got:.4g} B, ratio {ratio:.3f}")
    assert 0.8 <= ratio <= 1.5, f"{what}: the estimate is {ratio:.2f}x the allocations"
PY
echo "memory_estimate: ok"
