# Validation cases (role validation) on the tiny target: never fitness, they judge a candidate
# under the program's contract. A patch that passes its training case (6,000 values: 1,000
# untracked of them leave the run valid) is refused on a validation case the program is also run
# with (2,000 values: the same 1,000 untracked make it invalid), by kf-patch validate, as a base
# (kf-search --from) and in a run's confirmation, naming the case and what failed.
source "$(dirname "$0")/lib.sh"
B="$KFGI_BIN"
for _ in 1 2 3; do cat "$KFGI_SRC/test/tiny-target/input.txt"; done > long.txt
tiny_config | sed -e "s|^  - {name: small, role: train, input: .*|  - {name: small, role: train, input: \"$KFGI_TMP/long.txt\"}\n  - {name: short, role: validation, input: \"{root}/test/tiny-target/input.txt\"}|" > tiny.yaml
grep -q "role: validation" tiny.yaml || fail "config rewrite: $(grep name: tiny.yaml)"
"$B/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
"$B/kf-index" --db t.sqlite --dump > dump.json
printf 'insert %s before %s\n' "$(id_of "g_untracked = 1000;")" "$(id_of "double sum = 0;")" > untracked.patch
loop=$(awk '/"id": / { id = $2 } /"text": "for \(std::size_t i = 0; i < data.size\(\); \+\+i\) \{\\n    check/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
printf 'delete %s\n' "$loop" > planted.patch

# It passes training: the run is valid there.
"$B/kf-eval" --config tiny.yaml --db t.sqlite --patch untracked.patch --case small > train.json || fail "train: $(cat train.json)"
grep -q '"outcome": "ok"' train.json || fail "the patch does not pass training: $(cat train.json)"
# Validation cases are not among the cases run by default (they are never fitness).
"$B/kf-eval" --config tiny.yaml --db t.sqlite --reference > ref.json
! grep -q '"short"' ref.json || fail "the default cases include the validation case: $(cat ref.json)"

# Refused on the validation case, naming it and what failed.
expect_fail 1 "untracked.patch: not valid on validation case short: not_valid: " -- \
  "$B/kf-patch" --config tiny.yaml --db t.sqlite validate untracked.patch
grep -qE "^short +refused: not_valid" out.txt || fail "validate's table: $(cat out.txt)"
# The planted improvement keeps the contract.
"$B/kf-patch" --config tiny.yaml --db t.sqlite validate planted.patch > ok.txt || fail "planted refused: $(cat ok.txt)"
grep -qE "^short +ok, accuracy \+0\.00 %" ok.txt && grep -q "1 of 1 case(s) valid" ok.txt || fail "validate ok: $(cat ok.txt)"

# Not a stage's base: a search --from it is refused before anything of the run exists.
printf 'target: %s\npopulation: 3\ngenerations: 1\nweights: {delete: 1, insert: 1, replace: 1, pipelines: {none: 0}}\n' \
  "$KFGI_TMP/tiny.yaml" > search.yaml
expect_fail 1 "untracked.patch: refused as a base: not valid on validation case short: not_valid" -- \
  "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run from-bad --from untracked.patch
[ ! -e from-bad ] || fail "a refused base left a run folder"

# Not confirmed: a run started before the contract named the validation case (the case then a
# held-out one), from the untracked base, so every member carries it; confirmed once the config
# names the case again: each member is refused there, untimed, and confirmed.csv says why.
sed 's/role: validation/role: test/' tiny.yaml > later.yaml
sed "s|$KFGI_TMP/tiny.yaml|$KFGI_TMP/later.yaml|" search.yaml > later-search.yaml
"$B/kf-search" --local --config later-search.yaml --db t.sqlite --run run --seed 1 --from untracked.patch 2> run.err ||
  fail "search from the base: $(cat run.err)"
[ -s run/pareto/000.patch ] || fail "no front: $(cat run.err)"
cp tiny.yaml later.yaml
"$B/kf-search" --confirm run --pairs 2 --first-pairs 2 > confirm.out 2> confirm.err || fail "confirm: $(cat confirm.err)"
grep -q "^confirm: member 000: not valid on validation case short: not_valid" confirm.err || fail "confirm's line: $(cat confirm.err)"
awk -F, 'NR > 1 && $NF !~ /not valid on validation case short/ { bad = 1 } END { exit bad }' run/confirmed.csv ||
  fail "a member not refused: $(cat run/confirmed.csv)"
grep -q "^0 of [0-9]* member(s) timed confirmed" run/confirmed.txt || fail "confirmed.txt: $(cat run/confirmed.txt)"
echo ok
