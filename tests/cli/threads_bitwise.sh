# Results do not depend on the number of OpenMP threads: bitwise equal.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out t1 --kokkos-threads=1 > t1.log
"$TUMBLER" run "$SCENE" --out t2 --kokkos-threads=2 > t2.log
same_final_state t1 t2
