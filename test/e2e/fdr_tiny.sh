# bench/fdr.py on the tiny target, whose confirmation measure is its op counts (exact): null
# controls (an unreached statement deleted, a literal spelt otherwise, the empty patch) are never
# confirmed and every known effect (a loop of the measured pipeline run twice) is found slower;
# a second call measures nothing again.
source "$(dirname "$0")/lib.sh"
tiny_config "cost: counts" > tiny.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
"$KFGI_BIN/kf-eval" --config tiny.yaml --db t.sqlite --reference > /dev/null 2> ref.err || fail "reference: $(cat ref.err)"
fdr() { python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --nulls 6 --effects 2 \
  --pairs 2 --effect-pipeline prepare --bin "$KFGI_BIN"; }
fdr > fdr.out 2> fdr.err || fail "fdr: $(cat fdr.err)"
for kind in 'null: unreached statement deleted' 'null: literal spelt otherwise' 'null: empty patch'; do
  grep -qE "^\| $kind \| 2 \| 0 \| 2 \| 0 \|" fdr/fdr.md || fail "$kind: $(cat fdr/fdr.md)"
done
grep -qE '^\| null \| 6 \| 0 \| 0 \| false discoveries 0\.0 %' fdr/fdr.md || fail "nulls: $(cat fdr/fdr.md)"
grep -qE '^\| known effect \| 2 \| 0 \| 2 \| power 100\.0 %' fdr/fdr.md || fail "effects: $(cat fdr/fdr.md)"
grep -q '^literal l[0-9a-f]* [0-9.]*0[0-9eE+-]*f\?$' fdr/controls/*-null-literal-*.patch || fail "respelt literal: $(cat fdr/controls/*-null-literal-*.patch)"
rows=$(wc -l < fdr/fdr.csv)
fdr > /dev/null 2> again.err || fail "second call: $(cat again.err)"
[ "$(wc -l < fdr/fdr.csv)" -eq "$rows" ] && [ ! -s again.err ] || fail "the second call measured again: $(cat again.err)"
# --summary-only writes the table from the rows measured so far and measures nothing.
rm fdr/fdr.md
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --pairs 2 --summary-only --bin "$KFGI_BIN" \
  > summary.out 2> summary.err || fail "--summary-only: $(cat summary.err)"
grep -q '^| null | 6 | 0 | 0 |' fdr/fdr.md && [ ! -s summary.err ] && [ "$(wc -l < fdr/fdr.csv)" -eq "$rows" ] || fail "--summary-only: $(cat fdr/fdr.md summary.err)"
