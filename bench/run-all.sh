#!/usr/bin/env bash
# Runs every benchmark script in bench/ (bench/*.sh other than this one) against a build folder.
set -euo pipefail
BUILD=${1:-build}
for b in "$(dirname "$0")"/*.sh; do
  [ "$(basename "$b")" = run-all.sh ] && continue
  # It clones and builds SLAMBench 1 (network, minutes): run it alone.
  [ "$(basename "$b")" = slambench-compare.sh ] && { echo "== slambench-compare.sh: skipped (run it alone)"; continue; }
  echo "== $(basename "$b")"
  bash "$b" "$BUILD"
done
