# A timeout the machine's load caused is not the variant's. On the tiny target a busy-looping
# variant, run pinned to one CPU beside seven busy loops (an eighth of it), is given its timeout
# in CPU time for up to four timeouts of wall-clock time, and killed there short of it, having
# mostly waited for the CPU: kf-eval runs it again with the timeout doubled and says so; starved
# four times, it fails naming the load and stores nothing of the variant; and once the load is
# gone, the timeout it then reaches is its own, and stored.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
# (A timeout margin of half a second: the timeouts, doubled twice, stay short.)
tiny_config | sed 's/timeout_margin_s: 3,/timeout_margin_s: 0.5,/' > tiny.yaml
grep -q "timeout_margin_s: 0.5" tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$E" --config tiny.yaml --db t.sqlite --reference > /dev/null || fail "reference"
"$I" --db t.sqlite --dump > dump.json
printf 'insert %s before %s\n' "$(id_of "for (;;) ++g_spin;")" "$(id_of "double sum = 0;")" > spin.patch
load=()
start_load() { for _ in 1 2 3 4 5 6 7; do taskset -c 0 sh -c 'while :; do :; done' & load+=($!); done; }
stop_load() { kill "${load[@]}" 2>/dev/null || true; wait "${load[@]}" 2>/dev/null || true; load=(); }
trap stop_load EXIT
stored() { sqlite3 t.sqlite "SELECT count(*) FROM case_results"; }
before=$(stored)

start_load
expect_fail 1 "case small: starved by the machine's load \(killed at its [0-9]+ s timeout after [0-9.]+ s of CPU, [0-9.]+ s waiting for one(, still waiting at the kill)?\), four times in a row; nothing stored for this variant" -- \
  taskset -c 0 "$E" --config tiny.yaml --db t.sqlite --patch spin.patch --case small
[ "$(grep -c "starved by the machine's load (.*), run again" err.txt)" -eq 3 ] || fail "three reruns expected: $(cat err.txt)"
[ "$(stored)" -eq "$before" ] || fail "a starved run was stored: $(sqlite3 t.sqlite 'SELECT outcome, detail FROM case_results')"
stop_load
echo "  starved four times: failed, nothing stored"

start_load
taskset -c 0 "$E" --config tiny.yaml --db t.sqlite --patch spin.patch --case small > own.json 2> own.err &
ev=$!
for _ in $(seq 600); do grep -q "run again" own.err && break; sleep 0.1; done
grep -q "run again" own.err || fail "no rerun under load: $(cat own.err)"
stop_load
wait $ev || fail "kf-eval once the load was gone: $(cat own.err)"
grep -q '"outcome": "timeout"' own.json || fail "expected the variant's own timeout: $(grep -E '"(outcome|detail)"' own.json)"
[ "$(stored)" -eq "$((before + 1))" ] || fail "the variant's own timeout not stored once"
echo "  rerun once the load was gone: its own timeout, stored"
