# The golden corpus over the real kernels (scripts/golden.sh, test/golden/kernels): kf-index's
# dump of kernels.cpp and the diff of each stored patch are as stored; a changed one is reported.
source "$(dirname "$0")/lib.sh"
G="$KFGI_SRC/scripts/golden.sh"
bash "$G" "$KFGI_BIN/.." --check > ok.txt || fail "golden corpus differs: see above"
grep -q "the index and 40 patch diffs are as stored" ok.txt || fail "check said: $(cat ok.txt)"
# A corpus with one diff changed and one patch that no longer applies fails, naming both.
cp -r "$KFGI_SRC/test/golden/kernels" changed
sed -i '0,/^-/s/^-/-X/' changed/03.diff
sed -i '1s/^\([a-z]*\) [a-z0-9]*/\1 s000000000000/' changed/07.patch
set +e
KFGI_GOLDEN="$PWD/changed" bash "$G" "$KFGI_BIN/.." --check > out.txt 2> err.txt
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "a changed corpus gave exit $rc"
grep -q "03.patch gives another diff" err.txt || fail "changed diff not named: $(cat err.txt)"
grep -q "07.patch no longer applies" err.txt || fail "broken patch not named: $(cat err.txt)"
