# kf-search on the tiny target: --novelty and --objective find the planted improvement (deleting
# the redundant loop halves prepare's cost); --random beside them; a run killed with SIGKILL at
# random moments and resumed each time ends exactly as an uninterrupted run.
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
done
grep -q "^generation 4/4 " run-novelty/log.txt || fail "log lines"

# The front confirmed by A/B timing on the training and held-out cases (the tiny target's
# "time" is deterministic: the planted improvement's computation, prepare alone, gains 50 %).
"$S" --confirm run-novelty --pairs 3 --first-pairs 2 > confirm.out 2>confirm.err || fail "confirm: $(cat confirm.err)"
cat confirm.out
head -1 run-novelty/confirmed.csv | grep -q '^member,variant,cost_ext_gain,cost_ate_gain,pairs,raced,train.computation.median' \
  || fail "confirmed.csv header: $(head -1 run-novelty/confirmed.csv)"
confirmed=$(awk -F, 'NR > 1 && $16 == 50.000 && $17 == 50.000 && $22 >= 0 && $25 == 1 && $5 == 3 { n++ } END { print n + 0 }' \
  run-novelty/confirmed.csv)
[ "$confirmed" -ge 1 ] || fail "the planted improvement is not confirmed: $(cat run-novelty/confirmed.csv)"
grep -q "rank correlation (Spearman) of cost EXT gain and held-out computation gain" run-novelty/confirmed.txt \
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
expect_fail 2 "confirms a run: give it alone" -- "$S" --confirm run-novelty --novelty
expect_fail 1 "nowhere: not a kf-search run folder" -- "$S" --confirm nowhere

# Members entering the front A/B-timed as they enter (--race-pairs): the planted improvement is
# timed on the training case (computation +50 %, deterministic here) and stays; the race changes
# nothing of the search itself (the cost drives it): the same individuals as without it.
cp base.sqlite race.sqlite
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
[ "$(sqlite3 race.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" = \
  "$(sqlite3 novelty.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" ] \
  || fail "the race changed the search's individuals"
grep -q '"race_pairs": 2' run-race/settings.json || fail "settings.json: $(cat run-race/settings.json)"
expect_fail 1 "'race_pairs' is 1; it must be 0 \\(no timing during the search\\) or from 2 to 1000" -- \
  "$S" --novelty --config search.yaml --db base.sqlite --run run-bad-race --race-pairs 1
[ ! -e run-bad-race ] || fail "a refused run left its folder"

# Resume: an uninterrupted run, and a run killed 20 times at random moments, resumed each time.
cp base.sqlite whole.sqlite
"$S" --novelty --config search.yaml --db whole.sqlite --run whole --seed 5 --population 6 --generations 3 2>/dev/null
cp base.sqlite killed.sqlite
# Resume when the run folder exists; a kill before it was written means starting again.
# (exec: `launch &` is then kf-search itself, so kill -9 reaches it.)
launch() {
  if [ -f killed/run.json ]; then
    exec "$S" --resume killed 2>>launch.err
  else
    rm -rf killed
    exec "$S" --novelty --config search.yaml --db killed.sqlite --run killed --seed 5 --population 6 --generations 3 2>>launch.err
  fi
}
done_generations() { sqlite3 killed.sqlite 'SELECT count(*) FROM generations'; }
kills=0 attempts=0
RANDOM=7
launch & pid=$!
while [ $kills -lt 20 ]; do
  sleep "0.$(( RANDOM % 9 + 1 ))"
  if kill -0 $pid 2>/dev/null; then
    kill -9 $pid 2>/dev/null || true
    kills=$((kills + 1))
  fi
  wait $pid 2>/dev/null || true
  [ "$(done_generations)" -eq 3 ] && break
  attempts=$((attempts + 1))
  [ $attempts -lt 200 ] || fail "the killed run makes no progress"
  launch & pid=$!
done
wait $pid 2>/dev/null || true  # the last launch, left running by the loop
[ "$(done_generations)" -eq 3 ] || (launch) || fail "final resume: $(grep kf-search: launch.err | tail -3)"
[ $kills -ge 1 ] || fail "never killed"
echo "  killed $kills times"
q() { sqlite3 "$1" "SELECT archive || next FROM generations ORDER BY generation DESC LIMIT 1"; }
[ "$(q whole.sqlite)" = "$(q killed.sqlite)" ] || fail "final population or archive differs after $kills kills"
cmp -s whole/pareto.csv killed/pareto.csv || fail "Pareto front differs: $(diff whole/pareto.csv killed/pareto.csv)"
[ "$(sqlite3 whole.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" = \
  "$(sqlite3 killed.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" ] || fail "individuals differ"
# No evaluation lost or run twice: the same variants evaluated, each once.
[ "$(sqlite3 whole.sqlite 'SELECT count(*) FROM case_results')" = "$(sqlite3 killed.sqlite 'SELECT count(*) FROM case_results')" ] \
  || fail "evaluations: $(sqlite3 whole.sqlite 'SELECT count(*) FROM case_results') vs $(sqlite3 killed.sqlite 'SELECT count(*) FROM case_results')"
# GNU Parallel as the executor (one kf-eval worker per variant, two at once): the same run.
cp base.sqlite par.sqlite
"$S" --novelty --config search.yaml --db par.sqlite --run par --seed 5 --population 6 --generations 3 \
  --executor parallel --jobs 2 2>par.log || fail "parallel executor: $(cat par.log)"
[ "$(q whole.sqlite)" = "$(q par.sqlite)" ] || fail "parallel executor: final population or archive differs"
cmp -s whole/pareto.csv par/pareto.csv || fail "parallel executor: Pareto front differs: $(diff whole/pareto.csv par/pareto.csv)"
[ "$(sqlite3 whole.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" = \
  "$(sqlite3 par.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" ] \
  || fail "parallel executor: individuals differ"
[ ! -e par/batch ] || fail "parallel executor left its batch folder"
grep -q "compile rate [0-9.]* %" par/log.txt || fail "no compile rate in the log: $(tail -1 par/log.txt)"

# One process per run: a second kf-search on a running run fails at once, naming it.
cp base.sqlite busy.sqlite
"$S" --novelty --config search.yaml --db busy.sqlite --run busy --seed 5 --population 6 --generations 40 2>/dev/null &
busy=$!
for _ in $(seq 100); do [ -f busy/run.json ] && break; sleep 0.1; done
expect_fail 1 "busy: the run is in use by another kf-search \\(pid $busy\\)" -- "$S" --resume busy
kill -9 $busy; wait $busy 2>/dev/null || true
# Free again once it is gone (the kernel drops a dead process's lock): a resume gets going.
timeout 3 "$S" --resume busy 2>busy.err || true
! grep -q "in use" busy.err || fail "the lock outlived its process: $(cat busy.err)"

# Errors.
expect_fail 2 "exactly one of --novelty" -- "$S" --config search.yaml --db base.sqlite
expect_fail 1 "nowhere: not a kf-search run folder" -- "$S" --resume nowhere
printf 'target: tiny.yaml\npopulaton: 3\n' > bad.yaml
expect_fail 1 "bad.yaml: unknown key 'populaton'" -- "$S" --novelty --config bad.yaml --db base.sqlite
echo ok
