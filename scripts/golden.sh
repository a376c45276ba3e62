#!/usr/bin/env bash
# The golden corpus over the real kernels (test/golden/kernels): the index kf-index makes of
# target-kfusion/src/kernels.cpp, and patches drawn on it with the unified diffs they give.
#   bash scripts/golden.sh [BUILD]           regenerate it (review the change with git diff)
#   bash scripts/golden.sh [BUILD] --check   compare what the engine gives now with it (a test)
# --check applies the stored patches (it does not redraw them): a change of the indexer, of the
# patch applier or of the diff shows as a difference; a change of the kernels needs a regeneration.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MODE="${2:-}"
GOLDEN="${KFGI_GOLDEN:-test/golden/kernels}"  # (another folder: the test that --check can fail)
PATCHES=40  # seeds 1..40, 1 to 3 edits each; every fourth with literal and operator edits too
for tool in kf-index kf-patch; do
  [ -x "$BUILD/bin/$tool" ] || { echo "golden: $BUILD/bin/$tool: not built (make build)" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
db="$work/kernels.sqlite"
mkdir -p "$work/out"
"$BUILD/bin/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$db" --dump 2>"$work/index.log" > "$work/out/index.json" ||
  { cat "$work/index.log" >&2; exit 1; }

if [ "$MODE" = "--check" ]; then
  [ -f "$GOLDEN/index.json" ] || { echo "golden: $GOLDEN/index.json: missing" >&2; exit 2; }
  status=0
  if ! diff -u "$GOLDEN/index.json" "$work/out/index.json" > "$work/index.diff"; then
    echo "golden: the index of kernels.cpp differs from $GOLDEN/index.json:" >&2
    head -40 "$work/index.diff" >&2
    status=1
  fi
  n=0
  for patch in "$GOLDEN"/*.patch; do
    name=$(basename "$patch" .patch)
    n=$((n + 1))
    if ! "$BUILD/bin/kf-patch" --db "$db" diff "$patch" > "$work/out/$name.diff" 2>"$work/$name.err"; then
      echo "golden: $patch no longer applies: $(cat "$work/$name.err")" >&2
      status=1
    elif ! diff -u "$GOLDEN/$name.diff" "$work/out/$name.diff" > "$work/$name.cmp"; then
      echo "golden: $patch gives another diff than $GOLDEN/$name.diff:" >&2
      head -20 "$work/$name.cmp" >&2
      status=1
    fi
  done
  [ "$n" -gt 0 ] || { echo "golden: no patch in $GOLDEN" >&2; exit 2; }
  [ "$status" -eq 0 ] && echo "golden: the index and $n patch diffs are as stored"
  [ "$status" -eq 0 ] || echo "golden: if intended, regenerate: bash scripts/golden.sh $BUILD" >&2
  exit "$status"
fi

[ -z "$MODE" ] || { echo "golden: unknown option '$MODE' (--check, or nothing)" >&2; exit 2; }
for seed in $(seq 1 "$PATCHES"); do
  name=$(printf "%02d" "$seed")
  sites=""
  [ $((seed % 4)) -eq 0 ] && sites="--sites"
  "$BUILD/bin/kf-patch" --db "$db" random --seed "$seed" --edits $((1 + seed % 3)) $sites > "$work/out/$name.patch"
  "$BUILD/bin/kf-patch" --db "$db" diff "$work/out/$name.patch" > "$work/out/$name.diff" 2>/dev/null
done
rm -rf "$GOLDEN"
mkdir -p "$GOLDEN"
cp "$work"/out/* "$GOLDEN/"
echo "golden: wrote $GOLDEN: the index and $PATCHES patches with their diffs"
