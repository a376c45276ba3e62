# kf-search on the tiny target: --novelty and --objective find the planted improvement (deleting
# the redundant loop halves prepare's cost); --random beside them; the front confirmed and raced.
# (Resumes after SIGKILL, the parallel executor and the run lock: resume_killed_tiny.sh.)
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
sed -e "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" \
    -e "s|evaluation: {reference_repeats: 3}|evaluation: {reference_repeats: 3, workdir: $KFGI_TMP/work}|" \
    "$KFGI_SRC/test/tiny-target/tiny.yaml" > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$I" --config tiny.yaml --db base.sqlite 2>/dev/null
# The planted improvement: a Pareto member with prepare's gain of 50 % and no loss of accuracy
# (deleting the first loop also halves prepare's work, but the estimate goes wrong).
for method in novelty objective random; do
  cp base.sqlite $method.sqlite
  "$S" --$method --config search.yaml --db $method.sqlite --run run-$method --seed 3 2> $method.log || fail "$method: $(cat $method.log)"
  [ -s run-$method/pareto.csv ] && [ -s run-$method/log.txt ] && [ -s run-$method/settings.json ] || fail "$method run folder"
  found=$(awk -F, 'NR > 1 && $6 >= 49.9 && $4 >= -0.001 { n++ } END { print n + 0 }' run-$method/pareto.csv)
  echo "  $method: $(grep -c . run-$method/pareto.csv) lines in pareto.csv, planted improvement in $found member(s); $(tail -1 run-$method/log.txt)"
  if [ $method != random ]; then [ "$found" -ge 1 ] || fail "$method did not find the planted improvement"; fi
  ls run-$method/pareto/000.patch run-$method/pareto/000.diff >/dev/null || fail "$method: member patch/diff"
  # The race below replays this run: its evaluations are cache hits, only its timing runs.
  if [ $method = novelty ]; then cp novelty.sqlite race.sqlite; fi
done
grep -q "^generation 4/4 " run-novelty/log.txt || fail "log lines"

# The front confirmed by A/B timing on the training and held-out cases (the tiny target's
# "time" is deterministic: the planted improvement's computation, prepare alone, gains 50 %).
"$S" --confirm run-novelty --pairs 3 --first-pairs 2 > confirm.out 2>confirm.err || fail "confirm: $(cat confirm.err)"
cat confirm.out
head -1 run-novelty/confirmed.csv | grep -q '^member,variant,cost_ext_gain,cost_ate_gain,pairs,raced,train.computation.median' \
  || fail "confirmed.csv header: $(head -1 run-novelty/confirmed.csv)"
confirmed=$(awk -F, 'NR > 1 && $16 == 50.000 && $17 == 50.000 && $22 >= 0 && $26 == 1 && $5 == 3 { n++ } END { print n + 0 }' \
  run-novelty/confirmed.csv)
[ "$confirmed" -ge 1 ] || fail "the planted improvement is not confirmed: $(cat run-novelty/confirmed.csv)"
# Three pairs all faster: Wilcoxon's one-sided p is 1/8, and no correction makes it smaller, so no
# member of the front holds at 5 % with it tested together with the others.
head -1 run-novelty/confirmed.csv | grep -q ',front_p,confirmed,failure$' || fail "front_p column: $(head -1 run-novelty/confirmed.csv)"
awk -F, 'NR > 1 && $27 == "" && $25 < 0.125 { bad = 1 } END { exit bad }' run-novelty/confirmed.csv \
  || fail "a front p below 1/8 from 3 pairs: $(cat run-novelty/confirmed.csv)"
grep -Eq "^[1-9][0-9]* of [0-9]+ member\(s\) timed confirmed; 0 of them with front p < 0.05" run-novelty/confirmed.txt \
  || fail "confirmed.txt front line: $(cat run-novelty/confirmed.txt)"
grep -q "rank correlation (Spearman) of the search's EXT gain and held-out computation gain" run-novelty/confirmed.txt \
  || fail "confirmed.txt: $(cat run-novelty/confirmed.txt)"
# pareto.csv carries the confirmation beside the cost gains; confirming again replaces it.
head -1 run-novelty/pareto.csv | grep -q ',edits,confirmed.measure,confirmed.time.median,confirmed.time.lo,confirmed.time.hi,confirmed.accuracy.median,confirmed.accuracy.lo,confirmed.accuracy.hi,confirmed$' \
  || fail "pareto.csv header: $(head -1 run-novelty/pareto.csv)"
awk -F, 'NR > 1 && $(NF-7) == "computation" && $(NF-6) == 50.000 && $NF == "yes" { n++ } END { exit n ? 0 : 1 }' run-novelty/pareto.csv \
  || fail "pareto.csv rows: $(cat run-novelty/pareto.csv)"
cp run-novelty/pareto.csv pareto.first
# One confirmation front end: kf-patch confirm takes the run folder as kf-search --confirm does.
"$KFGI_BIN/kf-patch" confirm run-novelty --pairs 2 --first-pairs 2 > confirm.out 2>confirm.err || fail "confirm again: $(cat confirm.err)"
grep -q "^A/B confirmation of the front of run-novelty" confirm.out || fail "kf-patch confirm RUN: $(head -3 confirm.out)"
[ "$(head -1 run-novelty/pareto.csv)" = "$(head -1 pareto.first)" ] && [ "$(wc -l < run-novelty/pareto.csv)" -eq "$(wc -l < pareto.first)" ] \
  || fail "a second confirmation changed pareto.csv's shape: $(cat run-novelty/pareto.csv)"
# kf-report shows it.
"$KFGI_BIN/kf-report" run-novelty --out report --no-held-out 2> report.err || fail "kf-report: $(cat report.err)"
grep -q "^## Confirmation (interleaved A/B timing)" report/report.md && grep -q "rank correlation (Spearman)" report/report.md \
  || fail "report.md has no confirmation: $(cat report/report.md)"
# A threshold that is no number is refused by name before anything is measured or rewritten
# (nan once made a member measured at +50 % [+50, +50] "confirmed: no").
confirmed_sum() { (cd run-novelty && sha256sum confirmed.csv confirmed.txt pareto.csv); }
confirmed_sum > confirmed.before
for v in nan inf -inf; do
  expect_fail 2 "--min-gain: '$v' is not a finite number" -- "$S" --confirm run-novelty --pairs 2 --first-pairs 2 --min-gain $v
  expect_fail 2 "--min-gain: '$v' is not a finite number" -- "$KFGI_BIN/kf-patch" confirm run-novelty --pairs 2 --min-gain $v
  expect_fail 2 "--min-gain: '$v' is not a finite number" -- "$KFGI_BIN/kf-compare" run-novelty --min-gain $v
  echo "1 2" | expect_fail 2 "--min-gain: '$v' is not a finite number" -- "$KFGI_BIN/kf-stats" verdict --min-gain $v
  echo 1 | expect_fail 2 "--level: '$v' is not a finite number" -- "$KFGI_BIN/kf-stats" paired --level $v
  expect_fail 2 "--level: '$v' is not a finite number" -- "$KFGI_BIN/kf-stats" proportion 1 2 --level $v
done
expect_fail 2 "--min-cost: 'nan' is not a finite number" -- "$KFGI_BIN/kf-patch" --config tiny.yaml minimise x.patch --min-cost nan
expect_fail 1 "--reference-point 'nan,0': expected the cost and accuracy gains \(two finite numbers" -- "$KFGI_BIN/kf-compare" run-novelty --reference-point nan,0
confirmed_sum | cmp -s - confirmed.before || fail "a refused threshold rewrote the confirmation"
# The same in a search config: a setting that is no finite number is refused naming the key.
sed 's/^parents: 0.5$/parents: .nan/' search.yaml > nan.yaml
grep -q '^parents: .nan$' nan.yaml || fail "config rewrite (nan)"
expect_fail 1 "nan.yaml: 'parents' is .nan; it must be a finite number" -- "$S" --novelty --config nan.yaml --db base.sqlite --run run-nan
[ ! -e run-nan ] || fail "a refused setting left a run folder"
expect_fail 2 "confirms a run: give it alone" -- "$S" --confirm run-novelty --novelty
expect_fail 1 "nowhere: not a kf-search run folder" -- "$S" --confirm nowhere

# Members entering the front A/B-timed as they enter (--race-pairs): the planted improvement is
# timed on the training case (computation +50 %, deterministic here) and stays; the race changes
# nothing of the search itself (the cost drives it): the same individuals as without it.
# (race.sqlite: the novelty run's database before any confirmation, so every A/B run and front
# timing in it is the race's own.)
"$S" --novelty --config search.yaml --db race.sqlite --run run-race --seed 3 --race-pairs 2 2> race.log || fail "race: $(cat race.log)"
head -1 run-race/pareto.csv | grep -q ',edits,timed.pairs,timed.time.median,timed.time.lo,timed.time.hi,timed.accuracy.median,timed.accuracy.lo,timed.accuracy.hi$' \
  || fail "raced pareto.csv header: $(head -1 run-race/pareto.csv)"
awk -F, 'NR > 1 && $6 >= 49.9 && $(NF-6) == 2 && $(NF-5) == 50.000 && $(NF-3) == 50.000 { n++ } END { exit n ? 0 : 1 }' \
  run-race/pareto.csv || fail "the planted improvement is not timed in pareto.csv: $(cat run-race/pareto.csv)"
head -1 run-race/front-timings.csv | grep -q '^variant,generation,ext_gain,ate_gain,measure,timed.pairs,.*,raced_out,failure$' \
  || fail "front-timings.csv header: $(head -1 run-race/front-timings.csv)"
[ "$(sqlite3 race.sqlite 'SELECT count(*) FROM front_timings')" -eq "$(($(grep -c . run-race/front-timings.csv) - 1))" ] \
  || fail "front_timings rows: $(sqlite3 race.sqlite 'SELECT * FROM front_timings')"
[ "$(sqlite3 race.sqlite "SELECT count(DISTINCT variant_hash) FROM ab_runs")" -ge 1 ] || fail "the race stored no A/B run"
grep -q "front: [0-9]* timed, [0-9]* raced out" run-race/log.txt || fail "the log says nothing of the race: $(cat run-race/log.txt)"
[ "$(sqlite3 race.sqlite 'SELECT group_concat(variant_hash) FROM individuals WHERE run_id = (SELECT max(id) FROM runs) ORDER BY generation, slot')" = \
  "$(sqlite3 novelty.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" ] \
  || fail "the race changed the search's individuals"
grep -q '"race_pairs": 2' run-race/settings.json || fail "settings.json: $(cat run-race/settings.json)"
expect_fail 1 "'race_pairs' is 1; it must be 0 \\(no timing during the search\\) or from 2 to 1000" -- \
  "$S" --novelty --config search.yaml --db base.sqlite --run run-bad-race --race-pairs 1
[ ! -e run-bad-race ] || fail "a refused run left its folder"

echo ok
