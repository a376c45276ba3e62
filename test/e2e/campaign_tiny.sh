# bench/campaign.sh on the tiny target: a 2 x 2 grid (two methods, two seeds, a tiny budget) on
# one database; a second call skips the finished runs and evaluates nothing; the runs share the
# cache (the second method's first generation, drawn from the same seed, is answered by the
# first's results, and counts in its budget all the same);
# kf-compare writes the table with A12, the behaviour cells, the convergence figure and each run's
# pick judged and A/B-timed on the held-out cases (timed once: a second call reuses the timings); a fresh
# checkout (no campaign folder, a new database) with the committed results skips every finished
# run and compares them from their histories to the same table.
source "$(dirname "$0")/lib.sh"
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
grid() {
  METHODS="novelty objective" SEEDS="1 2" BUDGET=12 SEARCH=search.yaml DB=t.sqlite BUILD="$KFGI_BIN/.." \
    RESULTS=res bash "$KFGI_SRC/bench/campaign.sh" camp
}
grid 2> first.err || fail "campaign: $(cat first.err; tail -20 camp/search.log)"
for r in novelty-1 novelty-2 objective-1 objective-2; do
  [ -f camp/runs/$r/done ] && [ -s res/$r/pareto.csv ] && [ -s res/$r/settings.json ] || fail "run $r: $(ls camp/runs/$r res/$r)"
done
variants=$(sqlite3 t.sqlite "SELECT count(*) FROM variants")
# STATUS=1 says where the grid stands and runs nothing.
STATUS=1 METHODS="novelty objective" SEEDS="1 2" BUDGET=12 SEARCH=search.yaml DB=t.sqlite BUILD="$KFGI_BIN/.." \
  RESULTS=res bash "$KFGI_SRC/bench/campaign.sh" camp > status.txt 2>&1 || fail "STATUS=1: $(cat status.txt)"
grep -qE '^objective-2 +done: [0-9]+ evaluations, [0-9]+ generations, [0-9]+ min$' status.txt \
  && grep -qx 'campaign: 4 of 4 runs done' status.txt || fail "status: $(cat status.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM variants")" -eq "$variants" ] || fail "STATUS=1 evaluated"
# Each run's pick (best training EXT at no training ATE loss) A/B-timed on the held-out cases
# (TIME_PAIRS, 5), kept in timed.csv.
timed=$(grep -c . res/compare/timed.csv)
[ "$timed" -ge 2 ] || fail "no member timed: $(cat res/compare/timed.csv)"
grep -qE '^\| novelty-1 \| novelty \| 1 \|.* \| [+-][0-9.]+ % \[[+-][0-9.]+ %, [+-][0-9.]+ %\] \(5 pairs, (faster|no difference|slower)\) \|$' res/compare/compare.md \
  || fail "no timed column: $(grep '^| [a-z]*-[0-9]' res/compare/compare.md)"
grep -qE '^\| novelty \| 2 \|.* \| [0-2] of 2 \| [^|]+ \| [0-2] of [1-2] \| [0-9.]+ \[' res/compare/compare.md \
  || fail "no count of timed faster: $(grep '^| novelty |' res/compare/compare.md)"
cp res/compare/timed.csv timed.first
grid 2> second.err || fail "second call: $(cat second.err)"
cmp -s timed.first res/compare/timed.csv || fail "the second call timed again: $(diff timed.first res/compare/timed.csv)"
[ "$(grep -c 'done before, skipped' second.err)" -eq 4 ] || fail "finished runs not skipped: $(cat second.err)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM variants")" -eq "$variants" ] || fail "the second call evaluated again"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM runs")" -eq 4 ] || fail "runs in the database: $(sqlite3 t.sqlite 'SELECT id, method, seed FROM runs')"
md=res/compare/compare.md
# runs.csv: the same runs for scripts, a row each, the timed verdict in the last column.
[ "$(grep -c . res/compare/runs.csv)" -eq 5 ] && head -1 res/compare/runs.csv | grep -q '^run,method,seed,.*,timed_verdict$' \
  && grep -qE '^novelty-1,novelty,1,.*,5,(faster|no difference|slower)$' res/compare/runs.csv || fail "runs.csv: $(cat res/compare/runs.csv)"
# The member timed is the run's pick (runs.csv's pick_variant), not one the held-out cases chose.
pick=$(awk -F, '$1 == "novelty-1" { print $14 }' res/compare/runs.csv)
[ -n "$pick" ] && grep -q "^$pick," res/compare/timed.csv || fail "novelty-1's pick '$pick' was not the member timed: $(cat res/compare/timed.csv)"
grep -q 'Vargha-Delaney A12' $md && grep -qE '^\| novelty vs objective \| [0-9.]+ \| [0-9.e-]+ \| [0-9.]+ \|' $md || fail "no A12: $(cat $md)"
grep -q 'behaviour cells reached' $md || fail "no cells: $(cat $md)"
# objective seed 1 draws its first generation as novelty seed 1 did: those variants are shared.
shared=$(awk -F'|' '$3 ~ /objective/ && $4 ~ / 1 / { gsub(/ /, "", $8); print $8 }' $md)
[ -n "$shared" ] && [ "$shared" -gt 0 ] || fail "objective seed 1 shared nothing with novelty seed 1: $(grep '^| [a-z]*-[0-9]' $md)"
# ... and count in its budget as evaluations (answered by the other run's results, not computed),
# so every run of the grid gets the same number of generations from the same budget.
grep -q "^generation 1/4  evaluations 8  cache hits 0 .* 8 answered by results stored before the run" camp/runs/objective-1/log.txt \
  || fail "objective seed 1's first generation: $(head -1 camp/runs/objective-1/log.txt)"
[ "$(wc -l < camp/runs/objective-1/log.txt)" -eq "$(wc -l < camp/runs/novelty-1/log.txt)" ] \
  || fail "the shared cache gave objective seed 1 more generations: $(tail -1 camp/runs/*-1/log.txt)"
[ -s res/compare/convergence.png ] && grep -q 'filledcurves' res/compare/convergence.gp || fail "no convergence figure"
echo "  $(grep -c . res/compare/convergence.dat) convergence points; objective seed 1 shared $shared variant(s)"
# The next session: a clean clone holds only the committed results (their done marks and
# histories); the campaign folder and the database are gone.
grep '^| ' $md | grep -v 'held-out' > table.before || true
# (its timings are committed with the results: kept, so the same table)
rm -rf camp t.sqlite
find res/compare -type f ! -name timed.csv -delete
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
grid 2> third.err || fail "third call: $(cat third.err; tail -5 camp/search.log)"
[ "$(grep -c 'done before (its results alone), skipped' third.err)" -eq 4 ] || fail "results not taken as finished: $(cat third.err)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM runs")" -eq 0 ] || fail "the third call ran a search"
grep -q 'compared 4 run(s)' third.err || fail "third call: $(cat third.err)"
grep '^| ' $md | grep -v 'held-out' > table.after || true
[ -s table.before ] && cmp -s table.before table.after || fail "the comparison from the histories differs: $(diff table.before table.after)"
# A history that is not one is refused naming it; --held-out without a database for it too.
mkdir -p bad && echo '{"schema": "something else"}' > bad/history.json
expect_fail 1 "bad/history.json: not a run history of schema 'kfgi-run-history 1'" -- "$KFGI_BIN/kf-compare" --out cmp-bad --target tiny.yaml bad
expect_fail 1 "res/novelty-1: a run's history without its run folder: --held-out needs --db and --target" -- \
  "$KFGI_BIN/kf-compare" --held-out --out cmp-bad res/novelty-1
expect_fail 1 "--time-pairs times the runs' picks on the held-out cases: give --held-out with it" -- \
  "$KFGI_BIN/kf-compare" --time-pairs 3 --out cmp-bad res/novelty-1
# An unfinished run survives a clean clone: killed mid-run, its small files saved (SAVE=1, with
# run.json and the history), then resumed from them in a new checkout (no campaign folder, a new
# database): it ends as it did uninterrupted (the individuals of novelty seed 1 above), and its
# saved run.json goes once it is finished (kf-compare reads a finished run from its history).
grid2() {
  METHODS=novelty SEEDS=1 BUDGET=12 SEARCH=search.yaml DB=t2.sqlite BUILD="$KFGI_BIN/.." \
    RESULTS=res2 bash "$KFGI_SRC/bench/campaign.sh" camp2
}
"$KFGI_BIN/kf-index" --config tiny.yaml --db t2.sqlite 2>/dev/null
(grid2 2> cut.err) & pid=$!
for _ in $(seq 600); do [ -f camp2/runs/novelty-1/history.json ] && break; sleep 0.05; done
pkill -9 -f "campaign.sh camp2" || true; pkill -9 -f "kf-search --novelty --config search.yaml --db t2.sqlite" || true
wait $pid 2>/dev/null || true
[ ! -f camp2/runs/novelty-1/done ] || fail "the run finished before it could be cut"
SAVE=1 grid2 2> save.err || fail "save: $(cat save.err)"
[ -f res2/novelty-1/run.json ] && [ -f res2/novelty-1/history.json ] && [ ! -f res2/novelty-1/done ] || fail "saved: $(ls res2/novelty-1)"
rm -rf camp2 t2.sqlite
STATUS=1 grid2 > status2.txt 2>&1 && grep -qE '^novelty-1 +unfinished: [0-9]+ evaluations, [1-9][0-9]* generations$' status2.txt \
  && grep -qx 'campaign: 0 of 1 runs done' status2.txt || fail "status of the saved run: $(cat status2.txt)"
"$KFGI_BIN/kf-index" --config tiny.yaml --db t2.sqlite 2>/dev/null
grid2 2> resumed.err || fail "resumed in the new checkout: $(cat resumed.err; tail -5 camp2/search.log)"
grep -q 'novelty seed 1: unfinished in another checkout, resumed from its saved history' resumed.err || fail "$(cat resumed.err)"
[ -f camp2/runs/novelty-1/done ] && [ -f res2/novelty-1/done ] && [ ! -f res2/novelty-1/run.json ] || fail "finished: $(ls res2/novelty-1)"
hashes_of_history() { python3 -c "import json,sys; print(','.join(i['hash'] for g in json.load(open(sys.argv[1]))['generations'] for i in g['evaluated']))" "$1"; }
[ "$(hashes_of_history res2/novelty-1/history.json)" = "$(hashes_of_history res/novelty-1/history.json)" ] \
  || fail "the resumed run differs from the uninterrupted one"
echo ok
