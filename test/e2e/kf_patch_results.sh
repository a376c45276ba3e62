# kf-patch confirm / minimise / ablate on the tiny deterministic target: a patch padded with
# neutral edits (in hazards(), never called) around the planted improvement (the redundant loop:
# prepare's cost halves, the total drops by 40 %).
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; P="$KFGI_BIN/kf-patch"
sed -e "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" \
    -e "s|evaluation: {reference_repeats: 3}|evaluation: {reference_repeats: 3, workdir: $KFGI_TMP/work}|" \
    "$KFGI_SRC/test/tiny-target/tiny.yaml" > tiny.yaml
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$I" --db t.sqlite --dump > dump.json
loop=$(awk '/"id": / { id = $2 } /"text": "for \(std::size_t i = 0; i < data.size\(\); \+\+i\) \{\\n    check/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
[ -n "$loop" ] || fail "no id for the planted loop"
{
  for t in "std::abort();" "g_untracked = 1000;" "std::exit(0);"; do printf 'delete %s\n' "$(id_of "$t")"; done
  printf 'delete %s\n' "$loop"
  for t in "std::exit(3);" "for (;;) ++g_spin;"; do printf 'delete %s\n' "$(id_of "$t")"; done
} > padded.patch
[ "$(grep -c '^delete [0-9a-z]' padded.patch)" -eq 6 ] || fail "padded patch: $(cat padded.patch)"

# confirm: every pair gives the true gains (op counts): prepare +50 %, total +40 %, accuracy 0;
# the intervals contain them; four pairs all one way: exact Wilcoxon p = 2/16.
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 4 > confirm.txt || fail "confirm"
cat confirm.txt
grep -qE '^small +prepare +\+50\.00% \[ *\+50\.00%, *\+50\.00%\] +0\.125 +-$' confirm.txt || fail "prepare estimate"
grep -qE '^mean +total +\+40\.00% \[ *\+40\.00%, *\+40\.00%\] +0\.125 +faster$' confirm.txt || fail "mean total estimate"
# computation (the config's metrics.computation: prepare alone here) beside the total.
grep -qE '^small +computation +\+50\.00% \[ *\+50\.00%, *\+50\.00%\] +0\.125 +faster$' confirm.txt || fail "computation estimate"
grep -qE '^mean +computation +\+50\.00% \[ *\+50\.00%, *\+50\.00%\] +0\.125 +faster$' confirm.txt || fail "mean computation estimate"
grep -qE '^mean +accuracy +\+0\.00% \[ *\+0\.00%, *\+0\.00%\] +1 +-$' confirm.txt || fail "accuracy estimate"
grep -q 'a time gain is confirmed when its interval lies above +0.50 % (--min-gain)$' confirm.txt || fail "confirm's smallest gain claimed: $(head -1 confirm.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM ab_runs WHERE arm = 'variant'")" -eq 4 ] || fail "A/B runs not stored"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM ab_runs WHERE arm = 'reference'")" -eq 4 ] || fail "A/B reference runs not stored"
# --also-pairs K: from the same runs, the estimates of their first K pairs (what a K-pair
# confirmation would say: two pairs all one way, exact p = 2/4); no run more than the 4 pairs.
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 4 --also-pairs 2 > prefix.txt || fail "--also-pairs: $(cat prefix.txt)"
[ "$(grep -c '^A/B confirmation of variant' prefix.txt)" -eq 2 ] || fail "--also-pairs tables: $(cat prefix.txt)"
grep -q '^A/B confirmation of variant [0-9a-f]*: 2 interleaved pairs per case (the first 2 of the 4 measured);' prefix.txt || fail "prefix header: $(cat prefix.txt)"
sed -n '/the first 2 of the 4/,$p' prefix.txt | grep -qE '^mean +computation +\+50\.00% \[ *\+50\.00%, *\+50\.00%\] +0\.5 +faster$' || fail "prefix estimate: $(cat prefix.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM ab_runs WHERE arm = 'variant'")" -eq 8 ] || fail "--also-pairs ran more than its 4 pairs"
# --min-gain F: a gain confirmed only when its interval clears F (+50 % exactly is not above 50).
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 2 --min-gain 50 > floor.txt || fail "--min-gain: $(cat floor.txt)"
grep -qE '^mean +computation +\+50\.00% .* +no difference$' floor.txt || fail "--min-gain 50: $(cat floor.txt)"
grep -qE '^mean +total +\+40\.00% .* +no difference$' floor.txt || fail "--min-gain 50, total: $(cat floor.txt)"
expect_fail 2 "--min-gain" -- "$P" --config tiny.yaml --db t.sqlite confirm padded.patch --min-gain -1
# --json: the same estimates and verdicts for scripts (bench/fdr.py, bench/cost-rank.py), the
# full confirmation first, then each --also-pairs prefix; the table's verdict at the same floor.
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 3 --also-pairs 2 --min-gain 45 --json > confirm.json || fail "--json: $(cat confirm.json)"
python3 - confirm.json <<'PY' || fail "--json: $(cat confirm.json)"
import json, sys
j = json.load(open(sys.argv[1]))
assert [k["pairs"] for k in j] == [3, 2] and all(k["measured"] == 3 for k in j), j
assert all(k["min_gain"] == 45 and len(k["variant"]) > 8 for k in j), j
e = {(x["case"], x["measure"]): x for x in j[0]["estimates"]}
assert e[("mean", "computation")]["median"] == 50 and e[("mean", "computation")]["verdict"] == "faster", e
assert e[("mean", "total")]["lo"] == 40 and e[("mean", "total")]["verdict"] == "no difference", e
assert e[("small", "prepare")]["verdict"] is None and e[("mean", "accuracy")]["p"] == 1, e
PY
mkdir -p run-folder && expect_fail 1 "run-folder: --json is for a patch" -- "$P" --config tiny.yaml --db t.sqlite confirm run-folder --json
expect_fail 1 "the first 4 of 4 pairs: a prefix needs 2 <= pairs < the pairs measured" -- "$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 4 --also-pairs 4
# --against BASE: what the patch adds to its base. The padded patch against the planted edit
# alone adds nothing (all gains 0: not faster beyond noise); the base's runs are stored as such.
printf 'delete %s\n' "$loop" > base.patch
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --against base.patch --pairs 2 > against.txt || fail "confirm --against: $(cat against.txt)"
grep -q '^against base.patch (variant [0-9a-f]*), not the unmodified program$' against.txt || fail "against: $(cat against.txt)"
grep -qE '^mean +total +\+0\.00% \[ *\+0\.00%, *\+0\.00%\]' against.txt || fail "gain over the base: $(cat against.txt)"
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM ab_runs WHERE arm = 'base'")" -eq 2 ] || fail "base runs not stored as base"
# with --json, stdout is the JSON alone (the base named on stderr).
"$P" --config tiny.yaml --db t.sqlite confirm padded.patch --against base.patch --pairs 2 --json > against.json 2> against.err || fail "--against --json: $(cat against.err)"
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j[0]['pairs'] == 2, j" against.json || fail "--against --json: $(cat against.json)"
grep -q '^against base.patch' against.err || fail "--against --json: the base not named: $(cat against.err)"

# minimise: down to the planted edit alone, written with its diff.
"$P" --config tiny.yaml --db t.sqlite minimise padded.patch --pairs 3 > minimise.txt || fail "minimise: $(cat minimise.txt)"
cat minimise.txt
[ "$(grep -c '^delete ' padded.min.patch)" -eq 1 ] && grep -q "^delete $loop" padded.min.patch \
  || fail "minimal patch: $(cat padded.min.patch)"
grep -q '^-  for (std::size_t i = 0; i < data.size(); ++i) {' padded.min.diff || fail "minimal diff: $(cat padded.min.diff)"
[ "$(grep -c '^-[^-]' padded.min.diff)" -eq 3 ] || fail "minimal diff deletes more than the loop: $(cat padded.min.diff)"
# --keep-share: thresholds from the whole patch's own counted gain (here the planted edit's).
"$P" --config tiny.yaml --db t.sqlite minimise padded.patch --keep-share 0.9 --out share > share.txt || fail "minimise --keep-share: $(cat share.txt)"
[ "$(grep -c '^delete ' share.patch)" -eq 1 ] && grep -q "^delete $loop" share.patch || fail "--keep-share: $(cat share.patch)"
# An empty patch has nothing to minimise.
: > empty.patch
expect_fail 1 "empty.patch: no edits: nothing to minimise" -- "$P" --config tiny.yaml --db t.sqlite minimise empty.patch --min-cost 1 --min-accuracy 0

# ablate: the planted edit ranks first with the whole gain; the neutral ones add nothing.
"$P" --config tiny.yaml --db t.sqlite ablate padded.patch > ablate.txt || fail "ablate"
cat ablate.txt
sed -n 3p ablate.txt | grep -qE "^ +1 +4 +\+40\.00% +\+0\.00% .* delete $loop .*\[stmt for, prepare/prepare\]" \
  || fail "the planted edit is not ranked first: $(sed -n 3p ablate.txt)"
[ "$(grep -cE '^ +[2-6] +[0-9] +\+0\.00% +\+0\.00%' ablate.txt)" -eq 5 ] || fail "neutral edits with an effect"

# Literal and operator edits go through the same tools: the planted improvement made by an
# operator edit (the check loop's `i < data.size()` as `i > data.size()` runs it zero times),
# padded with a neutral literal edit and a neutral deletion in hazards().
sites() { sqlite3 t.sqlite "SELECT s.id FROM sites s JOIN functions f ON f.id = s.function_id WHERE $1 ORDER BY s.begin_offset"; }
check_op=$(sites "f.name = 'prepare' AND s.text = '<'" | sed -n 2p)
shift_lit=$(sites "f.name = 'hazards' AND s.text = '24'")
[ -n "$check_op" ] && [ -n "$shift_lit" ] || fail "no site ids: op '$check_op' literal '$shift_lit'"
printf 'literal %s 12\noperator %s >\ndelete %s\n' "$shift_lit" "$check_op" "$(id_of "std::abort();")" > sites.patch
"$P" --db t.sqlite check sites.patch > /dev/null || fail "site patch does not check"
"$P" --db t.sqlite diff sites.patch > sites.diff
grep -q '^+  for (std::size_t i = 0; i > data.size(); ++i) {' sites.diff || fail "operator diff: $(cat sites.diff)"
grep -q '^+  for (long i = 0; i < (1L << 12); ++i)' sites.diff || fail "literal diff: $(cat sites.diff)"
mkdir -p applied/test/tiny-target && cp "$KFGI_SRC/test/tiny-target/tiny.cpp" applied/test/tiny-target/
(cd applied && git apply ../sites.diff) || fail "git apply of the site diff"
"$P" --config tiny.yaml --db t.sqlite minimise sites.patch --pairs 3 > sites-min.txt || fail "minimise sites: $(cat sites-min.txt)"
[ "$(grep -cvE '^(#|$)' sites.min.patch)" -eq 1 ] && grep -q "^operator $check_op >" sites.min.patch \
  || fail "minimal site patch: $(cat sites.min.patch)"
"$P" --config tiny.yaml --db t.sqlite ablate sites.patch > sites-ablate.txt || fail "ablate sites"
cat sites-ablate.txt
sed -n 3p sites-ablate.txt | grep -qE "^ +1 +2 +\+40\.00% +\+0\.00% .* operator $check_op .*< -> > in: i < data.size\(\)" \
  || fail "the operator edit is not ranked first: $(sed -n 3p sites-ablate.txt)"
# A value of the wrong type is refused, naming the line.
printf 'literal %s 1.5\n' "$shift_lit" > bad-literal.patch
expect_fail 1 "bad-literal.patch:1: literal: '1.5' is not a decimal integer literal" -- "$P" --db t.sqlite check bad-literal.patch

# Errors: minimise with a bound the patch does not reach; no config; a case that does not exist.
expect_fail 1 "the whole patch does not pass the test itself" -- \
  "$P" --config tiny.yaml --db t.sqlite minimise padded.patch --min-cost 90 --min-accuracy 0
# (The older spelling, which results/ commands use, still works.)
expect_fail 1 "needs EXT >= 90.000000" -- \
  "$P" --config tiny.yaml --db t.sqlite minimise padded.patch --min-cost 90 --min-accuracy 0
expect_fail 1 "no case named 'nope'" -- "$P" --config tiny.yaml --db t.sqlite ablate padded.patch --case nope
expect_fail 2 "pairs" -- "$P" --config tiny.yaml --db t.sqlite confirm padded.patch --pairs 1

# A cost that does not repeat (here: one reference run, so nothing says it repeats) is not what
# ablate judges edits by: it counts them, says so, and ranks the planted edit as before.
sed 's/reference_repeats: 3,/reference_repeats: 1,/' tiny.yaml > once.yaml
grep -q "reference_repeats: 1," once.yaml || fail "config rewrite (one reference run)"
cp t.sqlite once.sqlite
"$P" --config once.yaml --db once.sqlite ablate padded.patch > once.txt 2> once.err || fail "ablate on counts: $(cat once.err)"
grep -q "once.yaml's cost (metrics) is not known to repeat (its reference runs differ, or there is one): each sub-patch is judged on counted costs (cost: counts)" once.err ||
  fail "ablate did not say it counts: $(cat once.err)"
sed -n 3p once.txt | grep -qE "^ +1 +4 +\+[1-9][0-9]\.[0-9]+% +\+0\.00% .* delete $loop " ||
  fail "the planted edit is not ranked first on counts: $(cat once.txt)"
echo ok
