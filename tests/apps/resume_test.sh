#!/usr/bin/env bash
# Crash safety: a run killed with SIGKILL at 10 moments, each resumed, ends with exactly the
# digests of the same run never interrupted; Ctrl-C stops at a generation boundary; a second
# writer is refused. The moments are write statements of the store (SIGEL_FAULT_AT_STATEMENT, the
# hook of fault_test.sh), not times: the test does the same on a loaded machine as on an idle one.
# Usage: resume_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
tmp=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT

cat >"$tmp/exp.toml" <<'TOML'
name = "crash"
seed = 11
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.25
[evolution]
population = 12
generations = 30
min_length = 5
max_length = 40
TOML

# at least this many write statements to kill at (lib.sh)
statements=$(write_statements "$sigel" "$tmp/exp.toml" "$tmp" 64 64)
check "the run has write statements to kill at ($statements)" test "$statements" -ge 100

"$sigel" run "$tmp/exp.toml" --out "$tmp/ref" --threads 2 --quiet >/dev/null
"$sigel" status "$tmp/ref" --json >"$tmp/ref.json"
check "reference run finished" grep -q '"finished":true' "$tmp/ref.json"

wait_for_db() {  # the database exists once the run has started
  for _ in $(seq 1 200); do
    [ -f "$1/sigel.db" ] && return 0
    sleep 0.05
  done
  return 1
}

kills=""
for i in $(seq 1 10); do
  # statements spread over the whole run, from an LCG so that every CI run kills at the same ones
  at=$(((statements - 1) * ((i * 7919) % 1000) / 1000 + 1))
  kills="$kills $at"
  code=$(SIGEL_FAULT_AT_STATEMENT=$at "$sigel" run "$tmp/exp.toml" --out "$tmp/k$i" --threads 2 --quiet \
    >/dev/null 2>&1; echo $?)
  check "kill $i: killed at write statement $at of $statements ($code)" test "$code" -eq 137
  if [ -f "$tmp/k$i/sigel.db" ]; then
    check "kill $i: the run is stored unfinished" grep -q '"finished":false' <("$sigel" status "$tmp/k$i" --json 2>&1)
    threads=$(((i % 2) + 1))
    "$sigel" resume "$tmp/k$i" --threads "$threads" --quiet >/dev/null 2>"$tmp/err$i.txt"
    check "resume $i exits 0 ($(head -c 200 "$tmp/err$i.txt"))" test $? -eq 0
  else  # killed while its database was being built: nothing to resume, it starts again
    threads=2
    "$sigel" run "$tmp/exp.toml" --out "$tmp/k$i" --threads 2 --quiet >/dev/null 2>"$tmp/err$i.txt"
    check "run $i started again exits 0 ($(head -c 200 "$tmp/err$i.txt"))" test $? -eq 0
  fi
  "$sigel" status "$tmp/k$i" --json >"$tmp/k$i.json"
  check "killed at statement $at and resumed on $threads thread(s): same digests" cmp -s "$tmp/ref.json" "$tmp/k$i.json"
done
echo "resume: killed at write statements$kills of $statements"

# Ctrl-C: stops at the next generation boundary and says how to resume
sed 's/generations = 30/generations = 100000/' "$tmp/exp.toml" >"$tmp/long.toml"
"$sigel" run "$tmp/long.toml" --out "$tmp/int" --quiet >"$tmp/int.txt" 2>&1 &
pid=$!
wait_for_db "$tmp/int"
# under way: a generation stored (the handler of Ctrl-C is installed long before)
for _ in $(seq 1 600); do
  "$sigel" status "$tmp/int" 2>/dev/null | grep -q "^run 0: generation [1-9]" && break
  sleep 0.05
done
# a second writer is refused while the first holds the folder
"$sigel" resume "$tmp/int" --quiet 2>"$tmp/lock.txt"
check "a second writer exits 1" test $? -eq 1
check "a second writer is told the folder is in use" grep -q "in use by another sigel process" "$tmp/lock.txt"
kill -INT "$pid"
wait "$pid"
code=$?
check "Ctrl-C exits 1" test "$code" -eq 1
check "Ctrl-C says how to resume" grep -q "continue with: [^ ]*sigel resume $tmp/int$" "$tmp/int.txt"
"$sigel" status "$tmp/int" >"$tmp/int_status.txt"
check "the interrupted run is stored and unfinished" grep -q "^run 0: generation [0-9]*/100000, best" "$tmp/int_status.txt"

finish resume
