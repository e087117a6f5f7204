#!/usr/bin/env bash
# MPI: 1, 2 and 3 ranks give the digests of the threads backend; ranks that load different
# experiments all stop with a clear error; a killed rank stops the job and sigel resume (without
# MPI) finishes it with the uninterrupted digests. Usage: mpi_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# CI runs as root; one machine, more ranks than cores
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpi=(mpirun --oversubscribe)
# under the sanitize preset: Open MPI's own allocations are not ours to report
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"

cat >"$tmp/exp.toml" <<'TOML'
name = "mpi"
seed = 3
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.3
[evolution]
population = 12
generations = 4
min_length = 5
max_length = 40
TOML

"$sigel" run "$tmp/exp.toml" --out "$tmp/threads" --quiet >/dev/null
"$sigel" status "$tmp/threads" --json >"$tmp/threads.json"
for n in 1 2 3; do
  timeout 300 "${mpi[@]}" -n "$n" "$sigel" run "$tmp/exp.toml" --out "$tmp/ranks$n" --threads 1 --quiet >"$tmp/out$n.txt" 2>&1
  check "$n rank(s) exit 0" test $? -eq 0
  "$sigel" status "$tmp/ranks$n" --json >"$tmp/ranks$n.json"
  check "$n rank(s) give the threads digests" cmp -s "$tmp/threads.json" "$tmp/ranks$n.json"
done
check "3 ranks: rank 0 counts the other ranks' threads as workers" grep -q "2 workers" "$tmp/out3.txt"

# every rank checks that it loaded the same experiment
sed 's/duration = 0.3/duration = 0.4/' "$tmp/exp.toml" >"$tmp/other.toml"
timeout 120 "${mpi[@]}" -n 1 "$sigel" run "$tmp/exp.toml" --out "$tmp/mismatch" --quiet : \
  -n 1 "$sigel" run "$tmp/other.toml" --out "$tmp/mismatch" --quiet >"$tmp/mismatch.txt" 2>&1
check "a mismatch fails the job" test $? -ne 0
check "a mismatch is a clear error" grep -q "rank 1 loaded a different experiment than rank 0" "$tmp/mismatch.txt"

# a rank killed mid-run stops the job; the store is intact and resume finishes the work
sed 's/generations = 4/generations = 40/' "$tmp/exp.toml" >"$tmp/long.toml"
"$sigel" run "$tmp/long.toml" --out "$tmp/long-threads" --quiet >/dev/null
"$sigel" status "$tmp/long-threads" --json >"$tmp/long-threads.json"
timeout 300 "${mpi[@]}" -n 3 "$sigel" run "$tmp/long.toml" --out "$tmp/killed" --threads 1 --quiet >"$tmp/killed.txt" 2>&1 &
job=$!
for _ in $(seq 1 100); do
  [ -f "$tmp/killed/sigel.db" ] && break
  sleep 0.05
done
sleep 0.5
victim=""
for pid in $(pgrep -f "sigel run $tmp/long.toml --out $tmp/killed"); do
  # a worker rank: not rank 0, which holds the folder's lock
  if ! grep -q "$tmp/killed/sigel.lock" <(ls -l /proc/"$pid"/fd 2>/dev/null); then victim=$pid; fi
done
check "found a worker rank to kill" test -n "$victim"
[ -n "$victim" ] && kill -9 "$victim"
wait "$job"
check "the job stops when a rank dies" test $? -ne 0
"$sigel" resume "$tmp/killed" --quiet >/dev/null
check "resume without MPI exits 0" test $? -eq 0
"$sigel" status "$tmp/killed" --json >"$tmp/killed.json"
check "resumed after a lost rank: the uninterrupted digests" cmp -s "$tmp/long-threads.json" "$tmp/killed.json"

finish mpi
