#!/usr/bin/env bash
# kf-index on the target's kernels: indexing time, and how many edits drawn with the scope
# rules compile (-fsyntax-only -Werror=return-type). Goals: indexing < 1 s (0.66 s on
# 2026-12-15); >= 95 % of 1000 random single edits compile.
set -euo pipefail
BUILD=${1:-build}
SAMPLES=${SAMPLES:-1000}
DB=$(mktemp -d)/kfusion.sqlite
"$BUILD/bin/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$DB"
CMD="g++ -std=c++20 -fsyntax-only -Werror=return-type -I $PWD/target-kfusion/include"
"$BUILD/bin/kfgi-edit-sampler" "$DB" --compile "$CMD" --deletions
"$BUILD/bin/kfgi-edit-sampler" "$DB" --compile "$CMD" --samples "$SAMPLES"
rm -rf "$(dirname "$DB")"
