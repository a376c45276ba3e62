# The methods a reviewer compares novelty search with, each a file behind method.h, each run two
# generations on the tiny target with the deterministic cost: --local (first-improvement local
# search), --sweep (every literal at fixed scales, then the good ones combined), --map-elites (an
# elite per behaviour cell: elites.csv and the QD score).
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
tiny_config "cost: counts" > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" -e 's|^generations: 4|generations: 2|' \
    -e 's|^weights: {delete: 1, insert: 1, replace: 1,|weights: {delete: 1, insert: 1, replace: 1, literal: 1,|' \
  "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
grep -q "literal: 1" search.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
patches() {  # patches RUN GENERATION: each individual's edits on one line, in slot order
  sqlite3 t.sqlite "SELECT replace(patch, char(10), ' | ') FROM individuals i JOIN runs r ON r.id = i.run_id
    WHERE r.folder LIKE '%/$1' AND i.generation = $2 ORDER BY i.slot"
}
for m in local sweep map-elites; do
  "$S" --$m --config search.yaml --db t.sqlite --run run-$m --seed 5 2> $m.err || fail "--$m: $(cat $m.err)"
  grep -q '^generation 2/2 ' run-$m/log.txt || fail "--$m log: $(cat run-$m/log.txt)"
  [ "$(wc -l < run-$m/pareto.csv)" -ge 2 ] || fail "--$m wrote no front: $(cat run-$m/pareto.csv)"
  grep -q "\"method\": \"$m\"" run-$m/settings.json || fail "--$m settings: $(cat run-$m/settings.json)"
done
# Local search: the second generation starts with the incumbent, the first individual of the
# first generation that improved on the unmodified program (or the empty patch when none did).
first_better=$(sqlite3 t.sqlite "SELECT replace(patch, char(10), ' | ') FROM individuals i JOIN runs r ON r.id = i.run_id
  WHERE r.folder LIKE '%/run-local' AND i.generation = 0 AND i.outcome = 'ok' AND i.cost_gain > 0 AND i.accuracy_gain >= 0 ORDER BY i.slot LIMIT 1")
[ "$(patches run-local 1 | head -1)" = "$first_better" ] || fail "local: the incumbent is not the first improvement: '$(patches run-local 1 | head -1)' vs '$first_better'"
# Every neighbour differs from the incumbent by one edit.
edits() { awk '{ print gsub(/ \| /, "") }'; }  # a patch line's number of edits
n=$(patches run-local 1 | head -1 | edits)
patches run-local 1 | tail -n +2 | while read -r p; do
  m=$(echo "$p" | edits)
  [ $((m - n)) -eq 1 ] || [ $((n - m)) -eq 1 ] || [ "$m" -eq "$n" ] || fail "local: a neighbour far from the incumbent: $p"
done
# The sweep: single literal edits, the same list whatever the seed.
[ -z "$(patches run-sweep 0 | grep -vE '^literal l[0-9a-f]{12} [^ ]+ \| $' || true)" ] || fail "sweep: not single literal edits: $(patches run-sweep 0)"
"$S" --sweep --config search.yaml --db t.sqlite --run run-sweep2 --seed 99 --generations 1 2>/dev/null || fail "sweep, seed 99"
[ "$(patches run-sweep 0)" = "$(patches run-sweep2 0)" ] || fail "sweep depends on the seed"
# sweep_kinds [literal, operator, delete] with sweep_singles 3: the three hottest singles of any
# kind, then at once the greedy combination, whose patches hold only edits of those singles.
{ cat search.yaml; echo "sweep_kinds: [literal, operator, delete]"; echo "sweep_singles: 3"; } > sweep-all.yaml
"$S" --sweep --config sweep-all.yaml --db t.sqlite --run run-sweep3 --generations 2 2> sweep3.err || fail "sweep, all kinds: $(cat sweep3.err)"
singles=$(patches run-sweep3 0 | head -3)
[ "$(echo "$singles" | grep -cE '^(literal|operator) [lo][0-9a-f]{12} [^ ]+ \| $|^delete s[0-9a-f]{12} \| $')" -eq 3 ] \
  || fail "sweep, all kinds: not three single edits first: $singles"
patches run-sweep3 0 | tail -n +4 | cat - <(patches run-sweep3 1) | tr '|' '\n' | sed 's/^ *//; s/ *$//' | grep . | sort -u |
  while read -r e; do echo "$singles" | grep -qF "$e" || fail "sweep_singles 3: an edit beyond the three singles: $e"; done
# Given 30 generations, the same sweep ends when it has nothing left to try (every single
# evaluated, every combination of its best member tried), not with 28 generations of repeats.
"$S" --sweep --config sweep-all.yaml --db t.sqlite --run run-sweep4 --generations 30 2> sweep4.err || fail "sweep to its end: $(cat sweep4.err)"
ran=$(grep -c '^generation ' run-sweep4/log.txt)
[ "$ran" -lt 30 ] || fail "the sweep ran all 30 generations: $(tail -3 run-sweep4/log.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) - count(DISTINCT variant_hash) FROM individuals WHERE run_id = (SELECT max(id) FROM runs) AND generation > 0")" -le 3 ] \
  || fail "the sweep repeated its variants: $(patches run-sweep4 1)"
# MAP-Elites: one elite per filled cell and the QD score.
[ -s run-map-elites/elites.csv ] && head -1 run-map-elites/elites.csv | grep -q '^cell,variant,ext_gain,ate_gain,edits$' \
  || fail "elites.csv: $(cat run-map-elites/elites.csv)"
cells=$(tail -n +2 run-map-elites/elites.csv | wc -l)
[ "$cells" -ge 1 ] && [ "$(tail -n +2 run-map-elites/elites.csv | cut -d, -f1 | sort -u | wc -l)" -eq "$cells" ] \
  || fail "elites: not one per cell: $(cat run-map-elites/elites.csv)"
grep -q "^filled cells $cells$" run-map-elites/elites.txt && grep -q '^QD score ' run-map-elites/elites.txt \
  || fail "elites.txt: $(cat run-map-elites/elites.txt)"
echo "  local, sweep and map-elites ran; map-elites filled $cells cell(s)"
echo ok
