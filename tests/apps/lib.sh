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
