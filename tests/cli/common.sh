# Shared by the CLI tests: $1 tumbler binary, $2 tests/ dir, $3 scratch dir.
set -euo pipefail
TUMBLER=$1
TESTS=$2
WORK=$3
PY=${TUMBLER_PY:-/usr/bin/python3}
SCENE=$TESTS/../inputs/ci.toml
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
# compare the last snapshots of two runs, bitwise, by particle id
same_final_state() { "$PY" "$TESTS/cli/compare_runs.py" "$@"; }
# /series of run B has the steps of run A, increasing, and (rounding only)
# its reductions: the state is bitwise, but a reduction sums in the particle
# order of the moment, which a restart's rebuild may change. A third
# argument "steps" compares the steps only (another rank count sums otherwise).
same_series() {
  "$PY" - "$@" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(d + "/tumbler.h5", "r") for d in sys.argv[1:3])
sa, sb = a["series/step"][:], b["series/step"][:]
assert np.all(np.diff(sb) > 0), "steps not increasing"
assert np.array_equal(sa, sb), (len(sa), len(sb))
for k in [] if sys.argv[3:] == ["steps"] else ("kinetic_energy", "contacts", "wall_torque", "max_overlap"):
    x, y = a["series"][k][:], b["series"][k][:]
    assert np.allclose(x, y, rtol=1e-12, atol=0), (k, np.max(np.abs(x - y)))
PY
}
