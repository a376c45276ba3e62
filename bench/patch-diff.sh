#!/usr/bin/env bash
# kf-patch diff and kf-patch random on very long patches: peak memory and time (goals: diff of
# 100k inserts under 100 MB and 10 s; random linear in its edits).
set -euo pipefail
BUILD=${1:-build}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$BUILD/bin/kf-index" --config configs/kfusion.yaml -p "$BUILD" --db "$T/k.sqlite" 2>/dev/null
P="$BUILD/bin/kf-patch"
measure() { /usr/bin/time -f "%e s, peak %M KB" "$@" 2>&1 >/dev/null | tail -1; }
# One-line ingredient before one target (Volume::init), and an 18-line loop before another.
one=$(sqlite3 "$T/k.sqlite" "SELECT id FROM statements WHERE text = 'sizeZ = resolution;'")
at=$(sqlite3 "$T/k.sqlite" "SELECT id FROM statements WHERE text = 'dim = dimensions;'")
for n in 1000 10000 100000; do
  awk -v n="$n" -v l="insert $one before $at" 'BEGIN { for (i = 0; i < n; i++) print l }' > "$T/one.patch"
  echo "diff, $n one-line inserts: $(measure "$P" --db "$T/k.sqlite" diff "$T/one.patch")"
done
for n in 20000 100000; do
  echo "random --edits $n: $(measure "$P" --db "$T/k.sqlite" random --edits "$n" --seed 1)"
done
"$P" --db "$T/k.sqlite" random --edits 100000 --seed 1 > "$T/r.patch"
echo "diff, 100000 random edits: $(measure "$P" --db "$T/k.sqlite" diff "$T/r.patch")"
