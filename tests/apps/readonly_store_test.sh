#!/usr/bin/env bash
# A store on read-only media: every reader (status, export, report, eval --best, render --best)
# reads it as it reads a writable copy, also a store killed mid-run whose log still holds
# generations; a writer is refused with a clear message and changes nothing; a log without its
# -shm file is refused rather than read as an older state. And a disk that fills while a new
# folder's database is built advises `sigel run`, not `resume`. Read-only media: a read-only
# tmpfs as root, a folder without write permission otherwise; where neither works (root without
# mounts) the media parts are skipped with a message. Usage: readonly_store_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel=$(realpath "$1")
tmp=$(mktemp -d)
mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null; done
  chmod -R u+w "$tmp" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

cat >"$tmp/small.toml" <<'TOML'
name = "small"
seed = 4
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
TOML
sed -e 's/generations = 3/generations = 100000/' "$tmp/small.toml" >"$tmp/long.toml"
"$sigel" run "$tmp/small.toml" --out "$tmp/finished" --quiet >/dev/null
# a run killed mid-way leaves generations in its write-ahead log (and the log's -shm index)
"$sigel" run "$tmp/long.toml" --out "$tmp/killed" --threads 1 --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  "$sigel" status "$tmp/killed" 2>/dev/null | grep -q "^run 0: generation [1-9]" && break
  sleep 0.1
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
check "the killed run left a write-ahead log with content" test -s "$tmp/killed/sigel.db-wal"
check "and its -shm file" test -f "$tmp/killed/sigel.db-shm"

# read-only media: a tmpfs remounted read-only as root; a folder without write permission otherwise
media=""
if [ "$(id -u)" -ne 0 ]; then
  media="a folder without write permission"
elif mkdir -p "$tmp/ro" && mount -t tmpfs -o size=4m tmpfs "$tmp/ro" 2>/dev/null; then
  mounts+=("$tmp/ro")
  media="a read-only tmpfs"
fi
if [ -z "$media" ]; then
  echo "readonly_store: skipped the read-only media (root without tmpfs mounts; chmod does not stop root)"
else
  mkdir -p "$tmp/ro"
  cp -r "$tmp/finished" "$tmp/ro/finished"
  cp -r "$tmp/killed" "$tmp/ro/killed"
  cp -r "$tmp/killed" "$tmp/ro/no_shm"
  rm "$tmp/ro/no_shm/sigel.db-shm"
  if [ -n "${mounts[*]}" ]; then mount -o remount,ro "$tmp/ro"; else chmod -R a-w "$tmp/ro"; fi
  check "the media are read-only ($media)" test ! -w "$tmp/ro/finished" -o "$(id -u)" -eq 0
  touch "$tmp/ro/finished/probe" 2>/dev/null
  check "nothing can be created there" test ! -e "$tmp/ro/finished/probe"
  sums=$(cd "$tmp/ro" && find . -type f -exec md5sum {} + | sort)

  for what in finished killed; do
    "$sigel" status "$tmp/$what" --json >"$tmp/$what.json"
    "$sigel" status "$tmp/ro/$what" --json >"$tmp/ro_$what.json" 2>"$tmp/err.txt"
    check "status of the $what store on $media ($(head -c 300 "$tmp/err.txt"))" cmp -s "$tmp/$what.json" "$tmp/ro_$what.json"
  done
  check "the killed store's log was read (a generation beyond 0)" grep -q '"generation":[1-9]' "$tmp/ro_killed.json"
  "$sigel" export "$tmp/finished" --population >"$tmp/population.txt"
  "$sigel" export "$tmp/ro/finished" --population >"$tmp/ro_population.txt" 2>"$tmp/err.txt"
  check "export --population ($(head -c 300 "$tmp/err.txt"))" cmp -s "$tmp/population.txt" "$tmp/ro_population.txt"
  "$sigel" export "$tmp/ro/finished" --best >"$tmp/ro_best.txt" 2>"$tmp/err.txt"
  check "export --best ($(head -c 300 "$tmp/err.txt"))" grep -q "^# sigel best program of" "$tmp/ro_best.txt"
  "$sigel" report "$tmp/ro/finished" --out "$tmp/report.html" >/dev/null 2>"$tmp/err.txt"
  check "report ($(head -c 300 "$tmp/err.txt"))" test -s "$tmp/report.html"
  "$sigel" eval "$tmp/ro/finished" --best >"$tmp/eval.txt" 2>"$tmp/err.txt"
  check "eval --best ($(head -c 300 "$tmp/err.txt"))" grep -q "^fitness" "$tmp/eval.txt"
  if "$sigel" render "$tmp/finished" --best --out "$tmp/w.png" --width 32 --height 24 >/dev/null 2>&1; then
    "$sigel" render "$tmp/ro/finished" --best --out "$tmp/b.png" --width 32 --height 24 >/dev/null 2>"$tmp/err.txt"
    check "render --best ($(head -c 300 "$tmp/err.txt"))" test -s "$tmp/b.png"
  else
    echo "readonly_store: skipped render --best (sigel render does not work here: no EGL or ffmpeg)"
  fi

  "$sigel" resume "$tmp/ro/killed" --quiet 2>"$tmp/resume.txt"
  check "resume on $media exits 1" test $? -eq 1
  check "and says why ($(head -n 1 "$tmp/resume.txt"))" \
    grep -q "cannot create the lock file (.*); a writer needs a writable output folder" "$tmp/resume.txt"
  "$sigel" status "$tmp/ro/no_shm" 2>"$tmp/no_shm.txt"
  check "a log without its -shm on $media exits 1" test $? -eq 1
  check "and says so ($(head -n 1 "$tmp/no_shm.txt"))" \
    grep -q "no_shm/sigel.db-wal: holds results not yet copied into .*sigel.db, and its -shm file is missing" \
    "$tmp/no_shm.txt"
  check "no reader or writer changed a file there" test "$sums" = "$(cd "$tmp/ro" && find . -type f -exec md5sum {} + | sort)"
fi

# a disk that fills while the database of a new folder is built: nothing to resume, so run again
if [ "$(id -u)" -eq 0 ] && mkdir -p "$tmp/full" && mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  mounts+=("$tmp/full")
  dd if=/dev/zero of="$tmp/full/filler" bs=4k 2>/dev/null
  "$sigel" run "$tmp/small.toml" --out "$tmp/full/new" --quiet >/dev/null 2>"$tmp/full.txt"
  check "a full disk at creation exits 1" test $? -eq 1
  check "and advises sigel run, not resume ($(head -n 1 "$tmp/full.txt"))" \
    grep -q "the disk is full (.*); nothing was stored yet: free some space, then start again with sigel run EXPERIMENT --out $tmp/full/new" \
    "$tmp/full.txt"
else
  echo "readonly_store: skipped the full disk at creation (needs root and a tmpfs mount)"
fi
finish readonly_store
