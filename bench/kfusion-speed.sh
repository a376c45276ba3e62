#!/usr/bin/env bash
# kfusion-bench speed on a .raw sequence with SLAMBench's ICL-NUIM settings, at -c 2 and -c 1,
# per pipeline and per kernel (seconds per frame). SLAMBench 1's C++ reference on this machine
# kind: about 0.45 s/frame of computation at -c 1, 0.12-0.16 s at -c 2.
set -euo pipefail
BUILD=${1:-build}
DATA=${KFGI_DATA:-data}
FRAMES=${FRAMES:-100}
raw="$DATA/lr-kt0-raw-$FRAMES/lr-kt0.raw"
[ -f "$raw" ] || "$BUILD/bin/kfusion-synth" --sequence lr-kt0 --out "$(dirname "$raw")" --frames "$FRAMES" --format raw --force >/dev/null
for c in 2 1; do
  "$BUILD/bin/kfusion-bench" -i "$raw" -s 4.8 -p 0.34,0.5,0.24 -c $c -r 2 -z 4 -k 481.2,480,320,240 \
    -q --kernel-timings --metrics "$DATA/speed-c$c.json" 2>"$DATA/speed-c$c.err"
  echo "-- -c $c, $FRAMES frames (s/frame)"
  awk -v n="$FRAMES" '/"(acquisition|preprocessing|tracking|integration|raycasting|rendering|computation|total)": [0-9]/ {
        gsub(/[",:]/, ""); printf "  %-14s %.4f\n", $1, $2 / n }' "$DATA/speed-c$c.json" | head -8
  awk -v n="$FRAMES" '/^kernel/ { printf "  kernel %-22s %.4f\n", $2, $3 / n }' "$DATA/speed-c$c.err"
done
