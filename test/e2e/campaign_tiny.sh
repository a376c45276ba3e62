# bench/campaign.sh on the tiny target: a 2 x 2 grid (two methods, two seeds, a tiny budget) on
# one database; a second call skips the finished runs and evaluates nothing; the runs share the
# cache (the second method's first generation, drawn from the same seed, is answered by the
# first's results, and counts in its budget all the same);
# kf-compare writes the table with A12, the behaviour cells and the convergence figure.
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
grid 2> second.err || fail "second call: $(cat second.err)"
[ "$(grep -c 'done before, skipped' second.err)" -eq 4 ] || fail "finished runs not skipped: $(cat second.err)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM variants")" -eq "$variants" ] || fail "the second call evaluated again"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM runs")" -eq 4 ] || fail "runs in the database: $(sqlite3 t.sqlite 'SELECT id, method, seed FROM runs')"
md=res/compare/compare.md
grep -q 'Vargha-Delaney A12' $md && grep -qE '^\| novelty vs objective \| [0-9.]+ \| [0-9.e-]+ \| [0-9.]+ \|' $md || fail "no A12: $(cat $md)"
grep -q 'behaviour cells reached' $md || fail "no cells: $(cat $md)"
# objective seed 1 draws its first generation as novelty seed 1 did: those variants are shared.
shared=$(awk -F'|' '$3 ~ /objective/ && $4 ~ / 1 / { gsub(/ /, "", $8); print $8 }' $md)
[ -n "$shared" ] && [ "$shared" -gt 0 ] || fail "objective seed 1 shared nothing with novelty seed 1: $(grep '^| [0-9]' $md)"
# ... and count in its budget as evaluations (answered by the other run's results, not computed),
# so every run of the grid gets the same number of generations from the same budget.
grep -q "^generation 1/4  evaluations 8  cache hits 0 .* 8 answered by results stored before the run" camp/runs/objective-1/log.txt \
  || fail "objective seed 1's first generation: $(head -1 camp/runs/objective-1/log.txt)"
[ "$(wc -l < camp/runs/objective-1/log.txt)" -eq "$(wc -l < camp/runs/novelty-1/log.txt)" ] \
  || fail "the shared cache gave objective seed 1 more generations: $(tail -1 camp/runs/*-1/log.txt)"
[ -s res/compare/convergence.png ] && grep -q 'filledcurves' res/compare/convergence.gp || fail "no convergence figure"
echo "  $(grep -c . res/compare/convergence.dat) convergence points; objective seed 1 shared $shared variant(s)"
