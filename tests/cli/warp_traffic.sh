# perf/warp_traffic.cpp, the model of the device pair kernels' memory
# traffic: its self-test (hand-counted sectors of a 2-warp bed in each
# layout, coalesced and strided requests, the LRU), then a short ci bed in
# every layout, strategy, order and precision (the ci scene poured for 0.12
# s, a third of its slots touching), with an L2 too small for it:
# load efficiencies in (0, 1], DRAM and footprint bytes no more than the L2's,
# padding only in the slot-major layout, which coalesces the slot tables
# better than CSR rows; a bad path is a clear error. No timings.
source "$(dirname "$0")/common.sh"
MODEL=$(dirname "$TUMBLER")/tumbler_warp_traffic
[ -x "$MODEL" ] || fail "$MODEL was not built"
"$MODEL" --self-test > self.log 2>&1 || fail "the self-test: $(grep -v '^ok' self.log)"
grep -q "^self-test passed" self.log || fail "the self-test: $(cat self.log)"
"$TUMBLER" run "$SCENE" --out bed --set time.duration=0.15 --max-steps 24000 > run.log
"$MODEL" bed --label ci --csv t.csv --orders cell,gid,species-cell --l2-mib 0.05 > model.log 2>&1 ||
  fail "the model failed: $(tail -5 model.log)"
grep -q "a model, not a measurement" model.log || fail "the output does not say it is a model"
"$PY" - <<'PY' || fail "the model's figures: $(cat model.log)"
import csv
rows = list(csv.DictReader(open("t.csv")))
assert len(rows) == 3 * 4 * 3 * 2, len(rows)
num = lambda r, k: float(r[k])
for r in rows:
    assert 0 < num(r, "load_efficiency") <= 1, r
    assert num(r, "dram_read_bytes_pairs") <= num(r, "sector_bytes_pairs"), r
    assert num(r, "footprint_bytes_pairs") <= num(r, "sector_bytes_pairs"), r
    assert num(r, "dram_bytes_step") > 0, r  # the bed does not fit in 0.05 MiB
    assert num(r, "modelled_rate_step") > 0 and 0 < num(r, "lane_use") <= 1, r
    assert (num(r, "padding") == 1) == (r["layout"] != "ell"), r
key = lambda r: (r["order"], r["pairs"], r["real"])
csr = {key(r): r for r in rows if r["layout"] == "csr"}
for r in rows:
    if r["layout"] == "ell":
        assert num(r, "load_efficiency") > num(csr[key(r)], "load_efficiency"), (r, csr[key(r)])
PY
if "$MODEL" no-such-file.h5 > bad.log 2>&1; then fail "a missing checkpoint was accepted"; fi
grep -q "no-such-file.h5" bad.log || fail "the error does not name the file: $(cat bad.log)"
