# tumbler's OpenMP defaults (src/app/openmp_defaults.hpp): with nothing set,
# threads wait passively and are not bound, libgomp really runs that way (the
# program restarts itself once to make it so), and Kokkos does not warn; a
# value the user sets wins; the user's own binding keeps all its threads; the
# restart works under mpirun.
source "$(dirname "$0")/common.sh"
bare=(env -u OMP_PROC_BIND -u OMP_PLACES -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u TUMBLER_OPENMP_DEFAULTS)
"${bare[@]}" OMP_DISPLAY_ENV=true "$TUMBLER" info > info.out 2> info.err
grep -q "OMP_WAIT_POLICY=passive (tumbler's default), OMP_PROC_BIND=false (tumbler's default)" info.out ||
  fail "defaults not reported: $(grep OpenMP: info.out)"
grep -q WARNING info.err info.out && fail "Kokkos still warns: $(grep WARNING info.err info.out)"
# libgomp prints its settings when it loads: once before the restart, once after
[ "$(grep -c "OMP_WAIT_POLICY = " info.err)" = 2 ] || fail "expected one restart: $(grep "OMP_WAIT" info.err)"
grep "OMP_WAIT_POLICY = " info.err | tail -1 | grep -q PASSIVE || fail "libgomp does not wait passively: $(grep OMP_WAIT info.err)"
grep "OMP_PROC_BIND = " info.err | tail -1 | grep -q FALSE || fail "libgomp binds: $(grep OMP_PROC_BIND info.err)"

"${bare[@]}" OMP_WAIT_POLICY=active "$TUMBLER" info > active.out 2>&1
grep -q "OMP_WAIT_POLICY=active, OMP_PROC_BIND=false (tumbler's default)" active.out ||
  fail "the user's wait policy did not win: $(grep OpenMP: active.out)"

# the user's binding: no restart (it would inherit the one core libgomp bound the first thread to)
"${bare[@]}" OMP_PROC_BIND=spread OMP_PLACES=threads OMP_NUM_THREADS=2 "$TUMBLER" info > bound.out 2>&1
grep -q "OMP_PROC_BIND=spread, 2 threads" bound.out || fail "the user's binding: $(grep OpenMP: bound.out)"

MPIRUN=${MPIRUN:-mpirun --oversubscribe $([ "$(id -u)" = 0 ] && echo --allow-run-as-root)}
"${bare[@]}" OMP_NUM_THREADS=1 $MPIRUN -np 2 "$TUMBLER" run "$SCENE" --max-steps 50 --out m > m.log 2>&1 ||
  fail "mpirun -np 2 with tumbler's defaults: $(tail -5 m.log)"
grep -q "done: 50 steps" m.log || fail "mpirun run did not finish: $(tail -5 m.log)"
echo "openmp_defaults: OK"
