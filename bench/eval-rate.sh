#!/usr/bin/env bash
# Evaluations per hour on the kfusion target's training cases (lr-kt1, lr-kt3, 60 frames, -c 2),
# the same N random single-edit variants as one batch, with each cost: metrics (timed, so one
# run at a time beside the builds), counts (deterministic, so every core builds and runs) and
# memory (counts with evaluation.memory calibrated on the reference: its simulation is part of
# the reference, measured before the clock starts; COSTS="metrics counts" leaves it out).
# All in one run, metrics first; the ratios are the figures to quote.
set -euo pipefail
BUILD=${1:-build}
N=${N:-12}
BIN="$BUILD/bin"
OUT=$(mktemp -d -p "$PWD/$BUILD")
trap 'rm -rf "$OUT"' EXIT
sed 's/^evaluation: {cost: counts,/evaluation: {cost: metrics,/' configs/kfusion.yaml > "$OUT/metrics.yaml"
grep -q "cost: metrics" "$OUT/metrics.yaml" || { echo "config rewrite failed" >&2; exit 1; }
sed -i "s|^root: ..|root: $PWD|" "$OUT/metrics.yaml"
sed 's/^evaluation: {cost: counts, reference_repeats: 1}/evaluation: {cost: counts, reference_repeats: 1, memory: {simulate: reference, calibration_args: [--frames, "10"]}}/' \
  configs/kfusion.yaml > "$OUT/memory.yaml"
grep -q "simulate: reference" "$OUT/memory.yaml" || { echo "config rewrite failed (memory)" >&2; exit 1; }
sed -i "s|^root: ..|root: $PWD|" "$OUT/memory.yaml"
declare -A rate
for cost in ${COSTS:-metrics counts memory}; do
  cfg=configs/kfusion.yaml; [ "$cost" = metrics ] && cfg="$OUT/metrics.yaml"
  [ "$cost" = memory ] && cfg="$OUT/memory.yaml"
  DB="$OUT/$cost.sqlite"
  "$BIN/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$DB" 2>/dev/null
  "$BIN/kf-eval" --config "$cfg" --db "$DB" --reference --case lr-kt1 --case lr-kt3 > /dev/null
  args=()
  for seed in $(seq 1 "$N"); do
    "$BIN/kf-patch" --db "$DB" random --edits 1 --seed "$seed" > "$OUT/$cost-$seed.patch"
    args+=(--patch "$OUT/$cost-$seed.patch")
  done
  start=$(date +%s.%N)
  "$BIN/kf-eval" --config "$cfg" --db "$DB" "${args[@]}" --case lr-kt1 --case lr-kt3 > "$OUT/$cost.json"
  end=$(date +%s.%N)
  rate[$cost]=$(awk -v a="$start" -v b="$end" -v n="$N" 'BEGIN { printf "%.1f", n * 3600 / (b - a) }')
  echo "cost $cost: $N evaluations in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s: ${rate[$cost]} per hour"
done
awk -v m="${rate[metrics]:-0}" -v c="${rate[counts]:-0}" -v k="${rate[memory]:-0}" 'BEGIN {
  if (m > 0 && c > 0) printf "counts / metrics: %.2f x the evaluations per hour\n", c / m
  if (c > 0 && k > 0) printf "memory / counts: %.2f x the evaluations per hour\n", k / c }'
