# The counted cost sees memory and library calls (evaluation.memory, test/memory-target): of two
# variants of one program, one walks its array in column order instead of row order (the same
# instructions, more time: cache misses) and one removes libm's exp from a loop (one call
# instruction fewer, much less time). Instruction counts alone call the first "no change" and
# the second a loss; with the cache simulation the cost ranks both as CPU time does.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
command -v valgrind > /dev/null || fail "valgrind is not installed (scripts/install-deps.sh installs it)"
sed -e "s|^root: ../..|root: $KFGI_SRC|" -e "s|^evaluation: {|evaluation: {workdir: $KFGI_TMP/work, |" \
  "$KFGI_SRC/test/memory-target/memory.yaml" > memory.yaml
grep -q "memory: {simulate: every_run}" memory.yaml || fail "config: $(cat memory.yaml)"
sed 's|, memory: {simulate: every_run}||' memory.yaml > counts.yaml
sed -e 's|, cost: counts, memory: {simulate: every_run}|, cost: metrics|' \
    -e 's|reference_repeats: 1|reference_repeats: 5|' memory.yaml > cpu.yaml
grep -q "cost: metrics" cpu.yaml || fail "config rewrite: $(cat cpu.yaml)"
"$I" --config memory.yaml --db m.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
"$I" --db m.sqlite --dump > dump.json
echo "replace $(id_of 's += walk(a, n, n, 1);') with $(id_of 's += walk(a, n, 1, n);')" > columns.patch
echo "delete $(id_of 'x = std::exp(x);')" > no-exp.patch
grep -q "^replace s[0-9a-f]* with s[0-9a-f]*$" columns.patch && grep -q "^delete s[0-9a-f]*$" no-exp.patch \
  || fail "patches: $(cat columns.patch no-exp.patch)"
# gain CONFIG PATCH KEY: the patch's gain in KEY ("walk:", "smooth:", "total:", "cpu:").
gain() {
  "$E" --config "$1" --db m.sqlite --patch "$2" > "gain-$1-$2.json" 2> gain.err || fail "kf-eval $1 $2: $(cat gain.err)"
  awk -v k="\"${3%:}\":" '/"gains"/ { on = 1 } on && $1 == k { gsub(/,/, "", $2); print $2; exit }' "gain-$1-$2.json"
}
for cfg in memory counts cpu; do
  "$E" --config $cfg.yaml --db m.sqlite --reference > ref-$cfg.json 2> ref.err || fail "reference ($cfg): $(cat ref.err)"
done
# Time: column order is slower, the loop without exp faster (the CPU time of the whole run, the
# median of 7 interleaved A/B pairs: a single run's varies by 20 % with the page faults).
timed() {
  "$KFGI_BIN/kf-patch" --db m.sqlite --config cpu.yaml confirm "$1" --case whole --pairs 7 --json > "time-$1.json" 2> time.err \
    || fail "kf-patch confirm $1: $(cat time.err)"
  awk '/"measure": "total"/ { on = 1 } on && /"median"/ { gsub(/,/, "", $2); print $2; exit }' "time-$1.json"
}
t_col=$(timed columns.patch); t_exp=$(timed no-exp.patch)
awk -v c="$t_col" -v e="$t_exp" 'BEGIN { exit !(c < 0 && e > 10) }' || fail "CPU time: columns $t_col %, no exp $t_exp %"
# Counts alone: the same instructions (no change), and removing the call counted as a loss.
c_col=$(gain counts.yaml columns.patch walk:); c_exp=$(gain counts.yaml no-exp.patch smooth:)
awk -v c="$c_col" -v e="$c_exp" 'BEGIN { exit !(c > -1 && c < 1 && e < 5) }' \
  || fail "counts alone: walk $c_col %, smooth $c_exp % (expected blind to both)"
# With the cache simulation: the misses and exp's own instructions counted, ranked as time does.
m_col=$(gain memory.yaml columns.patch walk:); m_exp=$(gain memory.yaml no-exp.patch smooth:)
awk -v c="$m_col" -v e="$m_exp" 'BEGIN { exit !(c < -20 && e > 40) }' \
  || fail "with memory: walk $m_col %, smooth $m_exp % (expected below -20 and above +40)"
mt_col=$(gain memory.yaml columns.patch total:); mt_exp=$(gain memory.yaml no-exp.patch total:)
awk -v c="$mt_col" -v e="$mt_exp" 'BEGIN { exit !(c < 0 && e > 0) }' || fail "with memory, totals: $mt_col, $mt_exp"
# The same variant gets the same simulated cost again (deterministic: a fresh database).
"$I" --config memory.yaml --db again.sqlite 2> /dev/null
"$E" --config memory.yaml --db again.sqlite --reference > /dev/null
"$E" --config memory.yaml --db again.sqlite --patch columns.patch > again.json
[ "$(awk -v k='"walk":' '/"gains"/ { on = 1 } on && $1 == k { print $2; exit }' again.json)" = \
  "$(awk -v k='"walk":' '/"gains"/ { on = 1 } on && $1 == k { print $2; exit }' gain-memory.yaml-columns.patch.json)" ] \
  || fail "simulated cost not repeatable: $(grep -A3 gains again.json)"
# Calibrated on the reference (simulate: reference): the variants run natively, each line's extra
# cost its count times the original line's rate. It sees the library call go (the line and its
# extra are gone), not the access order (the same line, the reference's misses per execution).
sed 's|memory: {simulate: every_run}|memory: {simulate: reference}|' memory.yaml > calibrated.yaml
"$E" --config calibrated.yaml --db m.sqlite --reference > ref-cal.json 2> ref.err || fail "calibrated reference: $(cat ref.err)"
[ "$(sqlite3 m.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'whole+counts#%#memory'")" = 1 ] \
  || fail "no calibration stored: $(sqlite3 m.sqlite 'SELECT case_name FROM reference_runs')"
k_col=$(gain calibrated.yaml columns.patch walk:); k_exp=$(gain calibrated.yaml no-exp.patch smooth:)
awk -v c="$k_col" -v e="$k_exp" -v m="$m_exp" 'BEGIN { d = e - m; exit !(c > -1 && c < 1 && e > 40 && d < 5 && d > -5) }' \
  || fail "calibrated: walk $k_col % (expected 0), smooth $k_exp % (expected within 5 of every run's $m_exp)"
# A reference re-measured later reuses the stored calibration (one row, not two).
"$E" --config calibrated.yaml --db m.sqlite --reference > /dev/null
[ "$(sqlite3 m.sqlite "SELECT count(*) FROM reference_runs WHERE case_name LIKE 'whole+counts#%#memory'")" = 1 ] \
  || fail "calibrated twice"
# Bad settings name the key.
sed 's|, cost: counts, memory:|, cost: metrics, memory:|' memory.yaml > bad1.yaml
expect_fail 1 "bad1.yaml: 'evaluation.memory' adds to counted instructions; it needs 'cost: counts'" -- "$E" --config bad1.yaml --db m.sqlite --reference
sed 's|simulate: every_run|simulate: always|' memory.yaml > bad2.yaml
expect_fail 1 "bad2.yaml: 'evaluation.memory.simulate' is 'always'; it must be every_run, reference or none" -- "$E" --config bad2.yaml --db m.sqlite --reference
sed 's|simulate: every_run}|simulate: every_run, miss_weights: {d1: -1}}|' memory.yaml > bad3.yaml
expect_fail 1 "bad3.yaml: 'evaluation.memory.miss_weights.d1' is -1; it must be a number of instructions, 0 or more" -- "$E" --config bad3.yaml --db m.sqlite --reference
sed 's|simulate: every_run}|simulate: every_run, valgrind: [no-such-valgrind]}|' memory.yaml > bad4.yaml
expect_fail 1 "no-such-valgrind" -- "$E" --config bad4.yaml --db m.sqlite --reference
sed 's|simulate: every_run}|simulate: every_run, calibration_args: [-x]}|' memory.yaml > bad5.yaml
expect_fail 1 "bad5.yaml: 'evaluation.memory.calibration_args' shorten the reference's simulation; they need 'simulate: reference'" -- "$E" --config bad5.yaml --db m.sqlite --reference
echo "cost_memory: ok (CPU time: columns $t_col %, no exp $t_exp %; counts: $c_col, $c_exp; every run: $m_col, $m_exp; calibrated: $k_col, $k_exp)"
