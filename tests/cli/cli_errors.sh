# Command-line behaviour: clear errors, exit codes, info.
source "$(dirname "$0")/common.sh"
rc=0; "$TUMBLER" run "$SCENE" --set tumbler.rmp=3 > out.log 2> err.log || rc=$?
[ "$rc" = 2 ] || fail "bad key: exit code $rc"
grep -q "tumbler.rmp" err.log && grep -q "did you mean 'rpm'" err.log || fail "bad key message: $(cat err.log)"
rc=0; "$TUMBLER" run "$SCENE" --set time.dt=1e-3 > out.log 2> err.log || rc=$?
[ "$rc" = 2 ] && grep -q "stability bound" err.log || fail "dt guard: $(cat err.log)"
rc=0; "$TUMBLER" run /no/such.toml > out.log 2> err.log || rc=$?
[ "$rc" = 2 ] && grep -q "/no/such.toml" err.log || fail "missing file"
"$TUMBLER" run "$SCENE" --out once --max-steps 10 > out.log
rc=0; "$TUMBLER" run "$SCENE" --out once --max-steps 10 > out.log 2> err.log || rc=$?
[ "$rc" = 2 ] && grep -q -- "--force" err.log || fail "existing output directory not protected"
"$TUMBLER" run "$SCENE" --out once --max-steps 10 --force > out.log || fail "--force"
rc=0; "$TUMBLER" run --restart once --set time.dt=1e-6 > out.log 2> err.log || rc=$?
[ "$rc" = 2 ] && grep -q "time.dt: a restart keeps the checkpoint's time step" err.log || fail "restart with another dt: $(cat err.log)"
"$TUMBLER" check "$SCENE" | grep -q "small-small" || fail "check prints constants"
"$TUMBLER" info > info.log
grep -q "default execution space: OpenMP" info.log || fail "OpenMP is not the default: $(cat info.log)"
grep -q "backends:.*Serial" info.log || fail "Serial not enabled"
grep -q "^MPI" info.log && grep -q "^HDF5" info.log || fail "versions missing"
"$TUMBLER" --version | grep -qE "^Kokkos [34]\.[0-9]+\.[0-9]+" || fail "--version"
# --help is tumbler's usage (Kokkos' options only behind --kokkos-help)
"$TUMBLER" --help > help.log 2>&1 || fail "--help exit code"
grep -q "^Usage: " help.log || fail "--help: no usage"
! grep -q "Kokkos command line arguments" help.log || fail "--help prints Kokkos' options"
"$TUMBLER" run --help > help.log 2>&1 && grep -q -- "--from" help.log || fail "run --help"
"$TUMBLER" --kokkos-help > khelp.log 2>&1 || fail "--kokkos-help exit code"
grep -qE "kokkos-(num-)?threads" khelp.log || fail "--kokkos-help does not list Kokkos' options"
# Kokkos' thread flag in both spellings (Kokkos 3: --kokkos-threads, Kokkos 4: --kokkos-num-threads)
for flag in --kokkos-threads=1 --kokkos-num-threads=1; do
  "$TUMBLER" info "$flag" 2>&1 | grep -q "concurrency 1" || fail "$flag not passed to Kokkos: $("$TUMBLER" info "$flag" 2>&1 | grep concurrency)"
done
