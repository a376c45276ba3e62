# kf-index: golden dump of a small file, the kernels file, stable ids, stats, errors.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"
cp "$KFGI_SRC/test/data/index/sample.cpp" .
"$I" sample.cpp --db g.sqlite -- -std=c++20 2>err.txt || fail "index sample: $(cat err.txt)"
"$I" --db g.sqlite --dump > dump.json
if ! diff -u "$KFGI_SRC/test/data/index/sample.expected.json" dump.json > golden.diff; then
  cat golden.diff >&2
  fail "golden dump differs (if the change is intended: cp $KFGI_TMP/dump.json test/data/index/sample.expected.json)"
fi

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
# Re-indexing the unchanged file gives the same ids.
"$I" --db k.sqlite --dump | grep -o '"id": "s[0-9a-f]*"' > ids1.txt
(cd "$KFGI_SRC" && "$I" --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/k.sqlite" 2>/dev/null)
"$I" --db k.sqlite --dump | grep -o '"id": "s[0-9a-f]*"' > ids2.txt
cmp -s ids1.txt ids2.txt || fail "ids changed on re-index"
[ "$(sort ids1.txt | uniq -d | wc -l)" -eq 0 ] || fail "duplicate ids"
# An edit in one function leaves the ids of every other function alone.
mkdir moved && cp sample.cpp moved/ && sed -i 's/++global_counter;/++global_counter; ++global_counter;/' moved/sample.cpp
(cd moved && "$I" sample.cpp --db m.sqlite -- -std=c++20 2>/dev/null && "$I" --db m.sqlite --dump > dump.json)
for id in $(grep -o '"id": "s[0-9a-f]*"' dump.json | sed -n '4,$p' | cut -d'"' -f4); do
  grep -q "\"$id\"" moved/dump.json || fail "id $id of an unchanged function changed"
done

# Errors: named input, non-zero exit, the database untouched.
cp g.sqlite before.sqlite
expect_fail 1 "nope.cpp: no such file or folder" -- "$I" nope.cpp --db g.sqlite
cmp -s g.sqlite before.sqlite || fail "a failed run changed the database"
printf 'int f( { return 0; }\n' > broken.cpp
expect_fail 1 "broken.cpp: does not compile; not indexed" -- "$I" broken.cpp --db g.sqlite -- -std=c++20
cmp -s g.sqlite before.sqlite || fail "a failed run changed the database"
printf 'CREATE TABLE other(x);' | sqlite3 other.sqlite 2>/dev/null || python3 -c "import sqlite3; sqlite3.connect('other.sqlite').execute('CREATE TABLE other(x)')"
cp other.sqlite other-before.sqlite
expect_fail 1 "other.sqlite: not a kfgi mutation database" -- "$I" sample.cpp --db other.sqlite -- -std=c++20
cmp -s other.sqlite other-before.sqlite || fail "touched a foreign database"
expect_fail 1 "empty.sqlite: no such mutation database" -- "$I" --db empty.sqlite --stats
[ ! -e empty.sqlite ] || fail "--stats created a database"
printf 'target: x\nindx: {}\n' > bad.yaml
expect_fail 1 "bad.yaml: unknown key 'indx'" -- "$I" --config bad.yaml
expect_fail 2 "kf-index: .*--bogus" -- "$I" --bogus
echo ok
