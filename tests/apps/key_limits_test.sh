#!/usr/bin/env bash
# The command line's overrides hold the key table's limits (as the file and the dashboard do:
# experiment_keys_test, api_test): for each override, the range is read from `sigel keys`, the
# limit passes `sigel check`, one beyond it fails naming the key or the option.
# Usage: key_limits_test.sh PATH/TO/sigel
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# valid at every limit below: population x max_length within 1e8 lines
cat >"$tmp/base.toml" <<'TOML'
name = "limits"
[robot]
model = "hopper"
[evolution]
crossover = 0
min_length = 1
max_length = 100
TOML

"$sigel" keys >"$tmp/keys.md"
probes=0
for pair in runs:runs generations:evolution.generations population:evolution.population \
  duration:simulation.duration seed:seed; do
  option="--${pair%%:*}"
  key="${pair#*:}"
  range=$(awk -F' \\| ' -v k="\`$key\`" '$1 == "| " k {print $4}' "$tmp/keys.md")
  check "$key has a range in sigel keys" test -n "$range"
  # "lo..hi" (integers) or "(lo, hi] s" (numbers, open low end)
  if [[ "$range" =~ ^([0-9]+)\.\.([0-9]+)$ ]]; then
    lo=${BASH_REMATCH[1]}
    hi=${BASH_REMATCH[2]}
    inside_lo=$lo
    below=$(python3 -c "print($lo - 1)")
    above=$(python3 -c "print($hi + 1)")
  elif [[ "$range" =~ ^\(([0-9.]+),\ ([0-9.e+]+)\]\ s$ ]]; then
    lo=${BASH_REMATCH[1]}
    hi=${BASH_REMATCH[2]}
    inside_lo=0.002  # one time step
    below=$lo
    above=$(python3 -c "print($hi + 1)")
  else
    check "$key: a range sigel keys writes as lo..hi or (lo, hi] s, not '$range'" false
    continue
  fi
  for accepted in "$inside_lo" "$hi"; do
    "$sigel" check "$tmp/base.toml" "$option" "$accepted" >"$tmp/out.txt" 2>&1
    check "$option $accepted passes" test $? -eq 0
    probes=$((probes + 1))
  done
  for refused in "$below" "$above"; do
    "$sigel" check "$tmp/base.toml" "$option" "$refused" >"$tmp/out.txt" 2>&1
    code=$?
    check "$option $refused fails (exit $code)" test "$code" -eq 1 -o "$code" -eq 2
    check "$option $refused: the error names $key or $option: $(head -c 300 "$tmp/out.txt")" \
      grep -qE -- "($key|$option)" "$tmp/out.txt"
    probes=$((probes + 1))
  done
done
check "20 probes" test "$probes" -eq 20
finish key_limits_test
