#!/usr/bin/env bash
# Patch application speed on the target's kernels (goal: a 50-edit patch well under 1 ms).
set -euo pipefail
BUILD=${1:-build}
DB=$(mktemp -d)/kfusion.sqlite
"$BUILD/bin/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$DB" 2>/dev/null
"$BUILD/bin/kfgi-patch-bench" "$DB" --edits 50 --repeat 2000
rm -rf "$(dirname "$DB")"
