# scripts/figures on a run too short for some figures draws what it can and
# says in one line why it skipped the rest; and it reads a run while it runs
# (tumbler.h5 is open for writing: HDF5's file lock must not refuse readers).
source "$(dirname "$0")/common.sh"
FIG="$TESTS/../analysis/figures.py"
"$TUMBLER" run "$SCENE" --out short --max-steps 400 > /dev/null
"$PY" "$FIG" short > fig.log 2>&1 || fail "figures of a 400-step run failed: $(tail -5 fig.log)"
! grep -q Traceback fig.log || fail "figures printed a traceback: $(grep -A3 Traceback fig.log)"
grep -q "wrote .*short/series.png" fig.log || fail "no series.png for a short run"
# a running run
"$TUMBLER" run "$SCENE" --out live --set time.duration=20 --set output.series_every=0.0005 > live.log 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
for _ in $(seq 120); do
  env -u HDF5_USE_FILE_LOCKING "$PY" -c "import sys; sys.path.insert(0, '$TESTS/../analysis'); import tumbler_h5 as t; \
sys.exit(0 if len(t.Run('live').series('time')) >= 3 else 1)" 2>/dev/null && break
  sleep 0.5
done
kill -0 $pid || fail "the live run ended before the check: $(tail -3 live.log)"
env -u HDF5_USE_FILE_LOCKING "$PY" "$FIG" live --only series,iseg > live_fig.log 2>&1 || fail "figures of a running run: $(tail -5 live_fig.log)"
grep -q "wrote .*live/series.png" live_fig.log || fail "no series.png of the running run"
kill -TERM $pid; wait $pid || true
echo "figures_short: ok"
