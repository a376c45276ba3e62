#!/usr/bin/env bash
# The style checks CI runs (make lint): clang-format on our C++ and clang-tidy with .clang-tidy.
#   bash scripts/lint.sh [BUILD]          check (exit 1 on a finding)
#   bash scripts/lint.sh --fix-format     rewrite the files clang-format would change
# BUILD (default: build) must hold compile_commands.json (cmake writes it on configure).
set -euo pipefail
cd "$(dirname "$0")/.."

# The mutated sources keep their bytes: the index's byte ranges, the golden dumps and diffs, and the
# patches under results/ all refer to them as written. They are the files every target config in
# the tree names under index.files (read from the configs, so a new target's are kept without an
# edit here), the test data, and tiny.h (test/e2e/header_edits_tiny.sh mutates it).
KEEP_ALSO='^(test/data/.*|test/tiny-target/tiny\.h)$'

mutated_files() {
  local config listed
  for config in $(git ls-files '*.yaml'); do
    grep -q '^index:' "$config" || continue
    listed=$(awk '/^index:/ { on = 1; next } /^[^ #]/ { on = 0 }
      on && /^  files: *\[/ { sub(/^  files: *\[/, ""); sub(/\].*/, "")
        n = split($0, f, ","); for (i = 1; i <= n; i++) { gsub(/[" \047]/, "", f[i]); print f[i] } }' "$config")
    if [ -z "$listed" ]; then
      echo "lint: $config: no index.files list found (write it as files: [a.cpp, b.h])" >&2
      return 1
    fi
    echo "$listed"
  done
}

cxx_files() {
  local keep
  keep=$(mutated_files) || exit 2
  # (Files not yet added count too: a new file is formatted and checked before its commit.)
  git ls-files --cached --others --exclude-standard '*.cpp' '*.h' | grep -Fxv -e "$keep" |
    grep -Ev "$KEEP_ALSO"
}

if [ "${1:-}" = "--fix-format" ]; then
  cxx_files | xargs clang-format-19 -i
  exit 0
fi
BUILD="${1:-build}"
[ -f "$BUILD/compile_commands.json" ] || {
  echo "lint: $BUILD/compile_commands.json: no compile database (run make build first)" >&2; exit 2; }

status=0
echo "lint: clang-format ($(cxx_files | wc -l) files)"
if ! cxx_files | xargs clang-format-19 --dry-run -Werror 2>/tmp/kfgi-format.log; then
  grep -E "error:" /tmp/kfgi-format.log | cut -d: -f1 | sort | uniq -c | sed 's/^/lint: not formatted: /' >&2
  echo "lint: fix with: bash scripts/lint.sh --fix-format" >&2
  status=1
fi

# clang-tidy on every translation unit of the engine, its tools and the targets (the checks and the
# function-size limit are in .clang-tidy).
echo "lint: clang-tidy"
if ! run-clang-tidy-19 -p "$BUILD" -j "$(nproc)" -quiet \
     "$PWD/(lib|tools|target-kfusion|targets)/" >/tmp/kfgi-tidy.log 2>&1; then
  grep -E "(warning|error):" /tmp/kfgi-tidy.log | sort -u >&2 || cat /tmp/kfgi-tidy.log >&2
  status=1
fi
[ "$status" -eq 0 ] && echo "lint: clean"
exit "$status"
