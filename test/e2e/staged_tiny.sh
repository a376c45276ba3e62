# bench/staged-search.sh on the tiny target: two stages, each a search from the last stage's
# confirmed, minimised, sanitizer-clean best member (or from the same base when none was
# confirmed); the second stage's run starts from the first's patch; a second call redoes nothing.
source "$(dirname "$0")/lib.sh"
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
staged() {
  STAGES=2 STAGE_TIME=5m METHOD=objective SEARCH=search.yaml CONFIG=tiny.yaml DB=t.sqlite BUILD="$KFGI_BIN/.." \
    PAIRS=3 bash "$KFGI_SRC/bench/staged-search.sh" out
}
staged > first.out 2> first.err || fail "staged: $(tail -20 first.err)"
[ "$(grep -c '^stage ' out/stages.txt)" -eq 2 ] || fail "stages: $(cat out/stages.txt)"
for s in 1 2; do
  [ -s out/stage-$s/pareto.csv ] && [ -s out/stage-$s/confirmed.csv ] || fail "stage $s: $(ls out/stage-$s)"
done
# (NSGA-II on the tiny target finds a member faster at no accuracy loss in stage 1)
grep -q '^stage 1: member .* confirmed; minimised to 1 edit(s): out/stage-1/best.min.patch' out/stages.txt || fail "$(cat out/stages.txt)"
[ -s out/stage-1/best.min.patch ] && [ -s out/stage-1/best.min.diff ] || fail "no minimised patch: $(ls out/stage-1)"
grep -q '^sanitize: variant .*, 1 of 1 case(s) clean' out/stage-1/sanitize.txt || fail "sanitize: $(cat out/stage-1/sanitize.txt)"
# The second stage's base is the first's patch: its settings name it, every member holds it.
base=$(grep -v '^#' out/stage-1/best.min.patch | head -1 | sed 's/ *#.*//')
python3 -c "import json,sys; b=json.load(open('out/stage-2/settings.json')).get('base', ''); sys.exit(0 if sys.argv[1] in b else 1)" "$base" \
  || fail "stage 2 does not start from stage 1's patch: $(cat out/stage-2/settings.json)"
for p in out/stage-2/pareto/*.patch; do grep -qF -- "$base" "$p" || fail "$p lacks the base's edit $base"; done
variants=$(sqlite3 t.sqlite 'SELECT count(*) FROM variants')
staged > second.out 2> second.err || fail "second call: $(tail -5 second.err)"
[ "$(sqlite3 t.sqlite 'SELECT count(*) FROM variants')" -eq "$variants" ] || fail "the second call evaluated again"
echo "  $(cat out/stages.txt | tr '\n' ';')"
