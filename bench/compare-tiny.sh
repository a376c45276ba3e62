#!/usr/bin/env bash
# Novelty Search against NSGA-II and random search on the tiny deterministic target: SEEDS runs of
# each method at the same budget (test/tiny-target/search.yaml: population 8, 4 generations), then
# kf-compare on all of them (hypervolume per front, Mann-Whitney U between methods, fronts figure).
# The comparison folder is kept: $BUILD/bench-compare-tiny/compare/.
set -euo pipefail
BUILD=${1:-build}
SEEDS=${SEEDS:-5}
BIN="$(cd "$BUILD" && pwd)/bin"
SRC="$(cd "$(dirname "$0")/.." && pwd)"
OUT="$(cd "$BUILD" && pwd)/bench-compare-tiny"
rm -rf "$OUT"; mkdir -p "$OUT"; cd "$OUT"
sed -e "s|^root: ../..|root: $SRC\nbuild_dir: $BIN/..|" \
    -e "s|evaluation: {reference_repeats: 3}|evaluation: {reference_repeats: 3, workdir: $OUT/work}|" \
    "$SRC/test/tiny-target/tiny.yaml" > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $OUT/tiny.yaml|" "$SRC/test/tiny-target/search.yaml" > search.yaml
"$BIN/kf-index" --config tiny.yaml --db tiny.sqlite 2>/dev/null
runs=()
start=$(date +%s)
for method in novelty objective random; do
  for seed in $(seq 1 "$SEEDS"); do
    "$BIN/kf-search" --$method --config search.yaml --db tiny.sqlite --run "run-$method-$seed" --seed "$seed" \
      2>> search.log
    runs+=("run-$method-$seed")
  done
done
echo "compare-tiny: $((SEEDS * 3)) runs in $(( $(date +%s) - start )) s (one database: evaluations are shared)"
"$BIN/kf-compare" --held-out --out compare "${runs[@]}"
sed -n '1,60p' compare/compare.md
echo "compare-tiny: $OUT/compare/compare.md, $OUT/compare/fronts.png"
