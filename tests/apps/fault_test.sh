#!/usr/bin/env bash
# Crash safety at every write: the store kills the process just before its N-th write statement
# (SIGEL_FAULT_AT_STATEMENT, a test hook) for every N of a whole run: the schema's creation, the
# imported generation 0, every generation of two runs. Each crashed run, resumed (or started again
# when it died before its database existed), ends with exactly the digests of the run never
# interrupted and the same individuals with the same ids and parents.
# Usage: fault_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cat >"$tmp/seed.txt" <<'PROGRAM'
LOAD 0,90
MOVE 1
DELAY 2
LOAD 0,-90
MOVE 1
PROGRAM
cat >"$tmp/exp.toml" <<TOML
name = "faults"
seed = 5
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.1
[evolution]
population = 6
generations = 3
min_length = 5
max_length = 20
[init]
import = "$tmp/seed.txt"
import_fraction = 0.5
TOML

"$sigel" run "$tmp/exp.toml" --out "$tmp/ref" --threads 2 --quiet >/dev/null
"$sigel" status "$tmp/ref" --json >"$tmp/ref.json"
"$sigel" export "$tmp/ref" --population >"$tmp/ref_population.txt"
check "reference run finished" grep -q '"finished":true' "$tmp/ref.json"

kills=0
before_db=0
n=1
while [ "$n" -le 1000 ]; do
  out="$tmp/k$n"
  # in a subshell that reports the death itself, so that bash prints no "Killed" line
  code=$(SIGEL_FAULT_AT_STATEMENT=$n "$sigel" run "$tmp/exp.toml" --out "$out" --threads 2 --quiet \
    >/dev/null 2>"$tmp/err.txt"; echo $?)
  if [ "$code" -eq 0 ]; then break; fi  # the whole run has fewer write statements than n
  check "statement $n: killed by the fault ($code)" test "$code" -eq 137
  kills=$((kills + 1))
  if [ -f "$out/sigel.db" ]; then
    "$sigel" resume "$out" --threads 2 --quiet >/dev/null 2>"$tmp/resume.txt"
    check "statement $n: resume exits 0 ($(head -c 300 "$tmp/resume.txt"))" test $? -eq 0
  else
    before_db=$((before_db + 1))
    "$sigel" resume "$out" --quiet >/dev/null 2>"$tmp/resume.txt"
    check "statement $n: resume without a database exits 1" test $? -eq 1
    check "statement $n: and says to start again" grep -q "start it again with sigel run" "$tmp/resume.txt"
    "$sigel" run "$tmp/exp.toml" --out "$out" --threads 2 --quiet >/dev/null 2>"$tmp/rerun.txt"
    check "statement $n: started again without --force" test $? -eq 0
  fi
  "$sigel" status "$out" --json >"$tmp/k.json" 2>&1
  check "statement $n: same digests as the uninterrupted run" cmp -s "$tmp/ref.json" "$tmp/k.json"
  # and the same individuals: ids, parents, origins
  "$sigel" export "$out" --population >"$tmp/k_population.txt" 2>&1
  check "statement $n: same final populations with the same lineage" cmp -s "$tmp/ref_population.txt" "$tmp/k_population.txt"
  check "statement $n: experiment.toml beside the database" test -f "$out/experiment.toml"
  rm -rf "$out"
  n=$((n + 1))
done

# not vacuous: the fault hit creation, both runs' generations, and the hook stops firing past the end
check "killed at $kills write statements (at least 60)" test "$kills" -ge 60
check "$before_db of them before the database existed (at least 3)" test "$before_db" -ge 3
check "a run past the last statement finishes with the same digests" cmp -s "$tmp/ref.json" <("$sigel" status "$tmp/k$n" --json)

echo "faults: killed at $kills write statements, $before_db before the database existed"
finish faults
