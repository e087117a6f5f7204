#!/usr/bin/env bash
# The command line on real models from ../shared/models (Menagerie, dm_control, Gymnasium), used
# unedited: sigel check loads each, names it by the model's own name and reports its settle.
# Exits 77 (skipped) where the folder is absent. Usage: shared_models_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
models="$2/../shared/models"
if [ ! -d "$models" ]; then
  echo "SKIP: no shared models at $models: the tests of third-party robot models are skipped"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# file | keyframe | the model's own name
while IFS='|' read -r file keyframe name; do
  printf '[robot]\nmodel = "%s"\nkeyframe = "%s"\n' "$models/$file" "$keyframe" >"$tmp/exp.toml"
  "$sigel" check "$tmp/exp.toml" >"$tmp/check.txt" 2>"$tmp/err.txt"
  check "$file $keyframe: check exits 0" test $? -eq 0
  check "$file $keyframe: named $name" grep -q "ok: .*, robot $name (" "$tmp/check.txt"
  check "$file $keyframe: the settle is reported" \
    grep -Eq "^  start: (qpos0|keyframe \"${keyframe:-home}\"), (settled in [0-9.]+ s at|did not come to rest in 2 s \(max speed .*\),) torso height [0-9.]+ m( \\(the model.s keyframes: [a-z_, ]+; robot.keyframe starts from one\\))?$" \
    "$tmp/check.txt"
done <<'LIST'
menagerie_unitree_a1/scene.xml||a1 scene
menagerie_google_barkour_v0/scene.xml||barkour v0 scene
menagerie_google_barkour_v0/scene.xml|standing|barkour v0 scene
menagerie_google_barkour_v0/barkour_v0.urdf||barkour
gym_half_cheetah/half_cheetah.xml||cheetah
dmc_quadruped/quadruped.xml||quadruped
gym_humanoid/humanoid.xml||humanoid
LIST

# the eval JSON names the robot so too
"$sigel" eval "$models/menagerie_unitree_a1/scene.xml" "$2/experiments/programs/oscillator.txt" --duration 0.1 --json \
  >"$tmp/eval.json"
check "eval json names the model" grep -q '"robot":"a1 scene"' "$tmp/eval.json"

finish shared_models
