#!/usr/bin/env bash
# Tracking and ATE of kfusion-bench on the first N (default 300) frames of each kfusion-synth
# sequence at -c 2, 256^3 voxels, the room-covering volume of camera.yaml.
# Goal: >= 95 % of frames after the first four tracked, ATE RMSE < 2 cm on lr-kt0..2.
set -euo pipefail
BUILD=${1:-build}
FRAMES=${FRAMES:-300}
DATA=${KFGI_DATA:-data}
printf "%-8s %7s %9s %10s %12s %10s\n" sequence frames tracked "after 4" "ATE RMSE m" "s/frame"
for s in lr-kt0 lr-kt1 lr-kt2 lr-kt3; do
  dir="$DATA/$s-$FRAMES"
  [ -f "$dir/depth.txt" ] || "$BUILD/bin/kfusion-synth" --sequence $s --out "$dir" --frames "$FRAMES" --force >/dev/null
  "$BUILD/bin/kfusion-bench" -i "$dir" -c 2 -q --metrics "$dir.metrics.json" --log "$dir.log" 2>/dev/null
  tracked=$(grep -oE '"tracked": [0-9]+' "$dir.metrics.json" | awk '{print $2}')
  after=$(awk -F'\t' 'NR > 5 { n++; t += $13 } END { printf "%.1f %%", 100 * t / n }' "$dir.log")
  rmse=$(grep -oE '"rmse": [0-9.e+-]+' "$dir.metrics.json" | awk '{printf "%.4f", $2}')
  comp=$(grep -oE '"computation": [0-9.e+-]+' "$dir.metrics.json" | awk -v n="$FRAMES" '{printf "%.4f", $2 / n}')
  printf "%-8s %7s %9s %10s %12s %10s\n" $s "$FRAMES" "$tracked" "$after" "$rmse" "$comp"
done
