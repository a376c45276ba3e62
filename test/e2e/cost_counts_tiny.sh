# evaluation.cost: counts on the tiny target: the cost is compiler-inserted execution counts
# weighted by instructions per line, identical with and without a CPU hog beside it, it sees
# the planted improvement, and results of one cost are never taken for the other.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
tiny_config "cost: counts" > counts.yaml
sed 's/, cost: counts}/}/' counts.yaml > metrics.yaml
grep -q "cost: counts" counts.yaml && ! grep -q "cost:" metrics.yaml || fail "config rewrite"
"$I" --config counts.yaml --db t.sqlite 2>/dev/null
"$I" --db t.sqlite --dump > dump.json
loop=$(awk '/"id": / { id = $2 } /"text": "for \(std::size_t i = 0; i < data.size\(\); \+\+i\) \{\\n    check/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
printf 'delete %s\n' "$loop" > planted.patch
"$E" --config counts.yaml --db t.sqlite --reference > ref.json || fail "reference"
pipelines() { tr -d ' \n' < "$1" | grep -o '"pipelines":{[^}]*}' | head -1; }
# The reference's counts: both pipelines of the mutated file, in instructions (not seconds).
ref=$(pipelines ref.json)
[[ "$ref" =~ \"prepare\":[0-9]{4,}\.0,\"solve\":[0-9]{4,}\.0 ]] || fail "reference counts: $ref"

"$E" --config counts.yaml --db t.sqlite --patch planted.patch --case small > quiet.json
grep -q '"outcome": "ok"' quiet.json || fail "planted: $(cat quiet.json)"
# The planted improvement: prepare costs less, solve the same, accuracy unchanged.
tr -d ' \n' < quiet.json | grep -qE '"gains":\[\{"accuracy":0\.0,"case":"small","pipelines":\{"prepare":[1-9][0-9]\.[0-9]+,"solve":0\.0\}' ||
  fail "planted gains under counts: $(grep -A8 '"gains"' quiet.json)"

# The same variant again, measured afresh while two CPU hogs run: the very same cost.
sqlite3 t.sqlite "DELETE FROM case_results"
hog() { while :; do :; done; }
hog & h1=$!; hog & h2=$!
trap 'kill $h1 $h2 2>/dev/null || true' EXIT
"$E" --config counts.yaml --db t.sqlite --patch planted.patch --case small > busy.json
kill $h1 $h2; trap - EXIT
grep -q '"cached": false' busy.json || fail "the second measurement came from the cache"
[ "$(pipelines busy.json)" = "$(pipelines quiet.json)" ] ||
  fail "cost moved under load: $(pipelines quiet.json) quiet, $(pipelines busy.json) busy"

# A batch: with counts every core builds and runs at once; the planted variant costs the same.
sqlite3 t.sqlite "DELETE FROM case_results"
other=$(T='"text": "static_cast<void>(check);",' awk '/"id": / { id = $2 } index($0, ENVIRON["T"]) { gsub(/[",]/, "", id); print id; exit }' dump.json)
printf 'delete %s\n' "$other" > other.patch
"$E" --config counts.yaml --db t.sqlite --patch other.patch --patch planted.patch --patch other.patch --case small \
  --jobs 2 > batch.json
[ "$(tr -d ' \n' < batch.json | grep -o '"pipelines":{[^}]*}' | sed -n 3p)" = "$(pipelines quiet.json)" ] ||
  fail "the planted variant in a parallel batch: $(cat batch.json)"

# The same database with cost metrics: nothing taken from the counts (a reference of its own,
# the target's own numbers).
"$E" --config metrics.yaml --db t.sqlite --patch planted.patch --case small > timed.json
grep -q '"cached": false' timed.json || fail "a counts result was taken for a metrics one: $(cat timed.json)"
[ "$(pipelines timed.json)" != "$(pipelines quiet.json)" ] || fail "metrics cost equals the counts: $(pipelines timed.json)"
grep -q '"prepare": 0.004' timed.json || fail "the target's own cost: $(pipelines timed.json)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'small#%'")" -ge 1 ] &&
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'small+counts#%'")" -ge 1 ] ||
  fail "each cost needs a reference of its own: $(sqlite3 t.sqlite 'SELECT case_name FROM reference_runs')"
# The reference keeps each mutated line's cost (where the work goes), for weights.hot; a
# search aimed by it runs and stores the setting.
sqlite3 t.sqlite "SELECT metrics FROM reference_runs WHERE case_name LIKE 'small+counts#%'" | grep -q '"lines":{"test/tiny-target/tiny.cpp":{"' ||
  fail "reference line costs: $(sqlite3 t.sqlite "SELECT metrics FROM reference_runs WHERE case_name LIKE 'small+counts#%'" | head -c 300)"
# (A reference stored before line costs were kept has none: the search measures a new one.)
sqlite3 t.sqlite "UPDATE reference_runs SET metrics = json_remove(metrics, '\$.lines')"
refs=$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'small+counts#%'")
printf 'target: %s\npopulation: 4\ngenerations: 2\nweights: {delete: 1, insert: 1, replace: 1, hot: 1, pipelines: {none: 0}}\ntrain_cases: [small]\n' \
  "$KFGI_TMP/counts.yaml" > hot.yaml
"$KFGI_BIN/kf-search" --novelty --config hot.yaml --db t.sqlite --run run-hot --seed 2 2> hot.log || fail "hot search: $(cat hot.log)"
grep -q '"hot": 1.0' run-hot/settings.json || fail "settings keep weights.hot: $(cat run-hot/settings.json)"
grep -q "^generation 2/2 " run-hot/log.txt || fail "hot search log: $(cat run-hot/log.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'small+counts#%' AND metrics LIKE '%\"lines\"%'")" -eq 1 ] &&
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'small+counts#%'")" -eq $((refs + 1)) ] ||
  fail "a reference without line costs was not measured again for weights.hot"
# Counts at three reference runs (the default): each run counts afresh, so the reference is one
# run's count and the empty patch gains nothing (the counters once added up to 1x, 2x, 3x: every
# variant gained 50 %).
sed 's/reference_repeats: 1,/reference_repeats: 3,/' counts.yaml > counts3.yaml
grep -q "reference_repeats: 3," counts3.yaml || fail "config rewrite (3 repeats)"
: > empty.patch
"$I" --config counts3.yaml --db t3.sqlite 2>/dev/null
"$E" --config counts3.yaml --db t3.sqlite --reference > ref3.json || fail "reference at 3 repeats"
[ "$(sqlite3 t3.sqlite "SELECT count(DISTINCT json_extract(metrics, '\$.pipelines.prepare')) || ' ' || count(*) FROM reference_runs")" = "1 6" ] ||
  fail "three counted reference runs differ: $(sqlite3 t3.sqlite "SELECT case_name, json_extract(metrics, '\$.pipelines') FROM reference_runs")"
"$E" --config counts3.yaml --db t3.sqlite --patch empty.patch --case small > empty3.json
tr -d ' \n' < empty3.json | grep -q '"pipelines":{"prepare":0.0,"solve":0.0}' ||
  fail "the empty patch gains under counts at 3 repeats: $(grep -A8 '"gains"' empty3.json)"
# A bad cost is refused, naming the key.
sed 's/cost: counts/cost: cycles/' counts.yaml > bad.yaml
expect_fail 1 "bad.yaml: 'evaluation.cost' is 'cycles'; it must be metrics or counts" -- "$E" --config bad.yaml --db t.sqlite --reference
echo ok
