#!/usr/bin/env bash
# Soak: one experiment killed with SIGKILL at 20 moments, resumed after each kill alternately on
# threads and under MPI (2 ranks), ends with exactly the digests of the run never interrupted.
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
start=$(date +%s.%N)
"$sigel" run "$tmp/exp.toml" --out "$tmp/ref" --threads 2 --quiet >/dev/null
span=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
"$sigel" status "$tmp/ref" --json >"$tmp/ref.json"
check "reference run finished" grep -q '"finished":true' "$tmp/ref.json"

dir="$tmp/soak"
"$sigel" run "$tmp/exp.toml" --out "$dir" --threads 2 --quiet >/dev/null 2>&1 &
interrupted=0
for i in $(seq 1 20); do
  # moments from an LCG, so that every run of the test kills at the same ones: on average the
  # 20 kills span 80 % of the uninterrupted run, however fast this build is
  delay=$(awk -v i="$i" -v s="$span" 'BEGIN { printf "%.2f", s * 0.04 * (0.5 + ((i * 7919) % 1000) / 1000) }')
  sleep "$delay"
  pkill -9 -f -- "$dir" 2>/dev/null
  wait 2>/dev/null  # (bash may say "Killed")
  "$sigel" status "$dir" --json >"$tmp/now.json" 2>/dev/null
  if grep -q '"finished":false' "$tmp/now.json"; then interrupted=$((interrupted + 1)); fi
  if [ $((i % 2)) -eq 0 ] && [ "$have_mpi" -eq 1 ]; then
    mpirun --oversubscribe -n 2 "$sigel" resume "$dir" --threads 1 --quiet >/dev/null 2>&1 &
  else
    "$sigel" resume "$dir" --threads 2 --quiet >/dev/null 2>&1 &
  fi
done
wait
"$sigel" resume "$dir" --quiet >/dev/null 2>"$tmp/err.txt"
check "the last resume exits 0 ($(head -c 200 "$tmp/err.txt"))" test $? -eq 0
"$sigel" status "$dir" --json >"$tmp/soak.json"
check "20 kills, each resumed (threads and MPI alternately): the uninterrupted digests" cmp -s "$tmp/ref.json" "$tmp/soak.json"
check "at least 15 of the 20 kills interrupted the run ($interrupted)" test "$interrupted" -ge 15
echo "soak: $interrupted of 20 kills interrupted the run (which takes ${span} s uninterrupted)"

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
