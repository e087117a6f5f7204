# Shared by the shell tests of the command line: `check NAME COMMAND...` counts a pass or reports
# a failure; `finish SUITE` prints "SUITE: N passed, N failed" and returns the verdict.
failures=0
passed=0

check() {
  local name="$1"
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    echo "FAIL: $name" >&2
    failures=$((failures + 1))
  fi
}

finish() {
  echo "$1: $passed passed, $failures failed"
  test "$failures" -eq 0
}

# `write_statements SIGEL EXP WORK FROM FRACTION`: at least how many write statements the store
# makes in a whole run of EXP. With SIGEL_FAULT_AT_STATEMENT=N a run dies by SIGKILL (137) just
# before its N-th, or finishes when it has fewer. Doubling N from FROM until a run finishes, then
# halving to within 1/FRACTION, bounds the count from below; on a twin of the experiment with
# 5-step episodes (in WORK), since what the store writes (generations, the individuals each
# creates, checkpoints) does not depend on the episodes' length. A run that exits otherwise fails.
write_statements() {
  local sigel="$1" exp="$2" work="$3" beyond="$4" fraction="$5" reached=0 mid
  sed 's/^duration = .*/duration = 0.01/' "$exp" >"$work/count.toml"
  reach() {  # 0 when a run has an N-th write statement (it was killed there)
    local code
    code=$(SIGEL_FAULT_AT_STATEMENT=$1 "$sigel" run "$work/count.toml" --out "$work/count" --threads 2 --quiet \
      >/dev/null 2>&1; echo $?)
    rm -rf "$work/count"
    [ "$code" -eq 137 ] && return 0
    [ "$code" -eq 0 ] && return 1
    echo "FAIL: a run with SIGEL_FAULT_AT_STATEMENT=$1 exited $code" >&2
    exit 1
  }
  while reach "$beyond"; do reached=$beyond beyond=$((beyond * 2)); done
  while [ $((fraction * (beyond - reached))) -gt "$beyond" ]; do
    mid=$(((reached + beyond) / 2))
    if reach "$mid"; then reached=$mid; else beyond=$mid; fi
  done
  echo "$reached"
}
