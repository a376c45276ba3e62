#!/usr/bin/env bash
# `make demo`: the main job end to end on embedded defaults, as far as kfgi is built today.
set -euo pipefail
BUILD=${1:-build}
BIN="$BUILD/bin"
OUT=${KFGI_DEMO_OUT:-demo-out}
mkdir -p "$OUT"
echo "demo: results go to $OUT/"
echo "demo: not built yet: kf-synth, kfusion-bench, kf-index, kf-patch, kf-eval, kf-search, kf-report"
