# Sourced by the scripts in tests/cli (a folder below, so that CMake does not
# take it for a test): counts failures and ends the run with one line.
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# finish NAME [DETAIL]: the summary line; its status is the script's verdict.
finish() {
  echo "$1: ${2:+$2, }$failures failure(s)"
  ((failures == 0))
}
