# The float build of the pipeline runs a scene end to end.
source "$(dirname "$0")/common.sh"
"$TUMBLER" run "$SCENE" --out f --set precision=float > f.log
grep -q "^done" f.log || fail "float run did not finish"
