#!/usr/bin/env bash
# `make demo`: the main job end to end on embedded defaults, as far as kfgi is built today.
set -euo pipefail
BUILD=${1:-build}
BIN="$BUILD/bin"
OUT=${KFGI_DEMO_OUT:-demo-out}
mkdir -p "$OUT"
echo "demo: results go to $OUT/"
echo "demo: 1/8 generating a short ICL-NUIM-like sequence (lr-kt1, 60 frames, Kinect noise)"
"$BIN/kfusion-synth" --sequence lr-kt1 --out "$OUT/data/lr-kt1" --frames 60 --force
"$BIN/kfusion-synth" --contact-sheet "$OUT/contact-sheet.png" --every 100
echo "demo: 2/8 benchmarking the target on it (SLAMBench ICL settings at -c 2)"
"$BIN/kfusion-bench" -i "$OUT/data/lr-kt1" -c 2 --log "$OUT/lr-kt1.log" --trajectory "$OUT/lr-kt1.traj.txt" \
  --metrics "$OUT/lr-kt1.metrics.json" --render "$OUT/render"
echo "demo: 3/8 scoring the trajectory with kfusion-ate"
"$BIN/kfusion-ate" "$OUT/data/lr-kt1/groundtruth.txt" "$OUT/lr-kt1.traj.txt"
echo "demo: 4/8 indexing the target's kernels into the mutation database"
"$BIN/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$OUT/kfusion.sqlite" --stats
echo "demo: 5/8 drawing a random 3-edit patch of the kernels and its diff"
"$BIN/kf-patch" --db "$OUT/kfusion.sqlite" random --edits 3 --seed 7 > "$OUT/random.patch"
cat "$OUT/random.patch"
"$BIN/kf-patch" --db "$OUT/kfusion.sqlite" diff "$OUT/random.patch" > "$OUT/random.diff"
echo "demo: its unified diff: $OUT/random.diff ($(grep -c '^[-+][^-+]' "$OUT/random.diff") changed lines)"
echo "demo: 6/8 evaluating that patch on lr-kt1 in the sandbox (reference first, 60 frames)"
"$BIN/kf-eval" --config configs/kfusion.yaml --db "$OUT/kfusion.sqlite" --reference --case lr-kt1 --repeats 1 > "$OUT/reference.json"
"$BIN/kf-eval" --config configs/kfusion.yaml --db "$OUT/kfusion.sqlite" --patch "$OUT/random.patch" --case lr-kt1 \
  > "$OUT/random.eval.json"
echo "demo: outcome: $(grep -m1 -o '"outcome": "[a-z_]*"' "$OUT/random.eval.json" | cut -d'"' -f4)"
echo "demo: its metrics and gains: $OUT/random.eval.json"
echo "demo: 7/8 a short novelty search (population 4, 2 generations, training cases lr-kt1 and lr-kt3)"
rm -rf "$OUT/run"
"$BIN/kf-search" --novelty --config configs/search.yaml --db "$OUT/kfusion.sqlite" --population 4 --generations 2 \
  --seed 1 --run "$OUT/run"
echo "demo: Pareto front: $OUT/run/pareto.csv, members' patches and diffs: $OUT/run/pareto/"
echo "demo: 8/8 the run's report: every front member re-measured on the held-out cases (lr-kt0, lr-kt2), figures"
"$BIN/kf-report" "$OUT/run"
echo "demo: report: $OUT/run/report/report.md (figures beside it)"
echo
echo "demo: done. Metrics: $OUT/lr-kt1.metrics.json, rendered reconstruction: $OUT/render/,"
echo "      contact sheet: $OUT/contact-sheet.png, mutation database: $OUT/kfusion.sqlite"
echo "demo: next, on a member's patch: $BIN/kf-patch --db $OUT/kfusion.sqlite --config configs/kfusion.yaml confirm|minimise|ablate $OUT/run/pareto/000.patch"
