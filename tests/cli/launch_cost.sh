# perf/launch_cost.cpp times three small kernels and rejects bad arguments.
source "$(dirname "$0")/common.sh"
COST=$(dirname "$TUMBLER")/tumbler_launch_cost
[ -x "$COST" ] || fail "$COST was not built"
"$COST" 500 50 > cost.log 2>&1 || fail "it failed: $(tail -5 cost.log)"
rows=$(grep -Ec '^\| [a-z].* \| [0-9]+\.[0-9]+ \|$' cost.log)
[ "$rows" -eq 3 ] || fail "expected 3 timed kernels, got $rows: $(cat cost.log)"
if "$COST" 0 > bad.log 2>&1; then fail "n = 0 was accepted"; fi
grep -q "usage" bad.log || fail "no usage message: $(cat bad.log)"
