#!/usr/bin/env bash
# Runs every case of the bad-input catalogue (tests/data/bad/catalogue.tsv) through the real
# sigel binary: each must end within 60 s with its exit code and the start of its message, and
# never crash. Usage: bad_input_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel=$(realpath "$1")  # the cases run in another folder
src=$(realpath "$2")
bad="$src/tests/data/bad"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
work="$tmp/work"
mkdir -p "$work" "$tmp/scratch"
cp "$bad"/*.toml "$bad"/*.txt "$bad"/*.urdf "$work/"
mkfifo "$work/fifo"
{ printf 'a = '; head -c 20000 /dev/zero | tr '\0' '['; head -c 20000 /dev/zero | tr '\0' ']'; echo; } >"$work/deep.toml"
mkdir -p "$work/fake"
printf 'this is no database' >"$work/fake/sigel.db"
printf 'SQLite format 3\000 and the rest of a database' >"$work/real.db"
# a real output folder, and a user's own files where sigel might write
printf 'name = "kept"\nruns = 1\n[robot]\nmodel = "hopper"\n[simulation]\nduration = 0.1\n[evolution]\npopulation = 6\ngenerations = 2\nmin_length = 5\nmax_length = 20\n' >"$tmp/kept.toml"
"$sigel" run "$tmp/kept.toml" --out "$work/store" --quiet >/dev/null
"$sigel" status "$work/store" --json >"$tmp/store_status.json"
"$sigel" export "$work/store" --population >"$tmp/store_population.txt"
# damaged copies of the store (docs/bad-inputs.md#damaged-and-edited-stores-long-imports): one byte
# flipped in its runs row (a character of the digest; the finished flag, serial type 9 -> 8 before
# the row's double, text and checksum) and in its meta row model_hash; and a copy whose
# experiment.toml was edited. Checked unchanged after.
flip() {  # FOLDER OFFSET: flips the lowest bit of the database's byte at OFFSET
  local b
  b=$(od -An -tu1 -j "$2" -N 1 "$work/$1/sigel.db" | tr -d ' ')
  # shellcheck disable=SC2059
  printf "\\$(printf %03o $((b ^ 1)))" | dd of="$work/$1/sigel.db" bs=1 seek="$2" conv=notrunc status=none
}
at() {  # FOLDER PATTERN: the offset of the first match of a grep -P pattern in the database
  LC_ALL=C grep -obUaP -m 1 "$2" "$work/$1/sigel.db" | head -n 1 | cut -d: -f1
}
digest=$(sed -n 's/.*"digest":"\([0-9a-f]*\)".*/\1/p' "$tmp/store_status.json")
for d in damaged_runs damaged_finished damaged_meta edited; do cp -r "$work/store" "$work/$d"; done
flip damaged_runs $(($(at damaged_runs "$digest") + 3))
flip damaged_finished "$(at damaged_finished '\x09\x07\x2d\x06')"
flip damaged_meta $(($(at damaged_meta 'model_hash[0-9a-f]{16}') + 12))
sed -i 's/^generations = 2$/generations = 9/' "$work/edited/experiment.toml"
damaged_sums=$(cd "$work" && md5sum damaged_*/sigel.db)
mkdir -p "$work/foreign" "$work/linked"
echo "# my own notes" >"$work/foreign/experiment.toml"
echo "# the file the link points to" >"$tmp/link_target.toml"
ln -s "$tmp/link_target.toml" "$work/linked/experiment.toml"
touch "$tmp/stamp"
sleep 1  # so that anything written after it is newer by the file system's clock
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
check "docs/bad-inputs.md is the catalogue's table (scripts/bad-input-table > docs/bad-inputs.md)" \
  cmp -s <("$src/scripts/bad-input-table") "$src/docs/bad-inputs.md"

# and afterwards: the stored results are intact, the user's files unchanged, nothing escaped
"$sigel" status "$work/store" --json >"$tmp/after.json"
check "the store's runs and digests are intact" cmp -s "$tmp/store_status.json" "$tmp/after.json"
"$sigel" export "$work/store" --population >"$tmp/after_population.txt"
check "the store's populations are intact" cmp -s "$tmp/store_population.txt" "$tmp/after_population.txt"
check "the damaged stores were not written" test "$damaged_sums" = "$(cd "$work" && md5sum damaged_*/sigel.db)"
check "the user's experiment.toml is unchanged" test "$(cat "$work/foreign/experiment.toml")" = "# my own notes"
check "the symlink is still a symlink" test -L "$work/linked/experiment.toml"
check "the file it points to is unchanged" test "$(cat "$tmp/link_target.toml")" = "# the file the link points to"
check "no experiment name made a folder outside out/" test ! -e "$work/escape" -a ! -e "$work/out/a"
changed=$(find "$src" \( -path "$src/build" -o -path "$src/out" -o -path "$src/.git" \) -prune -o -newer "$tmp/stamp" -print | head -5)
check "nothing in the source tree changed (${changed:-nothing})" test -z "$changed"
changed=$(find "$tmp" -path "$work" -prune -o -path "$tmp/scratch" -prune -o -newer "$tmp/stamp" -type f -print |
  grep -v -e "/out.txt$" -e "/err.txt$" -e "/after" | head -5)
check "nothing beside the cases' folders changed (${changed:-nothing})" test -z "$changed"
finish bad_inputs
