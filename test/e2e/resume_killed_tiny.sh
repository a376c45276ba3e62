# kf-search on the tiny target: a run killed with SIGKILL at random moments and resumed each
# time ends exactly as an uninterrupted run; GNU Parallel as the executor gives the same run; one
# process per run; the command line's errors. (Split from kf_search_tiny.sh, so that ctest runs
# the two halves side by side.)
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$I" --config tiny.yaml --db base.sqlite 2>/dev/null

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

# The time limit is the run's, over its pieces: the stored generations keep the search seconds
# so far, a resume says where the run stands and starts no generation past the limit. SIGTERM
# (as Ctrl-C) ends a run with a line saying how to go on.
cp base.sqlite timed.sqlite
"$S" --novelty --config search.yaml --db timed.sqlite --run timed --seed 5 --population 6 --generations 40 \
  --time-limit 1h 2>timed1.err &
t=$!
for _ in $(seq 600); do grep -q '^generation 2/' timed/log.txt 2>/dev/null && break; sleep 0.05; done
kill -TERM $t; wait $t 2>/dev/null || true
grep -q "^kf-search: interrupted: every finished generation is stored; kf-search --resume timed goes on from there" timed1.err ||
  fail "SIGTERM said nothing: $(tail -2 timed1.err)"
gens=$(sqlite3 timed.sqlite 'SELECT count(*) FROM generations')
[ "$gens" -ge 2 ] && [ "$gens" -lt 40 ] || fail "the run to be stopped has $gens generations"
awk "BEGIN { exit !($(sqlite3 timed.sqlite 'SELECT max(search_seconds) FROM generations') > 0) }" ||
  fail "no search seconds stored: $(sqlite3 timed.sqlite 'SELECT generation, search_seconds FROM generations')"
sqlite3 timed.sqlite "UPDATE generations SET search_seconds = 3600"
"$S" --resume timed 2>timed2.err || fail "resume past the limit: $(cat timed2.err)"
grep -qE "^kf-search: resuming run [0-9]+ in timed: $gens of 40 generations done, [0-9]+ evaluations, 3600 s of search so far" timed2.err ||
  fail "no resuming line: $(cat timed2.err)"
[ "$(sqlite3 timed.sqlite 'SELECT count(*) FROM generations')" -eq "$gens" ] ||
  fail "a run past its time limit went on after a resume (the limit started again)"

# Errors.
expect_fail 2 "exactly one of --novelty" -- "$S" --config search.yaml --db base.sqlite
expect_fail 1 "nowhere: not a kf-search run folder" -- "$S" --resume nowhere
printf 'target: tiny.yaml\npopulaton: 3\n' > bad.yaml
expect_fail 1 "bad.yaml: unknown key 'populaton'" -- "$S" --novelty --config bad.yaml --db base.sqlite
echo ok
