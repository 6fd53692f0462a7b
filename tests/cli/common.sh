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
