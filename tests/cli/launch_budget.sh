# The step's budget of Kokkos work, counted by perf/kokkos_counts.cpp on
# the CI scene (periodic, one rank, OpenMP backend, one thread), under both
# pair strategies. A steady step (no rebuild) allocates nothing, copies
# nothing, returns one value to the host (the displacement check that
# decides rebuilds: the integrate reduce) and launches at most:
#   once: 5 = integrate::both_halves (reduce), halo::copy_motion x 2 (the
#             periodic ghost images, one per side), forces::pairs, forces::sum
#   both: 4 = integrate::both_halves, halo::copy_motion x 2, forces
# (today's counts: a kernel added to the step fails here; raise the bound
# with the reason). Rebuild steps are counted and printed, not bounded.
# On this backend every memory space is the host, so no copy may appear at
# all; fences are not reported by Kokkos 3.4 and are printed only. The
# counted run ends bitwise in the state of an uncounted one.
source "$(dirname "$0")/common.sh"
COUNTS=$(dirname "$TUMBLER")/libtumbler_kokkos_counts.so
[ -f "$COUNTS" ] || fail "$COUNTS was not built"
export OMP_NUM_THREADS=1
for strategy in once both; do
  opts=(--max-steps 4000 --set neighbor.evaluate_pairs=$strategy)
  TUMBLER_COUNTS_OUT=$strategy.json KOKKOS_PROFILE_LIBRARY=$COUNTS "$TUMBLER" run "$SCENE" --out counted-$strategy \
    "${opts[@]}" > $strategy.log 2>&1 || fail "$strategy: the counted run failed: $(tail -5 $strategy.log)"
  grep -q "^kokkos counts: steady step" $strategy.log || fail "$strategy: no counts printed: $(tail -5 $strategy.log)"
  "$PY" - $strategy $strategy.json <<'PY' || fail "$strategy: over budget (counts: $WORK/$strategy.log)"
import json, sys
strategy, path = sys.argv[1:3]
bound = {"once": 5, "both": 4}[strategy]
c = json.load(open(path))
steady, rebuild = c["steady"], c["rebuild"]
s = steady["per_step"]
errors = []
def most(field):
    return s[field]["max"]
if steady["steps"] < 1000:
    errors.append(f"only {steady['steps']} steady steps counted")
if rebuild["steps"] < 1:
    errors.append("no rebuild step counted")
if most("launches") > bound:
    errors.append(f"{most('launches')} launches in a steady step, budget {bound}")
if most("allocations") > 0 or most("deallocations") > 0:
    errors.append(f"a steady step allocates: {s['allocation_labels']}")
copies = [f for f in s if f.startswith("copies_") or f == "fills"]
if any(most(f) > 0 for f in copies):
    errors.append(f"a steady step copies: {s['copies']}")
if most("parallel_scan") > 0:
    errors.append("a steady step scans")
if most("round_trips") > 1:
    errors.append(f"{most('round_trips')} host round trips in a steady step, budget 1")
named = {"reduce tumbler::integrate::both_halves", "reduce tumbler::integrate::first_half"}
others = [k for k in s["kernels"] if k.startswith("reduce ") and k not in named]
if others:
    errors.append(f"reductions to the host besides the displacement check: {others}")
r = rebuild["per_step"]
print(f"{strategy}: steady step ({steady['steps']} steps): {s['launches']['max']} launches "
      f"({s['parallel_for']['max']} for, {s['parallel_reduce']['max']} reduce), {s['round_trips']['max']} round trip, "
      f"{s['allocations']['max']} allocations, fences {s['fences']['max']}"
      f"{'' if c['fences_reported'] else ' (not reported by this Kokkos)'}; "
      f"rebuild step ({rebuild['steps']} steps): {r['launches']['max']} launches ({r['parallel_for']['max']} for, "
      f"{r['parallel_reduce']['max']} reduce, {r['parallel_scan']['max']} scan), {r['allocations']['max']} allocations "
      f"({r['bytes_allocated']['max']:.0f} bytes)")
for e in errors:
    print("over budget:", e, file=sys.stderr)
if errors:
    print("steady step kernels:", s["kernels"], file=sys.stderr)
sys.exit(1 if errors else 0)
PY
done
# the profile regions and the counting leave the trajectory alone
"$TUMBLER" run "$SCENE" --out plain --max-steps 4000 --set neighbor.evaluate_pairs=once > plain.log
same_final_state plain counted-once
