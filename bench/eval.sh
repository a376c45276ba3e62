#!/usr/bin/env bash
# Evaluation cost on the kfusion target, default training cases (lr-kt1, lr-kt3): time spent
# compiling, linking, running the cases and everything else (goal: everything else < 5 %), over
# N random single-edit variants; then the spread of repeated reference runs with each timer.
set -euo pipefail
BUILD=${1:-build}
N=${N:-5}
BIN="$BUILD/bin"
OUT=$(mktemp -d -p "$PWD/$BUILD")
trap 'rm -rf "$OUT"' EXIT
DB="$OUT/kfusion.sqlite"
"$BIN/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$DB" 2>/dev/null
"$BIN/kf-eval" --config configs/kfusion.yaml --db "$DB" --reference --case lr-kt1 --case lr-kt3 > /dev/null
total=0
for seed in $(seq 1 "$N"); do
  "$BIN/kf-patch" --db "$DB" random --edits 1 --seed "$seed" > "$OUT/p$seed.patch"
  start=$(date +%s.%N)
  "$BIN/kf-eval" --config configs/kfusion.yaml --db "$DB" --patch "$OUT/p$seed.patch" --case lr-kt1 --case lr-kt3 \
    > "$OUT/e$seed.json" || true
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.6f\n", b - a }' > "$OUT/w$seed.txt"
done
for seed in $(seq 1 "$N"); do
  wall=$(cat "$OUT/w$seed.txt")
  awk -v wall="$wall" -v seed="$seed" '
    /"compile_s":/ { gsub(/,/, ""); c = $2 }
    /"link_s":/ { gsub(/,/, ""); l = $2 }
    /"run_s":/ { gsub(/,/, ""); r += $2 }
    /"outcome":/ { if (!o) { o = $2 } }
    END { printf "variant %d %s compile %.2f s, link %.2f s, run %.2f s, wall %.2f s\n", seed, o, c, l, r, wall
          printf "%f %f %f %f\n", c, l, r, wall > "/dev/stderr" }' "$OUT/e$seed.json"
done 2> "$OUT/sums.txt"
awk '{ c += $1; l += $2; r += $3; w += $4 } END {
  o = w - c - l - r
  printf "total over %d variants: compile %.1f s (%.1f %%), link %.1f s (%.1f %%), runs %.1f s (%.1f %%), everything else %.2f s (%.1f %%)\n",
         NR, c, 100 * c / w, l, 100 * l / w, r, 100 * r / w, o, 100 * o / w }' "$OUT/sums.txt"
# Spread of the reference with each timer: 5 runs of lr-kt1 (60 frames, -c 2).
for timer in wall cpu; do
  for i in 1 2 3 4 5; do
    "$BIN/kfusion-bench" -i data/lr-kt1-60 -c 2 -q --timer $timer --metrics "$OUT/t.json" 2>/dev/null
    grep -oE '"computation": [0-9.e+-]+' "$OUT/t.json" | awk '{ print $2 }'
  done | awk -v t=$timer '{ x[NR] = $1; s += $1 } END { m = s / NR; for (i in x) v += (x[i] - m) ^ 2
    printf "reference lr-kt1 computation, timer %s: mean %.3f s, sd %.3f s (%.1f %%) over %d runs\n", t, m, sqrt(v / (NR - 1)), 100 * sqrt(v / (NR - 1)) / m, NR }'
done
