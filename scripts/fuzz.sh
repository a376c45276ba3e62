#!/usr/bin/env bash
# Runs every libFuzzer target of test/fuzz for SECONDS each, from its seed corpus (test/fuzz/seeds)
# plus what earlier runs found (BUILD/fuzz-corpus), and prints one line per target: executions,
# corpus size, crashes. Crash inputs stay in BUILD/fuzz-crashes/TARGET. Usage: fuzz.sh BUILD SECONDS
set -euo pipefail
BUILD=$(cd "${1:?build folder}" && pwd); SECONDS_EACH=${2:-60}
SRC=$(cd "$(dirname "$0")/.." && pwd)
printf '%-22s %8s %12s %8s %8s\n' target seconds executions corpus crashes
status=0
for bin in "$BUILD"/bin/fuzz_*; do
  t=$(basename "$bin"); seeds="$SRC/test/fuzz/seeds/${t#fuzz_}"
  corpus="$BUILD/fuzz-corpus/$t"; crashes="$BUILD/fuzz-crashes/$t"
  mkdir -p "$corpus" "$crashes"
  log="$BUILD/fuzz-$t.log"
  set +e
  (cd "$crashes" && "$bin" -max_total_time="$SECONDS_EACH" -print_final_stats=1 -rss_limit_mb=2048 \
     -max_len=65536 "$corpus" "$seeds") > "$log" 2>&1
  rc=$?
  set -e
  execs=$(awk '/stat::number_of_executed_units/ { print $2 }' "$log" | tail -1)
  found=$(find "$crashes" -type f | wc -l)
  printf '%-22s %8s %12s %8s %8s\n' "$t" "$SECONDS_EACH" "${execs:-?}" "$(find "$corpus" -type f | wc -l)" "$found"
  if [ "$rc" -ne 0 ] || [ "$found" -gt 0 ]; then status=1; grep -m3 -E "ERROR|SUMMARY|runtime error" "$log" >&2 || true; fi
done
exit $status
