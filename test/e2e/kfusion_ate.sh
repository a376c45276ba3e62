# kfusion-ate on TUM-format files: comments, unsorted lines, missing stamps, bad input.
source "$(dirname "$0")/lib.sh"
cat > gt.txt <<'T'
# ground truth
1.0 0 0 0 0 0 0 1
3.0 2 0 0 0 0 0 1
2.0 1 0 0 0 0 0 1
4.0 3 0 0 0 0 0 1
T
# The estimate: shifted by (0, 0, 0.1) in space and 5 ms in time, one stamp missing, commas.
cat > est.txt <<'T'
1.005,0,0,0.1,0,0,0,1
2.005 1 0 0.1 0 0 0 1
# 3.0 is missing
4.005	3	0	0.1	0	0	0	1
T
"$KFGI_BIN/kfusion-ate" gt.txt est.txt > out.txt
grep -q "compared_pose_pairs 3 pairs" out.txt || fail "pairs: $(cat out.txt)"
"$KFGI_BIN/kf-ate" gt.txt est.txt | cmp -s - out.txt || fail "the kf-ate alias (its name until 2026-12-18) differs"
# A pure translation is removed by the alignment.
grep -q "absolute_translational_error.rmse 0.000000 m" out.txt || fail "rmse: $(cat out.txt)"
"$KFGI_BIN/kfusion-ate" --json gt.txt est.txt | grep -q '"compared_pose_pairs": 3' || fail json
# A time window smaller than the offset pairs nothing.
expect_fail 1 "fewer than 2 timestamp matches" -- "$KFGI_BIN/kfusion-ate" --max-diff 0.001 gt.txt est.txt
expect_fail 1 "nope.txt: cannot open" -- "$KFGI_BIN/kfusion-ate" gt.txt nope.txt
printf '1.0 0 0 zero\n' > bad.txt
expect_fail 1 "bad.txt:1: not a number: 'zero'" -- "$KFGI_BIN/kfusion-ate" gt.txt bad.txt
expect_fail 2 "kfusion-ate: .*--frobnicate" -- "$KFGI_BIN/kfusion-ate" --frobnicate gt.txt est.txt
"$KFGI_BIN/kfusion-ate" --help | grep -q "evaluate_ate.py" || fail help
echo ok
