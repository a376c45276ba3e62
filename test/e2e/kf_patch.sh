# kf-patch: golden diffs of hand-written patches, apply/diff agreement, check, stale patches, errors.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; P="$KFGI_BIN/kf-patch"
cp "$KFGI_SRC/test/data/index/sample.cpp" .
"$I" sample.cpp --db s.sqlite -- -std=c++20 2>/dev/null
for patch in "$KFGI_SRC"/test/data/patch/*.patch; do
  name=$(basename "$patch" .patch)
  "$P" --db s.sqlite check "$patch" >/dev/null || fail "check $name"
  "$P" --db s.sqlite diff "$patch" > "$name.diff"
  diff -u "$KFGI_SRC/test/data/patch/$name.diff" "$name.diff" >&2 || fail "golden diff of $name differs"
  # The diff, applied by git and by patch, gives what apply --out writes.
  "$P" --db s.sqlite apply "$patch" --out "out-$name" 2>/dev/null
  mkdir "git-$name" "gnu-$name" && cp sample.cpp "git-$name/" && cp sample.cpp "gnu-$name/"
  (cd "git-$name" && git apply "../$name.diff") || fail "git apply $name"
  (cd "gnu-$name" && patch -s -p1 < "../$name.diff") || fail "patch -p1 $name"
  cmp "git-$name/sample.cpp" "out-$name/sample.cpp" || fail "git apply differs from apply --out ($name)"
  cmp "gnu-$name/sample.cpp" "out-$name/sample.cpp" || fail "patch -p1 differs from apply --out ($name)"
  "$P" --db s.sqlite show "$patch" | grep -qE "^1\. " || fail "show $name"
done
"$P" --db s.sqlite show "$KFGI_SRC/test/data/patch/delete-guard.patch" | grep -q "if (values\[i\] < 0) continue;" || fail "show text"

# apply refuses a non-empty folder unless --force; the folder is left as it was.
mkdir busy && echo keep > busy/mine.txt
expect_fail 1 "busy: folder exists and is not empty" -- "$P" --db s.sqlite apply "$KFGI_SRC/test/data/patch/delete-guard.patch" --out busy
[ "$(ls busy)" = mine.txt ] || fail "refused apply wrote into busy/"
"$P" --db s.sqlite apply "$KFGI_SRC/test/data/patch/delete-guard.patch" --out busy --force 2>/dev/null
[ -f busy/sample.cpp ] || fail "--force"

# Random patches: seeded, valid, and the same twice.
"$P" --db s.sqlite random --edits 5 --seed 9 > r1.patch
"$P" --db s.sqlite random --edits 5 --seed 9 > r2.patch
"$P" random --edits 5 --seed 9 --db s.sqlite > r3.patch  # options where users put them
cmp -s r1.patch r2.patch && cmp -s r1.patch r3.patch || fail "random is not deterministic"
[ "$(grep -c . r1.patch)" -eq 5 ] || fail "random --edits 5"
"$P" --db s.sqlite check r1.patch >/dev/null || fail "a random patch does not check"

# Malformed text and bad edits: the line is named, the exit is non-zero.
printf 'delete s060450789f52x\n' > bad1.patch
expect_fail 1 "bad1.patch:1: 's060450789f52x' is not a statement id" -- "$P" --db s.sqlite check bad1.patch
printf '# ok\ndelete sb04a4790676d\nswap sb04a4790676d\n' > bad2.patch
expect_fail 1 "bad2.patch:3: unknown edit 'swap'" -- "$P" --db s.sqlite diff bad2.patch
printf 'replace sb04a4790676d\n' > bad3.patch
expect_fail 1 "bad3.patch:1: expected 'replace ID with ID'" -- "$P" --db s.sqlite show bad3.patch
printf 'replace s5ce65be79592 with sfd8b9cc992ee\n' > bad4.patch
expect_fail 1 "bad4.patch:1: replace: wrong slot kind: stmt" -- "$P" --db s.sqlite check bad4.patch
printf 'delete s060450789f52\n' > bad5.patch
expect_fail 1 "bad5.patch:1: delete: 's' is used later" -- "$P" --db s.sqlite check bad5.patch

# A patch made against an older version of a changed file is stale, not applied elsewhere.
sed -i 's/    --k;/    k -= 1;/' sample.cpp
"$I" sample.cpp --db s.sqlite -- -std=c++20 2>/dev/null
expect_fail 1 "insert-and-move.patch:2: insert: s059e6fb59f68 is stale: it is in an older version of sample.cpp" -- "$P" --db s.sqlite diff "$KFGI_SRC/test/data/patch/insert-and-move.patch"
expect_fail 1 "s0123456789ab" -- "$P" --db s.sqlite check <(printf 'delete s0123456789ab\n')
grep -q "unknown statement" err.txt || fail "unknown id not called unknown"
expect_fail 2 "kf-patch: " -- "$P" --db s.sqlite frobnicate
echo ok
