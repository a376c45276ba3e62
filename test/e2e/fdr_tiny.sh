# bench/fdr.py on the tiny target, whose confirmation measure is its op counts (exact): null
# controls (an unreached statement deleted, a literal spelt otherwise, the empty patch) are never
# confirmed and every known effect (a loop of the measured pipeline run twice) is found slower;
# the same runs judged at their first pairs and per case; a second call measures nothing again.
source "$(dirname "$0")/lib.sh"
tiny_config "cost: counts" > tiny.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
"$KFGI_BIN/kf-eval" --config tiny.yaml --db t.sqlite --reference > /dev/null 2> ref.err || fail "reference: $(cat ref.err)"
fdr() { python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --nulls 6 --effects 2 \
  --pairs 3 --also-pairs 2 --effect-pipeline prepare --bin "$KFGI_BIN"; }
fdr > fdr.out 2> fdr.err || fail "fdr: $(cat fdr.err)"
for kind in 'null: unreached statement deleted' 'null: literal spelt otherwise' 'null: empty patch'; do
  grep -qE "^\| $kind \| 2 \| 0 \| 2 \| 0 \|" fdr/fdr.md || fail "$kind: $(cat fdr/fdr.md)"
done
grep -qE '^\| null \| 6 \| 0 \| 0 \| false discoveries 0\.0 %' fdr/fdr.md || fail "nulls: $(cat fdr/fdr.md)"
grep -qE '^\| known effect \| 2 \| 0 \| 2 \| power 100\.0 %' fdr/fdr.md || fail "effects: $(cat fdr/fdr.md)"
grep -q '^literal l[0-9a-f]* [0-9.]*0[0-9eE+-]*f\?$' fdr/controls/*-null-literal-*.patch || fail "respelt literal: $(cat fdr/controls/*-null-literal-*.patch)"
# The same runs judged at their first 2 pairs and per case (the tiny target's one training case).
for g in '2 | mean' '2 | small' '3 | mean' '3 | small'; do
  grep -qE "^\| $g \| 6 \| 0: 0\.0 % .* \| 0 \| 2 \| 2: 100\.0 %" fdr/fdr.md || fail "pairs and case $g: $(cat fdr/fdr.md)"
done
[ "$(grep -c ',effect: a loop run twice,' fdr/fdr.csv)" -eq 8 ] || fail "rows per effect (2 pairs x 2 cases): $(cat fdr/fdr.csv)"
# Every A/B run kept, in the order run: 8 controls x 3 pairs x 2 arms on the one case.
[ "$(grep -c '^[0-9][0-9][0-9]-' fdr/runs.csv)" -eq 48 ] || fail "runs.csv: $(head -3 fdr/runs.csv)"
awk -F, 'NR > 1 && $1 ~ /^001-/ { printf "%s%s ", $4, substr($5, 1, 1) }' fdr/runs.csv | grep -qx '0r 1v 2v 3r 4r 5v ' \
  || fail "runs.csv order of control 001: $(grep '^001-' fdr/runs.csv)"
# The floors table judges the same intervals again; op counts are exact, so every floor agrees.
grep -qE '^\| 0\.50 % \| 0 of 6: 0\.0 % .* \| 0 \| 2 of 2: 100\.0 %' fdr/fdr.md || fail "floors: $(cat fdr/fdr.md)"
rows=$(wc -l < fdr/fdr.csv)
fdr > /dev/null 2> again.err || fail "second call: $(cat again.err)"
[ "$(wc -l < fdr/fdr.csv)" -eq "$rows" ] && [ ! -s again.err ] || fail "the second call measured again: $(cat again.err)"
# --summary-only writes the table from the rows measured so far and measures nothing.
rm fdr/fdr.md
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --pairs 3 --summary-only --bin "$KFGI_BIN" \
  > summary.out 2> summary.err || fail "--summary-only: $(cat summary.err)"
grep -q '^| null | 6 | 0 | 0 |' fdr/fdr.md && [ ! -s summary.err ] && [ "$(wc -l < fdr/fdr.csv)" -eq "$rows" ] || fail "--summary-only: $(cat fdr/fdr.md summary.err)"
# A fdr.csv written before rows had their pairs and case (one row per control, the mean) is
# rewritten with them (the mean at --pairs) and summarised as before.
mkdir -p old && cp -r fdr/controls old/
python3 - <<'PY'
import csv
rows = [r for r in csv.DictReader(open("fdr/fdr.csv")) if r["case"] == "mean" and r["pairs"] == "3"]
fields = ["control", "kind", "patch", "measure", "median", "lo", "hi", "p", "verdict", "detail"]
with open("old/fdr.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
PY
# (Which pairs its rows had only the caller knows: without --pairs it is refused, left as it was.)
cp old/fdr.csv old.before
expect_fail 1 "fdr: old/fdr.csv was written before its rows named their pairs: give --pairs N" -- \
  python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out old --summary-only --bin "$KFGI_BIN"
cmp -s old/fdr.csv old.before || fail "old fdr.csv changed by a refused call"
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out old --pairs 3 --summary-only --bin "$KFGI_BIN" \
  > old.out 2> old.err || fail "old fdr.csv: $(cat old.err)"
head -1 old/fdr.csv | grep -q '^control,kind,patch,pairs,case,measure,' || fail "old fdr.csv not rewritten: $(head -1 old/fdr.csv)"
grep -q '^| null | 6 | 0 | 0 |' old/fdr.md && grep -q '^| known effect | 2 | 0 | 2 |' old/fdr.md || fail "old rows: $(cat old/fdr.md)"
# A folder planted with fewer known effects than asked for (fewer kinds of them existed then) is
# topped up: the missing ones planted after its last control and measured, nothing else again.
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --nulls 6 --effects 3 --pairs 3 \
  --effect-pipeline prepare --effect-pipeline solve --bin "$KFGI_BIN" > up.out 2> up.err || fail "top-up: $(cat up.err)"
ls fdr/controls/009-effect-loop-twice-s*.patch > /dev/null 2>&1 || fail "no control 009: $(ls fdr/controls)"
[ "$(ls fdr/controls | wc -l)" -eq 9 ] || fail "controls after the top-up: $(ls fdr/controls)"
[ "$(grep -c '^009-' fdr/fdr.csv)" -eq 2 ] && [ "$(wc -l < fdr/fdr.csv)" -eq "$((rows + 2))" ] \
  || fail "the top-up measured other than control 009: $(cat up.err)"
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out fdr --nulls 6 --effects 5 --pairs 3 \
  --effect-pipeline prepare --effect-pipeline solve --bin "$KFGI_BIN" > up2.out 2> up2.err || fail "second top-up: $(cat up2.err)"
grep -q "fdr: only 3 known effects can be planted (asked for 5)" up2.err && [ "$(wc -l < fdr/fdr.csv)" -eq "$((rows + 2))" ] \
  || fail "second top-up: $(cat up2.err)"
# --min-gain F goes to kf-patch confirm: a known effect smaller than the floor is not claimed.
mkdir -p floor && cp -r fdr/controls floor/
python3 "$KFGI_SRC/bench/fdr.py" --config tiny.yaml --db t.sqlite --out floor --nulls 6 --effects 3 --pairs 2 \
  --min-gain 99 --bin "$KFGI_BIN" > floor.out 2> floor.err || fail "--min-gain: $(cat floor.err)"
grep -q '^| known effect | 3 | 0 | 0 | power 0\.0 %' floor/fdr.md || fail "--min-gain 99: $(cat floor/fdr.md)"
echo ok
