# kf-report and kf-compare on a CI-sized real kfusion run (the shrunk config, 3 individuals, 2
# generations): the figures exist and are PNGs, every front member is re-measured on the
# held-out cases and shown.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"; R="$KFGI_BIN/kf-report"; C="$KFGI_BIN/kf-compare"
shrunk_kfusion_config > kfusion.yaml
sed -e "s|^target: kfusion.yaml|target: $KFGI_TMP/kfusion.yaml|" "$KFGI_SRC/configs/search.yaml" > search.yaml
"$I" --config kfusion.yaml --db k.sqlite 2>/dev/null
"$S" --novelty --config search.yaml --db k.sqlite --population 3 --generations 2 --seed 2 --run run 2> search.log \
  || fail "search: $(cat search.log)"
[ "$(grep -c . run/pareto.csv)" -ge 2 ] || fail "no valid individual in the short run: $(cat run/log.txt)"
"$R" run 2> report.log || fail "kf-report: $(cat report.log)"
for f in report.md front.png convergence.png member-000-gains.png member-000-pipelines.png member-000-render.png member-000.diff; do
  [ -s run/report/$f ] || fail "report: $f missing or empty"
done
for f in run/report/*.png; do
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
done
# Held out: lr-kt0 and lr-kt2 (role test) were run for every member and are in the database.
members=$(($(grep -c . run/pareto.csv) - 1))
[ "$(sqlite3 k.sqlite "SELECT count(*) FROM case_results WHERE case_name IN ('lr-kt0', 'lr-kt2')")" -ge $((2 * members)) ] \
  || fail "held-out cases not measured for the $members member(s)"
grep -q "lr-kt0 (test) EXT / ATE" run/report/report.md && grep -q "| evaluations per hour |" run/report/report.md \
  && grep -qE "^\| load average when timed \| median [0-9.]+, max [0-9.]+ on [0-9]+ cores here" run/report/report.md \
  || fail "report.md: $(head -40 run/report/report.md)"
[ "$(grep -cE '^\| 00[0-9] \| `[0-9a-f]{16}`' run/report/report.md)" -eq "$members" ] || fail "members in report.md"
grep -q "Not confirmed yet: \`kf-search --confirm .*/run\`" run/report/report.md || fail "report.md: no word on confirmation"
# A second report builds and runs nothing new: the held-out results come from the cache.
before=$(sqlite3 k.sqlite "SELECT count(*) FROM case_results")
"$R" run --out again 2>/dev/null || fail "second kf-report"
[ "$(sqlite3 k.sqlite "SELECT count(*) FROM case_results")" -eq "$before" ] || fail "the second report ran cases again"
cmp -s run/report/report.md again/report.md || fail "the two reports differ"
# kf-compare over this run (one method: no test to make).
"$C" run --held-out --out cmp > cmp.txt 2> cmp.err || fail "kf-compare: $(cat cmp.err)"
[ -s cmp/fronts.png ] && grep -q "| novelty | 2 | 2 | " cmp/compare.md || fail "compare: $(cat cmp/compare.md)"
# Errors.
expect_fail 1 "nowhere: not a kf-search run folder" -- "$R" nowhere
expect_fail 1 "member 99: the front has" -- "$R" run --member 99 --out bad
expect_fail 1 "--reference-point 'x': expected the cost and accuracy gains" -- "$C" run --reference-point x
echo ok
