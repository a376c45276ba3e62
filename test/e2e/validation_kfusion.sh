# kfusion's validation cases (configs/kfusion.yaml, shrunk): the staged search's committed
# four-edit patch, +30.7 % on the benchmark's setting, is refused by the validation rule where
# rendering is asked for every frame (-z 1): its gate edit then never raycasts, and no frame is
# tracked. On the other validation cases (-r 1, -c 1, faster motion) it stays valid.
source "$(dirname "$0")/lib.sh"
B="$KFGI_BIN"
shrunk_kfusion_config > kfusion.yaml
grep -q "name: lr-kt1-z1, role: validation" kfusion.yaml || fail "no -z 1 validation case: $(grep role: kfusion.yaml)"
"$B/kf-index" --config kfusion.yaml --db k.sqlite 2>/dev/null
patch="$KFGI_SRC/results/staged-kfusion-2026-12-16/sweep-conditions/002.min.patch"
expect_fail 1 "002.min.patch: not valid on validation case lr-kt1-z1 \(-c 1 -v 64 -z 1 --timer cpu\): not_valid: tracked/frames is 0, at least 0.6 required" -- \
  "$B/kf-patch" --config kfusion.yaml --db k.sqlite validate "$patch"
for c in lr-kt1-r1 lr-kt3-c1 lr-kt3-step2; do
  grep -qE "^$c +ok, accuracy [+-][0-9.]+ %" out.txt || fail "$c: $(cat out.txt)"
done
grep -q "3 of 4 case(s) valid" out.txt || fail "validate: $(cat out.txt)"
# The faster-motion case is every second frame of lr-kt3: half its time steps, the same poses.
[ "$(sed -n 5p data/lr-kt3-60-step2/groundtruth.txt | cut -d' ' -f2-)" = "$(sed -n 6p data/lr-kt3-60/groundtruth.txt | cut -d' ' -f2-)" ] ||
  fail "step 2's second frame is not the sequence's third: $(sed -n 5p data/lr-kt3-60-step2/groundtruth.txt)"
echo ok
