# A resumed run goes on as it began: with the target config it started with (an edited one is
# refused unless --accept-config-change; a deleted one is read from the run folder's copy), and a
# run folder whose files were cut short is repaired.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
# killed_run DIR SEED: a run killed once its first generation is stored.
killed_run() {
  "$S" --novelty --config search.yaml --db t.sqlite --run "$1" --seed "$2" --generations 8 2>/dev/null &
  local pid=$!
  for _ in $(seq 600); do grep -q '^generation 1/' "$1/log.txt" 2>/dev/null && break; sleep 0.05; done
  kill -9 $pid; wait $pid 2>/dev/null || true
  grep -q '^generation 1/' "$1/log.txt" || fail "$1: no first generation"
  ! grep -q '^generation 8/' "$1/log.txt" || fail "$1: finished before it was killed"
}
killed_run a 11
cp tiny.yaml tiny.orig
sed -i 's|-Werror=return-type,|-Werror=return-type, -DRESUME_TEST=1,|' tiny.yaml
grep -q RESUME_TEST tiny.yaml || fail "config rewrite"
expect_fail 1 "tiny.yaml: the target config changed since the run started .*a/target.yaml.*--accept-config-change" -- "$S" --resume a
: > a/settings.json  # (as a run whose creation was cut short leaves it)
"$S" --resume a --accept-config-change 2> accept.err || fail "--accept-config-change: $(cat accept.err)"
grep -q '^resume: the target config .*tiny.yaml changed since the run started; going on with it' a/log.txt \
  || fail "the log does not say the config changed: $(cat a/log.txt)"
cmp -s a/target.yaml tiny.yaml || fail "the run's copy is not the config it went on with"
grep -q '"generations": 8' a/settings.json || fail "settings.json not repaired: $(cat a/settings.json)"
grep -q '^generation 8/8 ' a/log.txt || fail "the accepted resume did not finish: $(tail -2 a/log.txt)"
# The original deleted: the run goes on with its folder's copy.
cp tiny.orig tiny.yaml
killed_run b 12
mv tiny.yaml tiny.gone
"$S" --resume b 2> gone.err || fail "resume with the original deleted: $(cat gone.err)"
grep -q "tiny.yaml is gone: resuming with the run's copy" gone.err || fail "no note of the copy: $(cat gone.err)"
grep -q '^generation 8/8 ' b/log.txt || fail "the resume from the copy did not finish: $(tail -2 b/log.txt)"
# A refused resume changes nothing in the folder: another target's config, a file that is not
# YAML, a search config, each given as --target with --accept-config-change.
cp tiny.gone tiny.yaml
killed_run c 13
snapshot() { (cd c && find . -type f | LC_ALL=C sort | xargs sha256sum); }
snapshot > c.before
sed -e "s|^root: .*|root: $KFGI_SRC|" "$KFGI_SRC/test/plain-target/plain.yaml" > other.yaml
printf 'not: [yaml\n' > broken.yaml
for bad in other.yaml broken.yaml search.yaml; do
  "$S" --resume c --target "$bad" --accept-config-change > bad.out 2>&1 && fail "--target $bad: accepted"
  grep -q "^kf-search: " bad.out || fail "--target $bad: no message: $(cat bad.out)"
  snapshot > c.after
  cmp -s c.before c.after || fail "--target $bad ($(head -1 bad.out)) changed the folder: $(diff c.before c.after)"
  cmp -s c/target.yaml tiny.yaml || fail "--target $bad replaced target.yaml"
done
# (its bytes unchanged, it resumes as a and b do)
# --pairs 2 alone is not refused over a --first-pairs (default 3) nobody gave.
expect_fail 1 "nowhere: not a kf-search run folder" -- "$S" --confirm nowhere --pairs 2
expect_fail 2 "--first-pairs: must not exceed --pairs" -- "$S" --confirm nowhere --pairs 2 --first-pairs 3
echo ok
