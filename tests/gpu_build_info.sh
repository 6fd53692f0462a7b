# A GPU build names its backend in `tumbler info`, with its GPU or without:
# where the device is missing (a compile-only machine) it still prints the
# compiled backends, then exits 1 with a message that names the default
# space, instead of a crash. Run by scripts/test:
#   bash tests/gpu_build_info.sh BUILD/tumbler CUDA|HIP
set -uo pipefail
bin=$1 backend=$2
out=$("$bin" info 2>/tmp/gpu_build_info.err); rc=$?
err=$(cat /tmp/gpu_build_info.err); rm -f /tmp/gpu_build_info.err
fail() { echo "FAIL: $bin info: $*" >&2; echo "$out" >&2; echo "$err" >&2; exit 1; }
grep -q "^backends: .*$backend" <<<"$out" || fail "does not name $backend"
if [ $rc = 0 ]; then
  echo "gpu_build_info: $bin runs here and names $backend"
else
  [ $rc = 1 ] || fail "exit $rc (a crash?) instead of 1"
  grep -q "Kokkos could not start its backends" <<<"$err" || fail "no clear message"
  grep -qi "this build runs on .*$backend\|this build runs on .*Cuda" <<<"$err" || fail "the message does not name the default space"
  echo "gpu_build_info: $bin names $backend and, without its device here, exits 1 with a clear message"
fi
