#!/usr/bin/env bash
# The nanoflann target (targets/nanoflann): statements indexed, and what becomes of N random
# single edits drawn in the pipelines the runs reach (build, search) and evaluated as one batch
# on the training case: how many build, run ok, give a worse answer or fail.
#   bash bench/nanoflann-edits.sh [BUILD]     (N=50 by default)
set -euo pipefail
BUILD=${1:-build}
N=${N:-50}
BIN="$BUILD/bin"
OUT=$(mktemp -d -p "$PWD/$BUILD")
trap "[ -n \"${KEEP:-}\" ] || rm -rf \"$OUT\"" EXIT
chmod 755 "$OUT"  # the sandbox runs builds as another user
sed -e "s|^root: ../..|root: $PWD\nbuild_dir: $PWD/$BUILD|" \
    -e "s|^evaluation: {|evaluation: {workdir: $OUT/work, |" targets/nanoflann/nanoflann.yaml > "$OUT/nanoflann.yaml"
DB="$OUT/n.sqlite"
"$BIN/kf-index" --config "$OUT/nanoflann.yaml" --db "$DB" 2>&1 | tail -1
"$BIN/kf-index" --db "$DB" --stats | sed -n '1,/^$/p'
"$BIN/kf-eval" --config "$OUT/nanoflann.yaml" --db "$DB" --reference --case small > /dev/null
args=()
for seed in $(seq 1 "$N"); do
  "$BIN/kf-patch" --db "$DB" random --edits 1 --seed "$seed" --pipeline build --pipeline search > "$OUT/$seed.patch"
  args+=(--patch "$OUT/$seed.patch")
done
start=$(date +%s.%N)
"$BIN/kf-eval" --config "$OUT/nanoflann.yaml" --db "$DB" "${args[@]}" --case small > "$OUT/all.json"
end=$(date +%s.%N)
echo "$N single edits (build and search pipelines) in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s:"
# Each evaluation's outcome (the lines indented once), tallied; built = all but build_failed.
sed -n 's/^        "outcome": "\(.*\)",\{0,1\}$/\1/p' "$OUT/all.json" | sort | uniq -c | sort -rn
sed -n 's/^        "outcome": "\(.*\)",\{0,1\}$/\1/p' "$OUT/all.json" \
  | awk -v n="$N" '$1 != "build_failed" { b++ } END { printf "built: %d of %d (%.0f %%)\n", b, n, 100 * b / n }'
