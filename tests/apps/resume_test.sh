#!/usr/bin/env bash
# Crash safety: a run killed with SIGKILL at 10 moments, each resumed, ends with exactly the
# digests of the same run never interrupted; Ctrl-C stops at a generation boundary; a second
# writer is refused. Usage: resume_test.sh PATH/TO/sigel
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

start=$(date +%s.%N)
"$sigel" run "$tmp/exp.toml" --out "$tmp/ref" --threads 2 --quiet >/dev/null
end=$(date +%s.%N)
"$sigel" status "$tmp/ref" --json >"$tmp/ref.json"
check "reference run finished" grep -q '"finished":true' "$tmp/ref.json"
span=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", (b - a) }')

wait_for_db() {  # the database exists once the run has started
  for _ in $(seq 1 200); do
    [ -f "$1/sigel.db" ] && return 0
    sleep 0.05
  done
  return 1
}

interrupted=0
for i in $(seq 1 10); do
  # moments spread over the whole run, from an LCG so that every CI run kills at the same ones
  delay=$(awk -v i="$i" -v s="$span" 'BEGIN { x = (i * 7919) % 1000; printf "%.3f", s * 0.7 * x / 1000 }')
  "$sigel" run "$tmp/exp.toml" --out "$tmp/k$i" --threads 2 --quiet >/dev/null 2>&1 &
  pid=$!
  wait_for_db "$tmp/k$i"
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if "$sigel" status "$tmp/k$i" --json 2>/dev/null | grep -q '"finished":false'; then interrupted=$((interrupted + 1)); fi
  threads=$(( (i % 2) + 1 ))
  "$sigel" resume "$tmp/k$i" --threads "$threads" --quiet >/dev/null 2>"$tmp/err$i.txt"
  check "resume $i exits 0" test $? -eq 0
  "$sigel" status "$tmp/k$i" --json >"$tmp/k$i.json"
  check "killed after ${delay}s and resumed on $threads thread(s): same digests" cmp -s "$tmp/ref.json" "$tmp/k$i.json"
done

# the test is not vacuous: most kills hit a run in the middle
check "at least 5 of the 10 kills interrupted a run ($interrupted)" test "$interrupted" -ge 5

# Ctrl-C: stops at the next generation boundary and says how to resume
sed 's/generations = 30/generations = 100000/' "$tmp/exp.toml" >"$tmp/long.toml"
"$sigel" run "$tmp/long.toml" --out "$tmp/int" --quiet >"$tmp/int.txt" 2>&1 &
pid=$!
wait_for_db "$tmp/int"
sleep 1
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
