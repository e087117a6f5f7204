#!/usr/bin/env bash
# sigel serve as a command: it refuses to serve nothing, prints where it listens and, off
# loopback, the token every request needs; SIGTERM ends it cleanly; a second server on its port
# fails; a refused write is a 507. Needs curl and python3 (skipped, 77, without them). Usage: serve_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
command -v curl >/dev/null || { echo "serve_test: no curl; skipped"; exit 77; }
command -v python3 >/dev/null || { echo "serve_test: no python3; skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT

cat >"$tmp/exp.toml" <<'TOML'
name = "served"
[robot]
model = "hopper"
[simulation]
duration = 0.2
[evolution]
population = 4
generations = 1
min_length = 2
max_length = 10
crossover = 0
TOML
"$sigel" run "$tmp/exp.toml" --out "$tmp/out/served" --threads 1 --quiet >/dev/null

"$sigel" serve >"$tmp/none.txt" 2>&1
check "nothing to serve is an error" test $? -eq 1
check "it says so" grep -q "nothing to serve" "$tmp/none.txt"

# off loopback: a token, printed at the start
"$sigel" serve "$tmp/out" --host 0.0.0.0 --port 0 --web "$tmp/no-web" >"$tmp/serve.txt" 2>&1 &
pid=$!
for _ in $(seq 100); do grep -qs "token:" "$tmp/serve.txt" && break; sleep 0.1; done
port=$(sed -n 's|.*http://[^:]*:\([0-9]*\)/.*|\1|p' "$tmp/serve.txt" | head -1)
token=$(sed -n 's|^  token: \([0-9a-f]*\)$|\1|p' "$tmp/serve.txt")
check "a port is printed" test -n "$port"
check "a 32-digit token is printed" test "${#token}" -eq 32
code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/experiments")
check "no token: 401" test "$code" = 401
code=$(curl -s -o "$tmp/list.json" -w '%{http_code}' -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/experiments")
check "with the token: 200" test "$code" = 200
check "the experiment is listed" grep -q '"id":"served"' "$tmp/list.json"
check "the page says the front end was not built" \
  sh -c "curl -s 'http://127.0.0.1:$port/?token=$token' | grep -q 'not built'"

# a second server on the same port fails and says so (httplib's SO_REUSEPORT let both start)
"$sigel" serve "$tmp/out" --host 0.0.0.0 --port "$port" --web "$tmp/no-web" >"$tmp/second.txt" 2>&1 &
second=$!
for _ in $(seq 50); do kill -0 "$second" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$second" 2>/dev/null; then kill -9 "$second"; fi
wait "$second"
check "a second server on the port: exit 1" test $? -eq 1
check "it says the port is in use" grep -q "port $port is in use" "$tmp/second.txt"

kill -TERM "$pid"
wait "$pid"
check "SIGTERM: exit 0" test $? -eq 0
check "SIGTERM: it says it stopped" grep -q "sigel serve: stopped" "$tmp/serve.txt"

# a disk that refuses the write (here a 4 KiB file size limit): the create answers 507 and leaves
# nothing behind, never a truncated source.toml; the server lives on (no SIGXFSZ death)
mkdir -p "$tmp/small"
(ulimit -f 4 && exec "$sigel" serve --experiments "$tmp/small" --port 0 --web "$tmp/no-web") >"$tmp/small.txt" 2>&1 &
small=$!
for _ in $(seq 100); do grep -qs "http://" "$tmp/small.txt" && break; sleep 0.1; done
sport=$(sed -n 's|.*http://[^:]*:\([0-9]*\)/.*|\1|p' "$tmp/small.txt" | head -1)
python3 - "$tmp/exp.toml" >"$tmp/big-create.json" <<'PY'
import json, sys
toml = open(sys.argv[1]).read() + "# " + "x" * 8000 + "\n"
print(json.dumps({"name": "big", "toml": toml}))
PY
code=$(curl -s -o "$tmp/big.out" -w '%{http_code}' -H 'Content-Type: application/json' \
  --data-binary @"$tmp/big-create.json" "http://127.0.0.1:$sport/api/experiments")
check "a write the disk refuses: 507" test "$code" = 507
check "it says it cannot store the experiment" grep -q "cannot store the experiment" "$tmp/big.out"
check "nothing is left of it" test ! -e "$tmp/small/big"
code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$sport/api/experiments")
check "the server still answers" test "$code" = 200
kill -TERM "$small"
wait "$small"

# SIGTERM ends the server within a second (here: well inside 5 s) while a run is in the middle of
# a generation that takes minutes and an event stream is open; the store stays readable and the
# server names the folder whose generation was lost
mkdir -p "$tmp/long"
"$sigel" serve --experiments "$tmp/long" --port 0 --web "$tmp/no-web" >"$tmp/long.txt" 2>&1 &
long=$!
for _ in $(seq 100); do grep -qs "http://" "$tmp/long.txt" && break; sleep 0.1; done
lport=$(sed -n 's|.*http://[^:]*:\([0-9]*\)/.*|\1|p' "$tmp/long.txt" | head -1)
python3 - >"$tmp/long-create.json" <<'PY'
import json
toml = 'name = "long"\n[robot]\nmodel = "quadruped"\n[simulation]\nduration = 60.0\n' \
       '[evolution]\npopulation = 400\ngenerations = 5\n'
print(json.dumps({"name": "long", "toml": toml}))
PY
curl -s -o /dev/null -H 'Content-Type: application/json' --data-binary @"$tmp/long-create.json" \
  "http://127.0.0.1:$lport/api/experiments"
code=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: application/json' -d '{"threads": 1}' \
  "http://127.0.0.1:$lport/api/experiments/long/start")
check "the long run starts: 202" test "$code" = 202
curl -s -N "http://127.0.0.1:$lport/api/events" >/dev/null 2>&1 &
sleep 1
start=$(date +%s%N)
kill -TERM "$long"
wait "$long"
status=$?
elapsed_ms=$(( ($(date +%s%N) - start) / 1000000 ))
check "SIGTERM mid-generation: exit 0" test "$status" -eq 0
check "SIGTERM mid-generation: the process ended within 5 s (took $elapsed_ms ms)" test "$elapsed_ms" -lt 5000
check "it names the folder whose generation was lost" grep -q "in the middle of a generation.*long/long" "$tmp/long.txt"
check "the store reads after it" "$sigel" status "$tmp/long/long"

finish serve_test
