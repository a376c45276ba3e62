# A header among the mutated files: kf-index indexes it (through the command of the unit that
# includes it), a variant writes all its files before compiling, compiles the translation units
# only (never the header on its own: no "multiple definition"), and the units see the variant's
# header, not the original. Here the header is the tiny target's counting Series (a test config
# only: its count is what measures the tiny target, which no real config may make mutable).
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
tiny_config | sed -e 's|files: \[test/tiny-target/tiny.cpp\]|files: [test/tiny-target/tiny.cpp, test/tiny-target/tiny.h]|' \
  -e 's|^    hazards: {kernel: hazards, pipeline: none}|    hazards: {kernel: hazards, pipeline: none}\n    "Series::operator\[\]": {kernel: series, pipeline: none}|' > tiny.yaml
grep -q 'tiny.cpp, test/tiny-target/tiny.h\]' tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
"$I" --db t.sqlite --dump > dump.json
grep -q '"path": "test/tiny-target/tiny.h"' dump.json || fail "the header is not indexed: $(head -c 600 dump.json)"
# The first statement of the header that counts an access (operator[], non-const).
count=$(awk '/"id": / { id = $2 } /"text": "\+\+\*ops_;"/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
[ -n "$count" ] || fail "no ++*ops_ statement in the indexed header"
"$E" --config tiny.yaml --db t.sqlite --reference --case small > ref.json || fail "reference"
: > empty.patch
"$E" --config tiny.yaml --db t.sqlite --patch empty.patch --case small > empty.json || fail "empty patch"
grep -q '"outcome": "ok"' empty.json || fail "the unmodified target with its header indexed: $(cat empty.json)"
# Deleting the count in the header: prepare writes through the non-const operator[], so its
# count drops (solve reads through the const one, unchanged). Before the fix the unit was
# compiled against the original header and nothing changed.
printf 'delete %s\n' "$count" > header.patch
"$E" --config tiny.yaml --db t.sqlite --patch header.patch --case small > header.json || fail "header edit"
grep -q '"outcome": "ok"' header.json || fail "header edit: $(cat header.json)"
prepare=$(tr -d ' \n' < header.json | grep -oE '"gains":\[\{[^]]*' | grep -oE '"prepare":-?[0-9.]+' | head -1 | cut -d: -f2)
awk -v g="${prepare:-0}" 'BEGIN { exit !(g > 10) }' || fail "the header edit did not reach the build: prepare gain ${prepare:-none}: $(cat header.json)"
solve=$(tr -d ' \n' < header.json | grep -oE '"gains":\[\{[^]]*' | grep -oE '"solve":-?[0-9.]+' | head -1 | cut -d: -f2)
[ "$solve" = "0.0" ] || fail "the const accessor changed too: solve gain $solve"
# The diff names the header.
"$KFGI_BIN/kf-patch" --db t.sqlite diff header.patch > header.diff || fail "diff"
grep -q '^+++ b/test/tiny-target/tiny.h' header.diff || fail "diff: $(cat header.diff)"
echo "  header edit: prepare gain $prepare %, solve $solve %"
# Headers alone give nothing to compile: a clear error naming the config.
sed 's|files: \[test/tiny-target/tiny.cpp, test/tiny-target/tiny.h\]|files: [test/tiny-target/tiny.h]|' tiny.yaml > headers.yaml
grep -q 'files: \[test/tiny-target/tiny.h\]' headers.yaml || fail "config rewrite (headers only)"
# (Its index.functions names functions of tiny.cpp, which it no longer indexes: refused.)
expect_fail 1 "index.functions names hazards, prepare, solve, which no indexed file defines" -- "$I" --config headers.yaml --db h.sqlite
sed -i -e '/^    \(prepare\|solve\|hazards\): /d' headers.yaml
"$I" --config headers.yaml --db h.sqlite 2> hindex.err || fail "kf-index of a header alone: $(cat hindex.err)"
expect_fail 1 "headers.yaml: index.files holds headers only; nothing to compile" -- \
  "$E" --config headers.yaml --db h.sqlite --reference --case small
echo ok
