# Shared by scripts/patch-kokkos-cuda and scripts/patch-kokkos-hip (sourced,
# not run): edit() applies one tagged, idempotent edit to a Kokkos source
# tree. The caller sets `src` (the Kokkos source root) and `who` (its name,
# for messages).
# edit FILE TAG PYTHON: run PYTHON on the text of FILE (variable s) unless
# FILE already contains TAG; the edit must change the file and add TAG.
edit() {
  local file=$src/$1 tag=$2 code=$3
  if grep -qF -- "$tag" "$file"; then return 0; fi
  WHO=$who python3 - "$file" "$tag" "$code" <<'PY'
import os, sys
who = os.environ["WHO"]
path, tag, code = sys.argv[1:4]
s = open(path).read()
orig = s
def sub(old, new, count=1):
    global s
    if s.count(old) < 1:
        sys.exit(f"{who}: {path}: text not found:\n{old}")
    s = s.replace(old, new, count)
exec(code)
if s == orig or tag not in s:
    sys.exit(f"{who}: {path}: edit '{tag}' did not apply")
open(path, "w").write(s)
PY
  echo "[$who] patched $1 ($tag)"
}

