# Objectives and validity from the config: their names in the log, the CSV columns and the
# report; an accuracy where higher is better turns the gain's sign; a `valid` rule alone decides
# which runs count; bad settings and the keys of before name the key.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
tiny_config > tiny.yaml
grep -q '^objectives: \[{name: EXT, metric: pipelines}, {name: ATE, metric: ate.rmse}\]$' tiny.yaml || fail "tiny.yaml's objectives line"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$I" --db t.sqlite --dump > dump.json
with_objectives() {  # with_objectives LINE > FILE: tiny.yaml with another objectives line
  sed "s|^objectives: .*|$1|" tiny.yaml
}

# Names from the config, in the search's log, pareto.csv and the report.
with_objectives "objectives: [{name: work, metric: pipelines}, {name: error, metric: ate.rmse}]" > named.yaml
sed "s|^target: tiny.yaml|target: $KFGI_TMP/named.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$KFGI_BIN/kf-search" --novelty --config search.yaml --db t.sqlite --run run --generations 2 --seed 1 2> search.err \
  || fail "search: $(cat search.err)"
grep -q "best work [-+][0-9.]* %  best error [-+][0-9.]* %" run/log.txt || fail "log: $(tail -1 run/log.txt)"
head -1 run/pareto.csv | grep -q "^member,variant,work_gain,error_gain," || fail "pareto.csv: $(head -1 run/pareto.csv)"
"$KFGI_BIN/kf-report" run --no-held-out 2> report.err || fail "kf-report: $(cat report.err)"
grep -q "| work (train, search) | error (train, search) |" run/report/report.md || fail "report: $(grep -m1 member run/report/report.md)"
grep -q "EXT\|ATE" run/report/report.md && fail "the report still says EXT or ATE: $(grep -m3 'EXT\|ATE' run/report/report.md)"

# The accuracy's direction: the same variant (the estimate left at 0: a larger error) loses
# accuracy when lower is better and gains it when higher is.
echo "delete $(id_of "estimate += data[i] / static_cast<double>(data.size());")" > worse.patch
accuracy_gain() { "$E" --config "$1" --db t.sqlite --patch worse.patch --case small \
  | awk '/"gains"/ { g = 1 } g && /"accuracy":/ { gsub(/,/, ""); print $2; exit }'; }
with_objectives "objectives: [{name: EXT, metric: pipelines}, {name: ATE, metric: ate.rmse, better: higher}]" > higher.yaml
lower=$(accuracy_gain tiny.yaml); higher=$(accuracy_gain higher.yaml)
awk -v l="$lower" -v h="$higher" 'BEGIN { exit !(l < 0 && h > 0 && l + h < 1e-9 && l + h > -1e-9) }' \
  || fail "accuracy gains lower $lower, higher $higher: expected opposite signs"

# Validity from the config (tiny.yaml's tracked/frames >= 0.6): the untracked variant fails the
# rule; another rule alone decides; without a rule every run that exits 0 counts.
g_untracked=$(id_of "g_untracked = 1000;"); first=$(id_of "double sum = 0;")
printf 'insert %s before %s\n' "$g_untracked" "$first" > untracked.patch
outcome() { "$E" --config "$1" --db t.sqlite --patch "$2" --case small | sed -n 's/^    "detail": "\(.*\)",$/\1/p'; }
with_valid() { sed "s|^valid: .*|$1|" tiny.yaml; }
"$E" --config tiny.yaml --db t.sqlite --reference --case small > /dev/null 2> valid.err || fail "reference: $(cat valid.err)"
outcome tiny.yaml untracked.patch | grep -q "^small: tracked/frames is 0.5, at least 0.6 required$" \
  || fail "untracked: $(outcome tiny.yaml untracked.patch)"
"$E" --config tiny.yaml --db t.sqlite --patch untracked.patch --case small | grep -q '"outcome": "not_valid"' || fail "not not_valid"
with_valid "valid: {metric: checksum, at_least: -1e9}" > other.yaml
"$E" --config other.yaml --db t.sqlite --reference --case small > /dev/null 2> other.err || fail "other rule: $(cat other.err)"
"$E" --config other.yaml --db t.sqlite --patch untracked.patch --case small | grep -q '"outcome": "ok"' \
  || fail "the rule alone should decide"
grep -v '^valid: ' tiny.yaml > norule.yaml
"$E" --config norule.yaml --db t.sqlite --reference --case small > norule.json 2> norule.err || fail "no rule: $(cat norule.err)"
! grep -q '"frames"\|"tracked"' norule.json || fail "the engine reports frames: $(head -20 norule.json)"
"$E" --config norule.yaml --db t.sqlite --patch untracked.patch --case small | grep -q '"outcome": "ok"' \
  || fail "without a rule every run counts"

# What the engine no longer knows is refused with the way to say it now.
sed 's|^metrics: {|metrics: {frames: frames, |' tiny.yaml > frames.yaml
expect_fail 1 "frames.yaml: unknown key 'metrics.frames' \(expected one of: accuracy, computation, pipelines\)" -- "$E" --config frames.yaml --db t.sqlite --reference
sed 's|^evaluation: {|evaluation: {untracked_limit: 0.4, |' tiny.yaml > limit.yaml
expect_fail 1 "limit.yaml: evaluation.untracked_limit is gone" -- "$E" --config limit.yaml --db t.sqlite --reference
sed 's|^run: \["{binary}",|run: ["{binary}", --max-untracked, "{untracked_limit}",|' tiny.yaml > placeholder.yaml
expect_fail 1 "placeholder.yaml: 'run': \{untracked_limit\} is gone; \{valid_limit\}" -- "$E" --config placeholder.yaml --db t.sqlite --reference
sed 's|^run: \["{binary}",|run: ["{binary}", --bound, "{valid_limit}",|' norule.yaml > nobound.yaml
expect_fail 1 "nobound.yaml: 'run' passes \{valid_limit\}.* no 'valid' rule" -- "$E" --config nobound.yaml --db t.sqlite --reference
grep -v '^objectives: ' tiny.yaml > noaccuracy.yaml
expect_fail 1 "noaccuracy.yaml: no accuracy: name where the metrics JSON keeps it" -- "$E" --config noaccuracy.yaml --db t.sqlite --reference

# Bad settings name the file and the key.
for bad in "objectives: [{name: EXT, metric: pipelines}]|'objectives' must list two" \
           "objectives: [{name: EXT, metric: pipelines}, {name: EXT, metric: ate.rmse}]|the two objectives are both named 'EXT'" \
           "objectives: [{name: 'a b', metric: pipelines}, {name: ATE, metric: ate.rmse}]|objectives\[0\].name 'a b': use letters" \
           "objectives: [{name: EXT, metric: pipelines}, {name: ATE, metric: ate.rmse, better: sideways}]|objectives\[1\].better is 'sideways'" \
           "objectives: [{name: EXT, metric: pipelines, better: higher}, {name: ATE, metric: ate.rmse}]|objectives\[0\] is the cost" \
           "objectives: [{name: EXT, metric: pipelines}, {name: ATE, metric: check}]|objectives\[1\].metric is check, but there is no 'check'" \
           "objectives: [{name: EXT, metric: pipelines}, {name: ATE, metric: ate.rmse, weight: 2}]|unknown key 'objectives\[1\].weight'"; do
  with_objectives "${bad%%|*}" > bad.yaml
  expect_fail 1 "bad.yaml: ${bad#*|}" -- "$E" --config bad.yaml --db t.sqlite --reference
done
for bad in "valid: {metric: tracked/frames}|'valid' needs one of at_least and at_most" \
           "valid: {metric: tracked/frames, at_least: 0.5, at_most: 1}|'valid' takes one of at_least and at_most, not both" \
           "valid: {metric: tracked/frames, at_least: .nan}|'valid.at_least' (is .nan; it )?must be a finite number" \
           "valid: {metric: tracked/, at_least: 1}|valid.metric 'tracked/': expected a JSON path, or two as A/B"; do
  with_valid "${bad%%|*}" > bad.yaml
  expect_fail 1 "bad.yaml: ${bad#*|}" -- "$E" --config bad.yaml --db t.sqlite --reference
done
sed 's|^metrics: {|metrics: {accuracy: other, |' tiny.yaml > twice.yaml
expect_fail 1 "twice.yaml: the accuracy is named twice" -- "$E" --config twice.yaml --db t.sqlite --reference
echo "objectives_tiny: ok"
