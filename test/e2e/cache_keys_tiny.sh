# Results and reference runs are keyed by everything that decides them: a changed case input,
# case args, compile flags or prebuilt library means a fresh evaluation and a fresh reference;
# the same settings (the same bytes, whatever their file times) mean a cache hit.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
cp "$KFGI_SRC/test/tiny-target/input.txt" in.txt
tiny_config | sed -e "s|input: \"{root}/test/tiny-target/input.txt\"}|input: \"$KFGI_TMP/in.txt\"}|" > tiny.yaml
grep -q "input: \"$KFGI_TMP/in.txt\"" tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$I" --db t.sqlite --dump > dump.json
id=$(awk '/"id": / { id = $2 } /"text": "static_cast<void>\(check\);"/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
[ -n "$id" ] || fail "no statement to delete"
printf 'delete %s\n' "$id" > p.patch
evaluate() {  # evaluate CONFIG OUT: kf-eval on case small
  "$E" --config "$1" --db t.sqlite --patch p.patch --case small > "$2" 2> eval.err || fail "kf-eval $1: $(cat eval.err)"
}
cached() { grep -qE '^    "cached": true,$' "$1"; }
refs() { sqlite3 t.sqlite "SELECT count(*) FROM reference_runs"; }
evaluate tiny.yaml first.json
cached first.json && fail "the first evaluation claims a cache hit"
evaluate tiny.yaml again.json
cached again.json || fail "the same settings missed the cache: $(cat again.json)"
# The case's input changes (one value): a fresh evaluation against a fresh reference.
before=$(refs)
sed -i '1s/.*/9.999999/' in.txt
evaluate tiny.yaml changed.json
cached changed.json && fail "a changed input hit the cache"
[ "$(refs)" -gt "$before" ] || fail "a changed input reused the old reference"
# Back to the same bytes (a new file time): the first result again.
cp "$KFGI_SRC/test/tiny-target/input.txt" in.txt
touch -d '2001-01-01' in.txt
evaluate tiny.yaml restored.json
cached restored.json || fail "the same input bytes missed the cache"
# Another compile flag, other case args, another prebuilt library: each a fresh evaluation.
sed 's|-Werror=return-type,|-Werror=return-type, -DKFGI_CACHE_TEST=1,|' tiny.yaml > flags.yaml
sed "s|input: \"$KFGI_TMP/in.txt\"}|input: \"$KFGI_TMP/in.txt\", args: [--outside, $KFGI_TMP/o.txt]}|" tiny.yaml > args.yaml
cp "$KFGI_BIN/../lib/libkfgi_tiny_main.a" libmain.a
sed "s|{build}/lib/libkfgi_tiny_main.a|$KFGI_TMP/libmain.a|g" tiny.yaml > lib.yaml
for c in flags args lib; do
  grep -q "KFGI_CACHE_TEST\|o.txt\|$KFGI_TMP/libmain.a" $c.yaml || fail "$c rewrite"
done
evaluate flags.yaml flags.json
cached flags.json && fail "other compile flags hit the cache"
evaluate args.yaml args.json
cached args.json && fail "other case args hit the cache"
evaluate lib.yaml lib.json
cached lib.json && fail "a prebuilt library at another path hit the cache"  # (the path is in the link line)
evaluate lib.yaml lib2.json
cached lib2.json || fail "the same library missed the cache"
printf '\n' >> libmain.a  # (still a valid archive: ar ignores trailing padding)
evaluate lib.yaml lib3.json
cached lib3.json && fail "a changed prebuilt library hit the cache"
echo ok
