# kf-stats, lib/stats for the bench/ scripts (ate-noise.py, cost-rank.py): the median, bootstrap
# interval and Wilcoxon p of paired gains, Spearman's rho of pairs, as kf-patch confirm and
# kf-compare compute them, Wilson's interval of a proportion (bench/fdr.py's rates) and confirm's
# verdict on a time gain's interval (fdr.py's floors); input that is not the numbers asked for is refused naming the line.
source "$(dirname "$0")/lib.sh"
K="$KFGI_BIN/kf-stats"
out=$(printf '1\n2\n\n3\n4\n5\n' | "$K" paired)
python3 - "$out" <<'PY' || fail "paired: $out"
import json, sys
j = json.loads(sys.argv[1])
# 5 positive differences: exact two-sided p = 2 / 2^5; the interval holds the median.
assert j["n"] == 5 and j["median"] == 3 and abs(j["wilcoxon_p"] - 0.0625) < 1e-12, j
assert j["lo"] <= 3 <= j["hi"] and j["level"] == 0.95, j
PY
out=$(printf '1 10\n2 30\n3 20\n4 40\n' | "$K" spearman)
# ranks (1 2 3 4) against (1 3 2 4): 1 - 6 * 2 / (4 * 15) = 0.8
python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert j['n'] == 4 and abs(j['rho'] - 0.8) < 1e-12, j" "$out" || fail "spearman: $out"
out=$("$K" proportion 0 40)
# 0 of 40 false discoveries: at most 8.76 % at 95 %
python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert j['rate'] == 0 and j['lo'] == 0 and abs(j['hi'] - 0.08762) < 1e-4, j" "$out" || fail "proportion: $out"
# confirm's verdict at the default floor (+0.5 %): an empty patch's [+0.32, +1.29] is no
# difference, above the floor is faster, on it is not, below its negative is slower.
out=$(printf '0.32 1.29\n0.51 2\n0.5 3\n-4 -0.6\n' | "$K" verdict)
python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert j == {'min_gain': 0.5, 'verdicts': ['no difference', 'faster', 'no difference', 'slower']}, j" "$out" || fail "verdict: $out"
out=$(printf '0.32 1.29\n' | "$K" verdict --min-gain 0)
python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert j['verdicts'] == ['faster'], j" "$out" || fail "verdict --min-gain 0: $out"
expect_fail 1 "kf-stats: stdin: interval 1: lo 2.000000 above hi 1.000000" -- bash -c "printf '2 1\n' | '$K' verdict"
expect_fail 1 "kf-stats: proportion: 5 successes of 4 trials: more successes than trials" -- "$K" proportion 5 4
expect_fail 2 "kf-stats: N: Value 0 not in range 1" -- "$K" proportion 0 0
expect_fail 1 "kf-stats: stdin:2: 'x' is not a finite number" -- bash -c "printf '1\nx\n' | '$K' paired"
expect_fail 1 "kf-stats: stdin:1: 1 number\(s\), expected 2" -- bash -c "printf '1\n' | '$K' spearman"
expect_fail 1 "kf-stats: stdin: no numbers" -- bash -c "printf '\n' | '$K' paired"
expect_fail 2 "A subcommand is required" -- "$K"
echo ok
