#!/usr/bin/env bash
# Runs every case of the bad-input catalogue (tests/data/bad/catalogue.tsv) through the real
# sigel binary: each must end within 60 s with its exit code and the start of its message, and
# never crash. Usage: bad_input_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel=$(realpath "$1")  # the cases run in another folder
src="$2"
bad="$src/tests/data/bad"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
work="$tmp/work"
mkdir -p "$work" "$tmp/scratch"
cp "$bad"/*.toml "$bad"/*.txt "$work/"
mkfifo "$work/fifo"
{ printf 'a = '; head -c 20000 /dev/zero | tr '\0' '['; head -c 20000 /dev/zero | tr '\0' ']'; echo; } >"$work/deep.toml"
mkdir -p "$work/fake"
printf 'this is no database' >"$work/fake/sigel.db"
printf 'SQLite format 3\000 and the rest of a database' >"$work/real.db"
cd "$work" || exit 1

cases=0
while IFS=$'\t' read -r code message args; do
  [[ -z "$code" || "$code" == \#* ]] && continue
  cases=$((cases + 1))
  subst() {
    local s="${1//@T@/$tmp/scratch}"
    s="${s//@W@/$work}"
    s="${s//@R@/$src/robots}"
    s="${s//@Q@/$src/experiments/quickstart.toml}"
    echo "${s//@P@/$src/experiments/programs/oscillator.txt}"
  }
  args=$(subst "$args")
  message=$(subst "$message")
  read -ra argv <<<"$args"
  timeout 60 "$sigel" "${argv[@]}" </dev/null >"$tmp/out.txt" 2>"$tmp/err.txt"
  rc=$?
  first=$(head -n 1 "$tmp/err.txt")
  check "sigel $args: exit $code (got $rc: $first)" test "$rc" -eq "$code"
  if [ "$message" != "-" ]; then
    check "sigel $args: message starts \"$message\" (got \"$first\")" test "${first#"sigel: error: $message"}" != "$first"
  fi
done <"$bad/catalogue.tsv"
check "the catalogue holds at least 60 cases" test "$cases" -ge 60
finish bad_inputs
