#!/usr/bin/env bash
# Soak: one experiment killed with SIGKILL at 20 moments, resumed after each kill alternately on
# threads and under MPI (2 ranks), ends with exactly the digests of the run never interrupted.
# The moments are write statements of the store (SIGEL_FAULT_AT_STATEMENT, the hook of
# fault_test.sh), not times: the test does the same on a loaded machine as on an idle one.
# Then a full disk (a 300 KB tmpfs) and a read-only output folder give clear errors and leave the
# store readable, and the folder, copied to room, resumes to its uninterrupted digests. The disk
# parts need root and tmpfs mounts (CI has both); elsewhere they are skipped with a message.
# Usage: soak_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
tmp=$(mktemp -d)
mounted=""
cleanup() {
  pkill -9 -f -- "$tmp/" 2>/dev/null
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"  # Open MPI's allocations are not ours
have_mpi=0
command -v mpirun >/dev/null && have_mpi=1

cat >"$tmp/exp.toml" <<'TOML'
name = "soak"
seed = 21
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 1.0
[evolution]
population = 12
generations = 300
min_length = 5
max_length = 40
TOML
# at least this many write statements to kill at (lib.sh)
statements=$(write_statements "$sigel" "$tmp/exp.toml" "$tmp" 1024 16)
check "the run has write statements to kill at ($statements)" test "$statements" -ge 1000

"$sigel" run "$tmp/exp.toml" --out "$tmp/ref" --threads 2 --quiet >/dev/null
"$sigel" status "$tmp/ref" --json >"$tmp/ref.json"
check "reference run finished" grep -q '"finished":true' "$tmp/ref.json"

dir="$tmp/soak"
interrupted=0
done_statements=0
for i in $(seq 1 20); do
  # each process is killed at its own k-th write statement, k from an LCG (the same kills in
  # every run of the test); the 20 k add up to 80 % of the count found above, and each resume
  # first writes again what its kill cut short, so every kill interrupts the run
  k=$((statements * 4 * (500 + (i * 7919) % 1000) / 100000))
  done_statements=$((done_statements + k))
  if [ "$i" -eq 1 ]; then
    code=$(SIGEL_FAULT_AT_STATEMENT=$k "$sigel" run "$tmp/exp.toml" --out "$dir" --threads 2 --quiet >/dev/null 2>&1; echo $?)
    how="run"
  elif [ $((i % 2)) -eq 0 ] && [ "$have_mpi" -eq 1 ]; then
    # every rank gets the variable; rank 0 alone writes the store, and mpirun ends the other and
    # exits as rank 0 did (137)
    code=$(mpirun --oversubscribe -n 2 -x SIGEL_FAULT_AT_STATEMENT="$k" "$sigel" resume "$dir" --threads 1 --quiet \
      >/dev/null 2>&1; echo $?)
    how="resume, MPI"
  else
    code=$(SIGEL_FAULT_AT_STATEMENT=$k "$sigel" resume "$dir" --threads 2 --quiet >/dev/null 2>&1; echo $?)
    how="resume, threads"
  fi
  check "kill $i ($how): killed at its write statement $k ($code)" test "$code" -eq 137
  "$sigel" status "$dir" --json >"$tmp/now.json" 2>/dev/null
  if grep -q '"finished":false' "$tmp/now.json"; then interrupted=$((interrupted + 1)); fi
done
"$sigel" resume "$dir" --quiet >/dev/null 2>"$tmp/err.txt"
check "the last resume exits 0 ($(head -c 200 "$tmp/err.txt"))" test $? -eq 0
"$sigel" status "$dir" --json >"$tmp/soak.json"
check "20 kills, each resumed (threads and MPI alternately): the uninterrupted digests" cmp -s "$tmp/ref.json" "$tmp/soak.json"
check "each of the 20 kills interrupted the run ($interrupted)" test "$interrupted" -eq 20
echo "soak: 20 kills after $done_statements write statements in all; the run has at least $statements"

# a full disk, then a read-only folder
if [ "$(id -u)" -ne 0 ] || ! mkdir -p "$tmp/small" || ! mount -t tmpfs -o size=300k tmpfs "$tmp/small" 2>/dev/null; then
  echo "soak: skipped the full and read-only disk (needs root and a tmpfs mount)"
  finish soak
  exit
fi
mounted="$tmp/small"
sed -e 's/population = 12/population = 40/' -e 's/min_length = 5/min_length = 50/' -e 's/max_length = 40/max_length = 200/' \
  -e 's/duration = 1.0/duration = 0.1/' -e 's/generations = 300/generations = 40/' \
  "$tmp/exp.toml" >"$tmp/big.toml"
"$sigel" run "$tmp/big.toml" --out "$tmp/bigref" --threads 2 --quiet >/dev/null
"$sigel" status "$tmp/bigref" --json >"$tmp/bigref.json"
"$sigel" run "$tmp/big.toml" --out "$mounted/full" --threads 2 --quiet >/dev/null 2>"$tmp/full.txt"
check "a full disk stops the run with exit 1" test $? -eq 1
check "and says so ($(head -n 1 "$tmp/full.txt"))" grep -q "sigel.db: the disk is full (.*); what is stored is intact: free some space, then sigel resume $mounted/full" "$tmp/full.txt"
"$sigel" status "$mounted/full" >"$tmp/full_status.txt"
check "the store on the full disk is readable" test $? -eq 0
check "and holds the generations before the disk filled" grep -q "^run 0: generation [0-9]*/40" "$tmp/full_status.txt"
if mount -o remount,ro "$mounted" 2>/dev/null; then
  "$sigel" resume "$mounted/full" --quiet 2>"$tmp/ro.txt"
  check "resume in a read-only folder exits 1" test $? -eq 1
  check "and says why ($(head -n 1 "$tmp/ro.txt"))" grep -q "sigel.lock: cannot create the lock file (Read-only file system); a writer needs a writable output folder" "$tmp/ro.txt"
  "$sigel" export "$mounted/full" --best >/dev/null
  check "the read-only store is still readable (export)" test $? -eq 0
else
  echo "soak: skipped the read-only folder (the tmpfs cannot be remounted read-only here)"
fi
cp -r "$mounted/full" "$tmp/moved"
"$sigel" resume "$tmp/moved" --threads 2 --quiet >/dev/null 2>"$tmp/moved.txt"
check "copied to room, it resumes ($(head -c 200 "$tmp/moved.txt"))" test $? -eq 0
"$sigel" status "$tmp/moved" --json >"$tmp/moved.json"
check "to the digests of the run that never ran out of disk" cmp -s "$tmp/bigref.json" "$tmp/moved.json"
finish soak
