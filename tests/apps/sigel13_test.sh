#!/usr/bin/env bash
# SIGEL 1.3's robots and programs on the command line (docs/sigel13.md): .rrb robots
# described, converted and evaluated, the sigel-1.3 profile's drive numbering, PROGRAM BEGIN
# blocks. Reads ../shared/sigel13; exits 77 (skipped) where it is absent.
# Usage: sigel13_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
src="$2"
s13="$src/../shared/sigel13"
if [ ! -d "$s13/robots" ]; then
  echo "SKIP: $s13 is absent: SIGEL 1.3's robots and programs are not tested"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
walker="$s13/robots/walker/walker.rrb"

# under the profile the best walker program drives SIGEL's drives 16, 1, 10, 16, 10; without it
# the same register values select 14, 17, 8, 14, 8
"$sigel" vm run "$s13/programs/walker_1.txt" --compat sigel-1.3 --sensors 18 --actuators 18 --move-time 1 \
  --duration 5 | sed -n 's/^t=.*MOVE actuator \([0-9]*\) .*/\1/p' | head -n 5 | tr '\n' ' ' >"$tmp/sigel13.txt"
check "profile: first five MOVEs 16 1 10 16 10 ($(cat "$tmp/sigel13.txt"))" test "$(cat "$tmp/sigel13.txt")" = "16 1 10 16 10 "
"$sigel" vm run "$s13/programs/walker_1.txt" --sensors 18 --actuators 18 --move-time 1 \
  --duration 5 | sed -n 's/^t=.*MOVE actuator \([0-9]*\) .*/\1/p' | head -n 5 | tr '\n' ' ' >"$tmp/none.txt"
check "default: first five MOVEs 14 17 8 14 8 ($(cat "$tmp/none.txt"))" test "$(cat "$tmp/none.txt")" = "14 17 8 14 8 "

# the robot with SIGEL's numbering: drives in drive order, sensors in sensor order
"$sigel" robots --model "$walker" >"$tmp/robot.txt"
check "robots --model: 18 drives" grep -q "^  actuators (MOVE): 18$" "$tmp/robot.txt"
check "robots --model: drive 0 is the first drive" grep -q "^      0  leg6Joint3Drive (joint leg6Joint3)$" "$tmp/robot.txt"
check "robots --model: channel 0 is the first sensor's joint" grep -q "^      0  leg6Joint2$" "$tmp/robot.txt"
check "robots --model: it stands" grep -Eq "^  start: qpos0, settled in [0-9.]+ s at torso height 0\.9[0-9]* m$" "$tmp/robot.txt"

# convert writes an MJCF that loads on its own, with the same numbering
"$sigel" convert "$walker" --out "$tmp/walker.xml" >"$tmp/convert.txt"
check "convert exits 0" test $? -eq 0
check "convert summary" grep -q "18 actuators, 18 sensor channels" "$tmp/convert.txt"
"$sigel" robots --model "$tmp/walker.xml" | grep -E '^ +[0-9]+  ' >"$tmp/xml-numbers.txt"
grep -E '^ +[0-9]+  ' "$tmp/robot.txt" >"$tmp/rrb-numbers.txt"
check "the converted MJCF keeps the numbering" cmp -s "$tmp/xml-numbers.txt" "$tmp/rrb-numbers.txt"
"$sigel" convert "$src/robots/quadruped.xml" --out "$tmp/x.xml" 2>"$tmp/err.txt"
check "convert refuses a non-.rrb file" grep -q "^sigel: error: .*quadruped.xml: sigel convert reads SIGEL 1.3 robots (.rrb)" "$tmp/err.txt"

# SIGEL's insect program walks its imported robot under the profile, and falls without it
"$sigel" eval "$s13/robots/insect/insect.rrb" "$s13/programs/insect_0.txt" \
  --experiment "$src/experiments/sigel13/insect.toml" --json >"$tmp/insect.json"
check "insect program under the profile: lasts the 60 s" grep -q '"end_reason":"duration"' "$tmp/insect.json"
check "insect program under the profile: fitness above 0.1" \
  awk -F'"fitness":' '{ split($2, a, ","); exit !(a[1] > 0.1) }' "$tmp/insect.json"
sed 's/compat = "sigel-1.3"/compat = "none"/' "$src/experiments/sigel13/insect.toml" >"$tmp/none.toml"
sed -i "s#\.\./\.\./\.\./shared#$src/../shared#" "$tmp/none.toml"
"$sigel" eval "$s13/robots/insect/insect.rrb" "$s13/programs/insect_0.txt" --experiment "$tmp/none.toml" \
  --json >"$tmp/insect-none.json"
check "insect program without the profile: falls" grep -q '"end_reason":"height_band"' "$tmp/insect-none.json"

# SIGEL's pool text: one program per PROGRAM BEGIN block; a command taking one refuses two
{
  echo "POPULATIONSIZE=2"
  echo "NAME=1"
  echo "PROGRAM BEGIN{"
  cat "$s13/programs/insect_0.txt"
  echo "}PROGRAM END;"
  echo "NAME=2"
  echo "PROGRAM BEGIN{"
  cat "$s13/programs/walker_1.txt"
  echo "}PROGRAM END;"
} >"$tmp/pool.pol"
"$sigel" vm run "$tmp/pool.pol" --compat sigel-1.3 2>"$tmp/err.txt"
check "two blocks for one program: exit 1" test $? -eq 1
check "two blocks for one program: says so" grep -q "holds 2 programs" "$tmp/err.txt"
sed -e "s#\.\./\.\./\.\./shared/sigel13/programs/insect_0.txt#$tmp/pool.pol#" \
  -e "s#\.\./\.\./\.\./shared#$src/../shared#" "$src/experiments/sigel13/insect.toml" >"$tmp/seeded.toml"
"$sigel" check "$tmp/seeded.toml" >"$tmp/check.txt"
check "an experiment imports a pool file's programs" grep -q "^  init.import: 2 program(s) from $tmp/pool.pol, 10 of the population$" "$tmp/check.txt"
printf 'PROGRAM BEGIN{\nADD 1,2\n' >"$tmp/broken.pol"
sed -i "s#$tmp/pool.pol#$tmp/broken.pol#" "$tmp/seeded.toml"
"$sigel" check "$tmp/seeded.toml" 2>"$tmp/err.txt"
check "sigel check reads the imports: an open block is an error" \
  grep -q "^sigel: error: $tmp/broken.pol:1:1: PROGRAM BEGIN without a PROGRAM END" "$tmp/err.txt"

finish sigel13
