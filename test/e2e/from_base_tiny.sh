# Gains that accumulate: kf-search --from BASE applies the base patch first to every member,
# takes gains against the base's variant and writes whole patches (the base's edits first);
# patches stay readable: no edit twice, no two edits of one target, a bound on their length; a
# base that does not fit the index is refused like any stale patch.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"; E="$KFGI_BIN/kf-eval"
tiny_config "cost: counts" > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" -e 's|^generations: 4|generations: 3|' \
  "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
printf 'max_edits: 2\n' >> search.yaml
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
loop=$(sqlite3 t.sqlite "SELECT id FROM statements WHERE kind = 'for' AND text LIKE '%check +=%'")
[ -n "$loop" ] || fail "no redundant loop in the index"
printf 'delete %s\n' "$loop" > base.patch
"$S" --novelty --config search.yaml --db t.sqlite --run run --seed 4 --from base.patch 2> search.err \
  || fail "kf-search --from: $(cat search.err)"
grep -q '"base": "delete '"$loop" run/settings.json || fail "the base is not in the run's settings: $(cat run/settings.json)"
ls run/pareto/000.patch > /dev/null || fail "no front"
for p in run/pareto/*.patch; do
  [ "$(grep -v '^#' "$p" | grep -v '^$' | head -1 | awk '{ print $1, $2 }')" = "delete $loop" ] \
    || fail "$p does not start with the base's edit: $(cat "$p")"
done
# The gain of a member in the run is against the base: the base halves prepare's work, so the
# member's gain against the unmodified program g satisfies (1 - g) = (1 - g_base) (1 - g_run).
member=run/pareto/000.patch
row=$(awk -F, 'NR == 2' run/pareto.csv)
run_gain=$(echo "$row" | cut -d, -f6)
gain_of() { tr -d ' \n' < "$1" | grep -oE '"gains":\[\{[^]]*' | grep -oE '"prepare":-?[0-9.e+-]+' | head -1 | cut -d: -f2; }
"$E" --config tiny.yaml --db t.sqlite --patch base.patch --case small > base.json || fail "base"
"$E" --config tiny.yaml --db t.sqlite --patch $member --case small > member.json || fail "member"
awk -v b="$(gain_of base.json)" -v m="$(gain_of member.json)" -v r="$run_gain" 'BEGIN {
  want = 100 * (1 - (1 - b / 100) * (1 - r / 100)); d = m - want; if (d < 0) d = -d
  exit !(b > 40 && d < 0.5) }' || fail "gains not against the base: base $(gain_of base.json), member $(gain_of member.json), in the run $run_gain"
# Every patch the run made: the base and at most max_edits more, no edit twice.
sqlite3 t.sqlite "SELECT patch FROM individuals" > all.txt
[ -s all.txt ] || fail "no individuals"
sqlite3 t.sqlite "SELECT rowid FROM individuals" | while read -r id; do
  sqlite3 t.sqlite "SELECT patch FROM individuals WHERE rowid = $id" | grep -v '^#' | grep -v '^$' > one.txt
  [ "$(wc -l < one.txt)" -le 3 ] || fail "individual $id holds more than the base and 2 edits: $(cat one.txt)"
  [ -z "$(sort one.txt | uniq -d)" ] || fail "individual $id holds an edit twice: $(cat one.txt)"
  [ -z "$(awk '$1 != "insert" { print $2 }' one.txt | sort | uniq -d)" ] || fail "individual $id edits one target twice: $(cat one.txt)"
done
# A base that does not fit the index is refused before anything of the run exists.
printf 'delete s000000000000\n' > stale.patch
expect_fail 1 "stale.patch:1: .*s000000000000" -- "$S" --novelty --config search.yaml --db t.sqlite --run stale --from stale.patch
[ ! -e stale ] || fail "a refused base left a run folder"
expect_fail 2 "--from" -- "$S" --resume run --from base.patch
echo ok
