#!/usr/bin/env bash
# A staged search on kfusion: gains that accumulate. Each stage is a kf-search --from the last
# stage's confirmed, minimised best member; the stage's front is A/B-timed on the held-out cases,
# its best confirmed member (highest held-out computation gain, accuracy no worse beyond noise)
# minimised and run under AddressSanitizer and UBSan (kf-patch sanitize), and, when that finds
# nothing, that patch is the next stage's base (one with a memory error or undefined behaviour is
# set aside: the next stage starts from the same base). Interrupted at any point, the same command
# goes on where it stopped (a stage's search resumes; a finished step is not redone).
#
#   bench/staged-search.sh OUT [FROM.patch]
#     STAGES=3 STAGE_TIME=60m METHOD=novelty SEARCH=configs/search-hot.yaml PAIRS=10 KEEP_SHARE=0.95
#     BUILD=build DB=mutation-db/kfusion.sqlite CONFIG=configs/kfusion.yaml (the search's target)
# OUT/stage-N/ is the stage's run folder (with confirmed.csv, best.min.patch/.diff, minimise.txt,
# sanitize.txt; best.min.unsafe.patch instead when the sanitizers reported it);
# OUT/stages.txt one line per finished stage.
set -euo pipefail
SRC="$(cd "$(dirname "$0")/.." && pwd)"
OUT=${1:?usage: bench/staged-search.sh OUT [FROM.patch]}
FROM=${2:-}
STAGES=${STAGES:-3}; STAGE_TIME=${STAGE_TIME:-60m}; METHOD=${METHOD:-novelty}
SEARCH=${SEARCH:-$SRC/configs/search-hot.yaml}; PAIRS=${PAIRS:-10}; KEEP_SHARE=${KEEP_SHARE:-0.95}
BUILD=${BUILD:-$SRC/build}; DB=${DB:-$SRC/mutation-db/kfusion.sqlite}
CONFIG=${CONFIG:-$SRC/configs/kfusion.yaml}
BIN="$BUILD/bin"
mkdir -p "$OUT"
[ -f "$DB" ] || "$BIN/kf-index" --config "$CONFIG" -p "$BUILD" --db "$DB"
base=$FROM
for s in $(seq 1 "$STAGES"); do
  run="$OUT/stage-$s"
  if [ -f "$run/best.min.patch" ]; then base="$run/best.min.patch"; continue; fi
  [ -f "$run/best.min.unsafe.patch" ] && continue  # (its best set aside: the same base)
  from=(); [ -n "$base" ] && from=(--from "$base")
  if [ -f "$run/run.json" ]; then
    "$BIN/kf-search" --resume "$run" --db "$DB"
  else
    "$BIN/kf-search" --$METHOD --config "$SEARCH" --db "$DB" --run "$run" --time-limit "$STAGE_TIME" "${from[@]}"
  fi
  [ -f "$run/confirmed.csv" ] || "$BIN/kf-search" --confirm "$run" --db "$DB" --pairs "$PAIRS" --first-pairs 2 --held-out-only
  # The confirmed member with the highest held-out computation gain.
  best=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $col["confirmed"] == 1 && (best == "" || $col["heldout.computation.median"] > g) {
      best = $col["member"]; g = $col["heldout.computation.median"] } END { print best }' "$run/confirmed.csv")
  if [ -z "$best" ]; then
    echo "stage $s: no member confirmed; the next stage starts from the same base" | tee -a "$OUT/stages.txt"
    continue
  fi
  "$BIN/kf-patch" --db "$DB" --config "$CONFIG" minimise "$run/pareto/$best.patch" \
    --keep-share "$KEEP_SHARE" --out "$run/best.min.part" > "$run/minimise.txt"
  if ! "$BIN/kf-patch" --db "$DB" --config "$CONFIG" sanitize "$run/best.min.part.patch" > "$run/sanitize.txt" 2>&1; then
    # (its verdict line printed: a case not clean; none: kf-patch itself failed, say a build)
    grep -q '^sanitize: variant ' "$run/sanitize.txt" \
      || { echo "stage $s: kf-patch sanitize failed: $(tail -3 "$run/sanitize.txt")" >&2; exit 1; }
    mv "$run/best.min.part.patch" "$run/best.min.unsafe.patch"; mv "$run/best.min.part.diff" "$run/best.min.unsafe.diff"
    echo "stage $s: member $best confirmed, but its minimised patch is not clean under the sanitizers ($run/sanitize.txt): set aside, the next stage starts from the same base" | tee -a "$OUT/stages.txt"
    continue
  fi
  mv "$run/best.min.part.diff" "$run/best.min.diff"; mv "$run/best.min.part.patch" "$run/best.min.patch"
  base="$run/best.min.patch"
  echo "stage $s: member $best confirmed; minimised to $(grep -vc '^#' "$base") edit(s): $base" | tee -a "$OUT/stages.txt"
done
