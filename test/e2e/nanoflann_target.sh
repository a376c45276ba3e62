# The second target (targets/nanoflann): a public header-only library nobody here wrote, its
# templates mutated in the header it ships, the runner prebuilt, the cost counted, the answers
# scored by the target's own checker; indexed, evaluated, searched and reported.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"; P="$KFGI_BIN/kf-patch"
T="$KFGI_SRC/targets/nanoflann"
sed -e "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" -e "s|^evaluation: {|evaluation: {workdir: $KFGI_TMP/work, |" \
  "$T/nanoflann.yaml" > nanoflann.yaml
"$I" --config nanoflann.yaml --db n.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
# The header's templates are indexed as written: the tree's search and build, hundreds of statements.
q() { sqlite3 n.sqlite "$1"; }
[ "$(q "SELECT COUNT(*) FROM statements")" -ge 500 ] || fail "statements: $(q "SELECT COUNT(*) FROM statements")"
[ "$(q "SELECT COUNT(*) FROM statements s JOIN functions f ON s.function_id = f.id WHERE f.pipeline = 'search'")" -ge 50 ] \
  || fail "search statements: $(q "SELECT f.name, COUNT(*) FROM statements s JOIN functions f ON s.function_id = f.id GROUP BY 1")"
grep -q "function in a header" index.err && fail "the indexed header reported as only included: $(cat index.err)"

# The reference: the checker scores the exact answer 1; counts in both pipelines.
"$E" --config nanoflann.yaml --db n.sqlite --reference --case small > ref.json 2> ref.err || fail "reference: $(cat ref.err)"
grep -q '"accuracy": 1.0,' ref.json || fail "reference accuracy: $(cat ref.json | head -30)"
for p in build search; do
  grep -qE "^ +\"$p\": [0-9.e+]{4,}" ref.json || fail "no $p cost: $(grep -A4 '"pipelines"' ref.json)"
done

# In the tree's search (nanoflann::KDTreeSingleIndexAdaptor::searchLevel, a member template):
# without the bound's update the search prunes less: the same answers for more work.
stmt() { q "SELECT s.id FROM statements s JOIN functions f ON s.function_id = f.id
            WHERE f.name = 'nanoflann::KDTreeSingleIndexAdaptor::searchLevel' AND s.text LIKE '$1%'"; }
id=$(stmt "mindistsq        = mindistsq + cut_dist - dst;")
[ -n "$id" ] || fail "no statement for the bound's update"
echo "delete $id" > slower.patch
"$E" --config nanoflann.yaml --db n.sqlite --patch slower.patch --case small > slower.json 2> slower.err || fail "eval: $(cat slower.err)"
grep -q '^        "outcome": "ok"' slower.json || fail "slower search: $(head -40 slower.json)"
awk '/"gains"/ { g = 1 } g && /"accuracy":/ { gsub(/,/, ""); a = $2 } g && /"search":/ { gsub(/,/, ""); s = $2; exit }
     END { exit !(a == 0 && s < 0) }' slower.json || fail "expected as exact and slower: $(sed -n '/"gains"/,$p' slower.json)"
# Without the farther child's search some queries get fewer than k neighbours: the unmodified
# runner rejects the answer.
id=$(stmt "if (mindistsq * epsError <= result_set.worstDist())")
echo "delete $id" > approx.patch
"$E" --config nanoflann.yaml --db n.sqlite --patch approx.patch --case small > approx.json
grep -q '"detail": "small: exit 3: knn: query [0-9]*: neighbour [0-9]* is out of range"' approx.json \
  || fail "an incomplete answer accepted: $(grep detail approx.json)"
# The checker: worse neighbours score above 1, a missing distance is a wrong output.
printf '1 2\n3 4\n' > want.txt; printf '1 2\n6 8\n' > worse.txt; printf '1 2\n3\n' > short.txt
[ "$("$T/check.sh" worse.txt want.txt)" = "ratio 1.500000000" ] || fail "check of worse: $("$T/check.sh" worse.txt want.txt)"
"$T/check.sh" short.txt want.txt > short.out && fail "check of a short answer passed"
grep -q "line 2: 1 distances, expected 2" short.out || fail "check of short: $(cat short.out)"
"$P" --db n.sqlite diff slower.patch | grep -q "^+++ b/targets/nanoflann/upstream/nanoflann.hpp" || fail "diff of the header"

# A short novelty search, then its report (the held-out case re-measured).
sed "s|^target: nanoflann.yaml|target: $KFGI_TMP/nanoflann.yaml|" "$T/search.yaml" > search.yaml
"$KFGI_BIN/kf-search" --novelty --config search.yaml --db n.sqlite --run run --seed 1 2> search.err || fail "search: $(cat search.err)"
grep -q "^generation 3/3 " run/log.txt || fail "search log: $(cat run/log.txt)"
[ "$(wc -l < run/pareto.csv)" -ge 2 ] || fail "no front: $(cat run/pareto.csv)"
"$KFGI_BIN/kf-report" run 2> report.err || fail "kf-report: $(cat report.err)"
grep -q "held-out" run/report/report.md || fail "report lacks the held-out case: $(head -40 run/report/report.md)"
echo "nanoflann_target: ok"
