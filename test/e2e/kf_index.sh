# kf-index: golden dumps, the kernels file, stable ids, stats, errors, kept versions.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"
# Golden dumps: each test/data/index/NAME.cpp against NAME.expected.json (review by eye).
for src in "$KFGI_SRC"/test/data/index/*.cpp; do
  name=$(basename "$src" .cpp)
  mkdir -p "golden-$name" && cp "$src" "$KFGI_SRC"/test/data/index/*.h "golden-$name/"
  (cd "golden-$name" && "$I" "$name.cpp" --db g.sqlite -- -std=c++20 2>err.txt && "$I" --db g.sqlite --dump > dump.json) \
    || fail "index $name: $(cat golden-$name/err.txt)"
  if ! diff -u "$KFGI_SRC/test/data/index/$name.expected.json" "golden-$name/dump.json" > "golden-$name.diff"; then
    cat "golden-$name.diff" >&2
    fail "golden dump of $name differs (if intended: cp $KFGI_TMP/golden-$name/dump.json test/data/index/$name.expected.json)"
  fi
done
"$I" --db golden-constructs/g.sqlite --stats > skipped.txt
# (A template's body is indexed: its statements are in the golden dump.)
for reason in "inactive preprocessor branch +1" \
              "function in a header \(only the given files are indexed\) +1"; do
  grep -qE "$reason" skipped.txt || fail "skipped /$reason/ not counted: $(cat skipped.txt)"
done
"$I" --db golden-sample/g.sqlite --stats | grep -qE "lambda body +1" || fail "skipped lambda not counted"
cp "$KFGI_SRC/test/data/index/sample.cpp" .
"$I" sample.cpp --db g.sqlite -- -std=c++20 2>/dev/null

# The real input: the target's kernels, flags from the build's compile database.
cd "$KFGI_SRC"
"$I" --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/k.sqlite" --stats > "$KFGI_TMP/stats.txt" 2>"$KFGI_TMP/err.txt" \
  || fail "index kernels: $(cat "$KFGI_TMP/err.txt")"
cd "$KFGI_TMP"
grep -qE "^statements: [0-9]{3,} in [0-9]+ functions of 1 files" stats.txt || fail "stats: $(head -1 stats.txt)"
for k in mm2meters bilateralFilter halfSampleRobustImage depth2vertex vertex2normal track reduce updatePose \
         checkPose integrate raycast renderDepth renderTrack renderVolume; do
  grep -qE "^  $k +[0-9]+" stats.txt || fail "no statements for kernel $k"
done
for p in preprocessing tracking integration raycasting rendering; do grep -qE "^  $p +[0-9]+" stats.txt || fail "pipeline $p"; done
# The whole target's sources, one file at a time or two at once: the same index, byte for byte.
cd "$KFGI_SRC"
for j in 1 2; do
  "$I" target-kfusion/src --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/all-$j.sqlite" -j "$j" --dump \
    > "$KFGI_TMP/all-$j.json" 2>"$KFGI_TMP/err.txt" || fail "index target-kfusion/src -j $j: $(cat "$KFGI_TMP/err.txt")"
done
cd "$KFGI_TMP"
cmp -s all-1.json all-2.json || fail "kf-index -j 1 and -j 2 give different indexes"
for f in kernels pipeline solve kfusion_bench_main; do
  grep -q "\"path\": \"target-kfusion/src/$f.cpp\"" all-2.json || fail "target-kfusion/src/$f.cpp not indexed"
done
# Re-indexing the unchanged file gives the same ids.
"$I" --db k.sqlite --dump | grep -o '"id": "s[0-9a-f]*"' > ids1.txt
(cd "$KFGI_SRC" && "$I" --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/k.sqlite" 2>/dev/null)
"$I" --db k.sqlite --dump | grep -o '"id": "s[0-9a-f]*"' > ids2.txt
cmp -s ids1.txt ids2.txt || fail "ids changed on re-index"
[ "$(sort ids1.txt | uniq -d | wc -l)" -eq 0 ] || fail "duplicate ids"
# An edit in one function leaves the ids of every other function alone.
"$I" --db g.sqlite --dump > dump.json
mkdir moved && cp sample.cpp moved/ && sed -i 's/++global_counter;/++global_counter; ++global_counter;/' moved/sample.cpp
(cd moved && "$I" sample.cpp --db m.sqlite -- -std=c++20 2>/dev/null && "$I" --db m.sqlite --dump > dump.json)
for id in $(grep -o '"id": "s[0-9a-f]*"' dump.json | sed -n '3,$p' | cut -d'"' -f4); do
  grep -q "\"$id\"" moved/dump.json || fail "id $id of an unchanged function changed"
done
# Every version of a file ever indexed is kept, so a patch against an old one is recognisable.
cp moved/m.sqlite versions.sqlite
"$I" sample.cpp --db versions.sqlite -- -std=c++20 2>/dev/null
[ "$(sqlite3 versions.sqlite "SELECT count(*) FROM file_versions WHERE path = 'sample.cpp'")" -eq 2 ] || fail "old version not kept"

# Errors: named input, non-zero exit, the database untouched.
cp g.sqlite before.sqlite
expect_fail 2 "--jobs" -- "$I" sample.cpp --db g.sqlite -j 0
expect_fail 1 "nope.cpp: no such file or folder" -- "$I" nope.cpp --db g.sqlite
cmp -s g.sqlite before.sqlite || fail "a failed run changed the database"
printf 'int f( { return 0; }\n' > broken.cpp
expect_fail 1 "broken.cpp: does not compile" -- "$I" broken.cpp sample.cpp --db g.sqlite -- -std=c++20
grep -q "broken.cpp:1:.*error:" err.txt || fail "Clang's diagnostics not shown: $(cat err.txt)"
cmp -s g.sqlite before.sqlite || fail "a failed run changed the database"
"$I" broken.cpp sample.cpp --keep-going --db kg.sqlite -- -std=c++20 2>/dev/null || fail "--keep-going"
"$I" --db kg.sqlite --stats | grep -q "does not compile; not indexed" || fail "--keep-going did not record the skip"
sqlite3 other.sqlite 'CREATE TABLE other(x);'
cp other.sqlite other-before.sqlite
expect_fail 1 "other.sqlite: not a kfgi mutation database" -- "$I" sample.cpp --db other.sqlite -- -std=c++20
cmp -s other.sqlite other-before.sqlite || fail "touched a foreign database"
expect_fail 1 "empty.sqlite: no such mutation database" -- "$I" --db empty.sqlite --stats
[ ! -e empty.sqlite ] || fail "--stats created a database"
printf 'target: x\nindx: {}\n' > bad.yaml
expect_fail 1 "bad.yaml: unknown key 'indx'" -- "$I" --config bad.yaml
expect_fail 2 "kf-index: .*--bogus" -- "$I" --bogus
echo ok
