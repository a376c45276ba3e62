#!/usr/bin/env bash
# kfusion-synth speed: 100 frames at 640x480 with Kinect noise, ICL layout, one core (goal: < 10 s).
set -euo pipefail
BUILD=${1:-build}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
start=$(date +%s.%N)
"$BUILD/bin/kfusion-synth" --sequence lr-kt0 --out "$OUT/kt0" --frames 100 >/dev/null
end=$(date +%s.%N)
echo "kfusion-synth: 100 frames 640x480 noisy: $(awk -v a="$start" -v b="$end" "BEGIN { printf \"%.2f\", b - a }") s"
