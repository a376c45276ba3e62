#!/usr/bin/env bash
# Our kfusion-bench beside SLAMBench 1's sequential kfusion-benchmark-cpp on one generated
# 640x480 sequence (.raw) at SLAMBench's ICL-NUIM settings: ms per frame per pipeline, median of
# RUNS interleaved runs, at -c 2 and -c 1, and the speed ratio SLAMBench / ours (>= 1: ours is as
# fast) as the median of the RUNS pairs' ratios (a pair runs back to back, so load that drifts
# over minutes moves both) with a distribution-free 95 % interval for it (order statistics of the
# pairs' ratios; RUNS >= 6 for one, more for a narrower one).
# SLAMBench is cloned and built in a scratch folder outside the project (never a build or test
# dependency of kfgi): SCRATCH (default /tmp/kfgi-slambench), from SLAMBENCH_URL and TOON_URL (a
# local mirror works as well as GitHub), TooN at the commit SLAMBench's Makefile pins.
set -euo pipefail
BUILD=${1:-build}
SCRATCH=${SCRATCH:-/tmp/kfgi-slambench}
SLAMBENCH_URL=${SLAMBENCH_URL:-https://github.com/pamela-project/slambench1.git}
TOON_URL=${TOON_URL:-https://github.com/edrosten/TooN.git}
TOON_COMMIT=92241416d2a4874fd2334e08a5d417dfea6a1a3f
FRAMES=${FRAMES:-60} RUNS=${RUNS:-9} RATIOS=${RATIOS:-"2 1"} SEQUENCE=${SEQUENCE:-lr-kt0}
SB="$SCRATCH/slambench1/build/kfusion/kfusion-benchmark-cpp"
if [ ! -x "$SB" ]; then
  mkdir -p "$SCRATCH"
  [ -d "$SCRATCH/slambench1" ] || git clone -q "$SLAMBENCH_URL" "$SCRATCH/slambench1"
  if [ ! -d "$SCRATCH/toon-install/include/TooN" ]; then
    [ -d "$SCRATCH/toon" ] || git clone -q "$TOON_URL" "$SCRATCH/toon"
    (cd "$SCRATCH/toon" && git checkout -q "$TOON_COMMIT" && ./configure --prefix="$SCRATCH/toon-install" --disable-lapack \
      && make install) > "$SCRATCH/toon.log" 2>&1 || { echo "TooN: see $SCRATCH/toon.log" >&2; exit 1; }
  fi
  mkdir -p "$SCRATCH/slambench1/build"
  (cd "$SCRATCH/slambench1/build" && cmake .. -DTOON_INCLUDE_PATH="$SCRATCH/toon-install/include" \
    -DCMAKE_BUILD_TYPE=Release && make kfusion-benchmark-cpp) > "$SCRATCH/slambench.log" 2>&1 \
    || { echo "SLAMBench build: see $SCRATCH/slambench.log" >&2; exit 1; }
fi
raw="$SCRATCH/data/$SEQUENCE-$FRAMES/$SEQUENCE.raw"
[ -f "$raw" ] || "$BUILD/bin/kfusion-synth" --sequence "$SEQUENCE" --out "$(dirname "$raw")" --frames "$FRAMES" --format raw --force >/dev/null
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# Both write SLAMBench's per-frame log: frame acquisition preprocessing tracking integration
# raycasting rendering computation total ... tracked integrated (seconds).
means() { awk -F'\t' '$1 ~ /^[0-9]+$/ { for (k = 2; k <= 9; ++k) s[k] += $k; n++ }
  END { for (k = 2; k <= 9; ++k) printf "%s%.2f", (k > 2 ? " " : ""), 1000 * s[k] / n; printf " %d\n", t }
  { if ($1 ~ /^[0-9]+$/) t += $(NF-1) }' "$1"; }
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# The median of sorted values and its distribution-free 95 % interval: the order statistics
# (k, n + 1 - k) for the largest k with P(Binomial(n, 1/2) < k) <= 0.025; "n/a" for n < 6.
pairs_ci() { awk '{ v[NR] = $1 } END { n = NR; m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  k = 0; c = 0; p = 0.5 ^ n; for (i = 0; i < n; ++i) { c += p; if (c > 0.025) break; k = i + 1; p = p * (n - i) / (i + 1) }
  if (k < 1) printf "%.2f n/a\n", m; else printf "%.2f [%.2f,%.2f]\n", m, v[k], v[n + 1 - k] }'; }
names=(acquisition preprocessing tracking integration raycasting rendering computation total)
for c in $RATIOS; do
  args=(-s 4.8 -p 0.34,0.5,0.24 -c "$c" -r 2 -z 4 -k 481.2,480,320,240)
  run_sb() {
    "$SB" -i "$raw" "${args[@]}" -o "$OUT/sb.log" > /dev/null 2>&1 || { echo "SLAMBench failed" >&2; exit 1; }
    means "$OUT/sb.log" >> "$OUT/sb-$c"
  }
  run_ours() {
    "$BUILD/bin/kfusion-bench" -i "$raw" "${args[@]}" --log "$OUT/ours.log" -q 2>/dev/null
    means "$OUT/ours.log" >> "$OUT/ours-$c"
  }
  # A pair's order alternates, so that neither program always runs first.
  for run in $(seq 1 "$RUNS"); do
    if [ $((run % 2)) = 1 ]; then run_sb; run_ours; else run_ours; run_sb; fi
  done
  echo "-- -c $c: $FRAMES frames of $SEQUENCE (640x480), ms per frame, median of $RUNS interleaved runs"
  printf "%-10s" ""; for k in 2 3 4 5 6 7; do printf " %13s" "${names[$((k - 1))]}"; done; printf " %9s\n" tracked
  for who in sb ours; do
    printf "%-10s" "$([ $who = sb ] && echo SLAMBench || echo ours)"
    for k in 2 3 4 5 6 7; do printf " %13.1f" "$(awk -v k="$k" '{ print $k }' "$OUT/$who-$c" | median)"; done
    printf " %9s\n" "$(awk '{ print $NF }' "$OUT/$who-$c" | median)"
  done
  printf "%-10s" "ratio"
  ratios=()
  for k in 2 3 4 5 6 7; do
    r=$(paste -d' ' "$OUT/sb-$c" "$OUT/ours-$c" | awk -v k="$k" '{ n = NF / 2; print $k / $(n + k) }' | sort -g | pairs_ci)
    printf " %13s" "${r%% *}"; ratios+=("${r#* }")
  done
  echo
  printf "%-10s" "95 % CI"; for r in "${ratios[@]}"; do printf " %13s" "$r"; done; echo
done
