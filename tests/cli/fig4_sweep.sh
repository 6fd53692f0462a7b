# scripts/fig4, the Fig. 4 sweep driver, on a tiny case (the ci bed at 300
# rpm: rotations of 0.2 s): it runs the spin-up a rotation at a time, is
# killed with SIGKILL mid-run, resumes from the case's checkpoints, finishes
# the window, writes the figure and the table with each case's own window,
# and on a second call skips the finished case.
source "$(dirname "$0")/common.sh"
export OMP_NUM_THREADS=1
mkdir -p in
sed -e 's/^rpm = 15.0/rpm = 300.0/' -e 's/^snapshot_every = 0.025/snapshot_every = 0.02/' "$SCENE" > in/fig4_tiny.toml
sweep=(-u "$TESTS/../scripts/fig4" --cases tiny --inputs in --dir sweep --window 0.2 --max-spinup 0.6 --tumbler "$TUMBLER")
# killed while its first stretch runs (after its first checkpoint)
setsid "$PY" "${sweep[@]}" > first.log 2>&1 &
pid=$!
for _ in $(seq 600); do
  ls sweep/tiny/run/checkpoint-*.h5 >/dev/null 2>&1 && break
  sleep 0.1
done
kill -9 -- -"$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
ls sweep/tiny/run/checkpoint-*.h5 >/dev/null 2>&1 || fail "no checkpoint before the kill: $(tail -3 first.log)"
grep -q '"phase": "done"' sweep/tiny/sweep.json 2>/dev/null && fail "the case finished before it was killed"
"$PY" "${sweep[@]}" > second.log 2>&1 || fail "resumed sweep: $(tail -5 second.log)"
grep -q -- "--restart sweep/tiny/run" second.log || fail "the resumed sweep did not continue from the checkpoints: $(grep fig4 second.log)"
"$PY" - <<'PY'
import json, csv
s = json.load(open("sweep/tiny/sweep.json"))
assert s["phase"] == "done", s
assert 0 < s["t_stationary"] <= 0.6 + 1e-9, s
assert s["wall_s"] > 0 and s["stretches"], s
rows = list(csv.DictReader(open("sweep/fig4_summary.csv")))
assert rows, "empty summary"
t0, t1 = float(rows[0]["t_start_s"]), float(rows[0]["t_end_s"])
assert s["t_stationary"] - 1e-6 <= t0 < t1 <= s["t_stationary"] + 0.2 + 1e-6, (t0, t1, s)
PY
[ -s sweep/fig4.png ] || fail "no figure"
"$PY" "${sweep[@]}" > third.log 2>&1 || fail "third call: $(tail -3 third.log)"
grep -q "tiny: done" third.log || fail "a finished case was not skipped: $(head -3 third.log)"
grep -q "tumbler.*run" third.log && fail "a finished case ran again"
echo "fig4_sweep: OK"
