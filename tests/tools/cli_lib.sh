# Shared by the command-line contract tests; sourced. Expects $case_name and
# $tool (the tool's name as it prefixes its error lines).
fail() { echo "FAIL [$case_name]: $*" >&2; exit 1; }
# run EXPECTED_EXIT CMD... : captures stdout/stderr, checks the exit code.
run() {
  local expected=$1; shift
  "$@" >out.txt 2>err.txt
  local code=$?
  [[ $code == "$expected" ]] || fail "exit $code, expected $expected: $* (stderr: $(cat err.txt))"
}
# The error must be exactly one line, start with "$tool: " and contain $1.
# validate SCHEMA FILE...: the files against docs/schemas/SCHEMA.schema.json.
validate() {
  local schema=$1; shift
  python3 "$(dirname "${BASH_SOURCE[0]}")/validate_json.py" "$schema" "$@" >schema.txt 2>&1 ||
    fail "not a valid $schema file: $(head -5 schema.txt)"
}
one_line_error() {
  [[ $(wc -l <err.txt) == 1 ]] || fail "expected one line on stderr, got: $(cat err.txt)"
  grep -q "^$tool: " err.txt || fail "error does not start with '$tool: ': $(cat err.txt)"
  grep -qF -- "$1" err.txt || fail "error does not mention '$1': $(cat err.txt)"
}
