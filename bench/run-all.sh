#!/usr/bin/env bash
# Runs every benchmark script in bench/ (bench/*.sh other than this one) against a build folder.
set -euo pipefail
BUILD=${1:-build}
for b in "$(dirname "$0")"/*.sh; do
  [ "$(basename "$b")" = run-all.sh ] && continue
  echo "== $(basename "$b")"
  bash "$b" "$BUILD"
done
