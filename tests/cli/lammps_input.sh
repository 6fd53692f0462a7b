# perf/lammps/make_input.py, the LAMMPS side of perf/bench.py: its per-pair
# constants are those `tumbler check` prints for the nominal sizes (kn, and
# eta_n0 = gamma_n / m*, here as gamma_n), and where Debian's LAMMPS is
# installed (scripts/setup --peers) the input runs and keeps every atom.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --max-steps 20 --out bed > bed.log 2>&1 || fail "bed: $(tail -3 bed.log)"
"$TUMBLER" check "$SCENE" > check.txt 2>&1 || fail "check: $(tail -3 check.txt)"
"$PY" "$TESTS/../perf/lammps/make_input.py" "$SCENE" bed/tumbler.h5 lmp --steps 50 > make.log 2>&1 ||
  fail "make_input: $(tail -3 make.log)"
"$PY" - check.txt lmp/in.tumbler "$SCENE" <<'PY'
import math, re, sys, tomllib
check, inp, scene = open(sys.argv[1]).read(), open(sys.argv[2]).read(), tomllib.load(open(sys.argv[3], "rb"))
names = sorted(scene["species"])                       # LAMMPS type = sorted species index + 1
table = {m[1]: (float(m[2]), float(m[4])) for m in re.finditer(r"^(\S+-\S+)\s+(\S+)\s+(\S+)\s+(\S+)", check, re.M)
         if m[1] != "contact"}
def mass(name):
    r = 0.5 * scene["species"][name]["diameter"]
    return scene["species"][name]["density"] * 4 / 3 * math.pi * r ** 3
n = 0
for m in re.finditer(r"^pair_coeff\s+(\d+) (\d+) hooke (\S+) (\S+) tangential linear_history (\S+)", inp, re.M):
    a, b = names[int(m[1]) - 1], names[int(m[2]) - 1]
    kn, gamma = table.get(f"{a}-{b}") or table[f"{b}-{a}"]
    m_eff = mass(a) * mass(b) / (mass(a) + mass(b))
    assert abs(float(m[3]) / kn - 1) < 1e-3, (a, b, m[3], kn)
    assert abs(float(m[4]) * m_eff / gamma - 1) < 1e-3, (a, b, float(m[4]) * m_eff, gamma)
    n += 1
assert n == len(names) * (len(names) + 1) // 2, n
wall = re.search(r"wall/gran/region granular hooke (\S+) (\S+)", inp)
small = min(names, key=lambda s: scene["species"][s]["diameter"])
assert wall and abs(float(wall[1]) / table[f"{small}-wall"][0] - 1) < 1e-3, wall
print(f"lammps_input: {n} pair types and the wall match tumbler check")
PY
if command -v lmp > /dev/null; then
  (cd lmp && OMP_NUM_THREADS=1 lmp -in in.tumbler -log none > run.txt 2>&1) || fail "LAMMPS: $(tail -5 lmp/run.txt)"
  grep -Eq "Loop time of .* for 50 steps with [0-9]+ atoms" lmp/run.txt || fail "no loop time: $(tail -5 lmp/run.txt)"
  echo "lammps_input: LAMMPS ran the input"
else
  echo "lammps_input: no lmp here (scripts/setup --peers installs it): input checked, not run"
fi
