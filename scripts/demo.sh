#!/usr/bin/env bash
# `make demo`: the main job end to end on embedded defaults, as far as kfgi is built today.
set -euo pipefail
BUILD=${1:-build}
BIN="$BUILD/bin"
OUT=${KFGI_DEMO_OUT:-demo-out}
mkdir -p "$OUT"
echo "demo: results go to $OUT/"
echo "demo: 1. generating a short ICL-NUIM-like sequence (lr-kt1, 60 frames)"
"$BIN/kf-synth" --sequence lr-kt1 --out "$OUT/data/lr-kt1" --frames 60 --force
"$BIN/kf-synth" --contact-sheet "$OUT/contact-sheet.png" --every 100
echo "demo: contact sheet of the four sequences: $OUT/contact-sheet.png"
echo "demo: not built yet: kfusion-bench, kf-index, kf-patch, kf-eval, kf-search, kf-report"
