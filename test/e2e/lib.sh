# Helpers for the end-to-end tests. Each test gets a fresh scratch folder in $KFGI_TMP.
set -euo pipefail
: "${KFGI_BIN:?}" "${KFGI_SRC:?}" "${KFGI_TMP:?}"
rm -rf "$KFGI_TMP"; mkdir -p "$KFGI_TMP"; cd "$KFGI_TMP"
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_fail CODE PATTERN -- CMD...: the command exits with CODE and its stderr matches PATTERN.
expect_fail() {
  local code=$1 pattern=$2; shift 3
  set +e; "$@" >out.txt 2>err.txt; local rc=$?; set -e
  [ "$rc" -eq "$code" ] || fail "$* exited $rc, expected $code; stderr: $(cat err.txt)"
  grep -qE -- "$pattern" err.txt || fail "$*: stderr lacks /$pattern/: $(cat err.txt)"
}
