# A cache that can only be right: a source edited after kf-index is refused by every tool that
# builds or writes a variant; a header the unit includes but nobody indexed keys the cache; a
# re-index of changed sources measures the reference afresh; an unindexed header that includes
# an indexed one sees the variant's copy; a link failure names its cause. The target is a copy
# of the tiny target in this test's folder, so that its files can be edited.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"; P="$KFGI_BIN/kf-patch"
mkdir -p proj/test && cp -r "$KFGI_SRC/test/tiny-target" proj/test/
T=proj/test/tiny-target
tiny_config | sed -e "1,3s|^root: .*|root: $KFGI_TMP/proj|" > tiny.yaml
grep -q "^root: $KFGI_TMP/proj" tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
id_of() { sqlite3 t.sqlite "SELECT id FROM statements WHERE text = '$1' LIMIT 1"; }
printf 'delete %s\n' "$(id_of 'static_cast<void>(check);')" > p.patch
grep -qE '^delete s[0-9a-f]+$' p.patch || fail "no statement to delete: $(cat p.patch)"
cached() { grep -qE '^    "cached": true,$' "$1"; }
refs() { sqlite3 t.sqlite "SELECT count(*) FROM reference_runs"; }
evaluate() {  # evaluate OUT [CONFIG]
  "$E" --config "${2:-tiny.yaml}" --db t.sqlite --patch p.patch --case small > "$1" 2> eval.err \
    || fail "kf-eval: $(cat eval.err)"
}
evaluate first.json
evaluate again.json
cached again.json || fail "the same code missed the cache"

# 1. The indexed file edited by hand, not re-indexed: every tool that builds refuses, naming the
# file and the fix; nothing is answered from the cache.
cp $T/tiny.cpp tiny.cpp.orig
printf '// edited by hand\n' >> $T/tiny.cpp
for cmd in "--patch p.patch" "--reference"; do
  expect_fail 1 "test/tiny-target/tiny.cpp: differs on disk from its indexed copy in t.sqlite.*kf-index --config" -- \
    "$E" --config tiny.yaml --db t.sqlite $cmd --case small
done
expect_fail 1 "tiny.cpp: differs on disk" -- "$P" --config tiny.yaml --db t.sqlite apply p.patch --out variant
[ ! -e variant ] || fail "kf-patch apply wrote a variant from the stale copy"
expect_fail 1 "tiny.cpp: differs on disk" -- "$P" --config tiny.yaml --db t.sqlite confirm p.patch --pairs 2 --case small

# 2. A re-index of the edited source: a fresh reference, not the old one's gains.
before=$(refs)
"$I" --config tiny.yaml --db t.sqlite 2> index.err || fail "re-index: $(cat index.err)"
printf 'delete %s\n' "$(id_of 'static_cast<void>(check);')" > p.patch
evaluate reindexed.json
[ "$(refs)" -gt "$before" ] || fail "after a re-index the gains were taken against the old reference"

# 3. The header the unit includes is not indexed: its bytes key the cache all the same.
evaluate cached.json
cached cached.json || fail "unchanged sources missed the cache"
printf '// a comment\n' >> $T/tiny.h
evaluate header.json
cached header.json && fail "an edited included header was answered from the cache"
printf '#error the included header is broken\n' >> $T/tiny.h
expect_fail 1 "tiny.cpp does not compile as it is.*the included header is broken" -- \
  "$E" --config tiny.yaml --db t.sqlite --patch p.patch --case small
cp "$KFGI_SRC/test/tiny-target/tiny.h" $T/tiny.h

# 4. An unindexed header that includes an indexed one: the unit sees the variant's copy through
# it (before: both copies, "redefinition of class Series").
cp -r proj wrap && W=wrap/test/tiny-target
printf '#pragma once\n#include "tiny.h"\n' > $W/wrapper.h
sed -i 's|^#include "tiny.h"$|#include "wrapper.h"\n#include "tiny.h"|' $W/tiny.cpp
grep -q '#include "wrapper.h"' $W/tiny.cpp || fail "source rewrite"
sed -e "s|$KFGI_TMP/proj|$KFGI_TMP/wrap|" \
    -e 's|files: \[test/tiny-target/tiny.cpp\]|files: [test/tiny-target/tiny.cpp, test/tiny-target/tiny.h]|' \
    -e 's|^    hazards: {kernel: hazards, pipeline: none}|    hazards: {kernel: hazards, pipeline: none}\n    "Series::operator\[\]": {kernel: series, pipeline: none}|' \
    tiny.yaml > wrap.yaml
grep -q "tiny.cpp, test/tiny-target/tiny.h\]" wrap.yaml || fail "config rewrite (wrap)"
"$I" --config wrap.yaml --db w.sqlite 2> windex.err || fail "kf-index (wrap): $(cat windex.err)"
"$E" --config wrap.yaml --db w.sqlite --reference --case small > wref.json 2> wref.err \
  || fail "an unindexed header including an indexed one: $(cat wref.err)"
count=$(sqlite3 w.sqlite "SELECT id FROM statements WHERE text = '++*ops_;' LIMIT 1")
printf 'delete %s\n' "$count" > w.patch
"$E" --config wrap.yaml --db w.sqlite --patch w.patch --case small > w.json 2> w.err || fail "header edit through the wrapper: $(cat w.err)"
grep -q '^    "outcome": "ok"' w.json || fail "header edit through the wrapper: $(cat w.json)"
prepare=$(tr -d ' \n' < w.json | grep -oE '"gains":\[\{[^]]*' | grep -oE '"prepare":-?[0-9.]+' | head -1 | cut -d: -f2)
awk -v g="${prepare:-0}" 'BEGIN { exit !(g > 10) }' || fail "the header edit did not reach the unit: prepare gain ${prepare:-none}"

# 5. A link that fails names the undefined symbol, not collect2's summary.
sed 's|"{build}/lib/libkfgi_tiny_main.a", ||' tiny.yaml > nolib.yaml
expect_fail 1 "does not build: link: .*undefined reference to .main" -- \
  "$E" --config nolib.yaml --db t.sqlite --reference --case small
echo ok
