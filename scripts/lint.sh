#!/usr/bin/env bash
# The style checks CI runs (make lint): clang-format on our C++ and clang-tidy with .clang-tidy.
#   bash scripts/lint.sh [BUILD]          check (exit 1 on a finding)
#   bash scripts/lint.sh --fix-format     rewrite the files clang-format would change
# BUILD (default: build) must hold compile_commands.json (cmake writes it on configure).
set -euo pipefail
cd "$(dirname "$0")/.."

# The mutated sources keep their bytes: the index's byte ranges, the golden dumps and diffs, and the
# patches under results/ all refer to them as written.
KEEP_BYTES='^(target-kfusion/src/kernels\.cpp|targets/nanoflann/knn_search\.cpp|test/tiny-target/tiny\.(cpp|h)|test/plain-target/.*|test/data/.*)$'

cxx_files() { git ls-files '*.cpp' '*.h' | grep -Ev "$KEEP_BYTES"; }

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
