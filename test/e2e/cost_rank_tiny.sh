# bench/cost-rank.py on the tiny target, whose timed measure is its op counts (exact): three
# variants of different size (the check loop deleted, run twice, run three times) rank the same
# counted and timed (rho 1 for prepare and the computation); a second call measures nothing;
# --label L --counted-only adds L's row beside the same timings without timing again.
source "$(dirname "$0")/lib.sh"
tiny_config "cost: counts" > tiny.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
id() { sqlite3 t.sqlite "SELECT s.id FROM statements s JOIN functions f ON f.id = s.function_id
  WHERE f.name = 'prepare' AND s.slot = 'stmt' AND s.text LIKE '$1' ORDER BY s.begin_offset LIMIT 1"; }
check=$(id 'for%check +=%'); ret=$(id 'return sum;')
[ -n "$check" ] && [ -n "$ret" ] || fail "statement ids: '$check' '$ret'"
mkdir v
printf 'delete %s\n' "$check" > v/deleted.patch
printf 'insert %s before %s\n' "$check" "$check" > v/twice.patch
printf 'insert %s before %s\ninsert %s before %s\n' "$check" "$check" "$check" "$ret" > v/thrice.patch
rank() { python3 "$KFGI_SRC/bench/cost-rank.py" --config tiny.yaml --db t.sqlite --variants v --out out \
  --case held-out --pairs 2 --pipelines prepare,solve --bin "$KFGI_BIN" "$@"; }
rank > rank.out 2> rank.err || fail "cost-rank: $(cat rank.err)"
grep -qE '^\| counts \| held-out \| 1\.00 \(n=3\) \| [^|]+ \| 1\.00 \(n=3\) \|$' out/rank.md || fail "rho: $(cat out/rank.md rank.err)"
[ "$(grep -c '^deleted,held-out,counts,ok' out/variants.csv)" -eq 1 ] || fail "variants.csv: $(cat out/variants.csv)"
timings=$(ls out/rows/*.time.json | wc -l)
[ "$timings" -eq 3 ] || fail "$timings timings"
rank > /dev/null 2> again.err || fail "second call: $(cat again.err)"
! grep -q "on held-out:" again.err && [ "$(ls out/rows/*.json | wc -l)" -eq 6 ] || fail "the second call measured again"
rank --label again --counted-only > /dev/null 2> label.err || fail "--label: $(cat label.err)"
grep -qE '^\| again \| held-out \| 1\.00 \(n=3\) \|' out/rank.md && [ "$(ls out/rows/*.time.json | wc -l)" -eq 3 ] \
  || fail "--label again: $(cat out/rank.md)"
# Bad input: no case, no folder, a label that would escape the rows' names.
python3 "$KFGI_SRC/bench/cost-rank.py" --config tiny.yaml --db t.sqlite --variants v --out out 2> e1.err && fail "no --case accepted"
grep -q "name at least one --case" e1.err || fail "no --case: $(cat e1.err)"
rank --variants nowhere 2> e2.err && fail "a missing folder accepted"
grep -q "nowhere is not a folder of patches" e2.err || fail "missing folder: $(cat e2.err)"
rank --label a/b 2> e3.err && fail "label a/b accepted"
grep -q "may not hold" e3.err || fail "label: $(cat e3.err)"
echo "  rho 1.00 on the tiny target; resumable; labels"
