# A plain program with no harness (test/plain-target): `metrics: none` makes the cost the run's
# CPU time measured by the sandbox (or its counts), and `check` compares each variant's output
# with the unmodified program's: a changed output is wrong_output, a checker's number the accuracy.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
sed "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_TMP|" "$KFGI_SRC/test/plain-target/plain.yaml" > plain.yaml
"$I" --config plain.yaml --db p.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
"$E" --config plain.yaml --db p.sqlite --reference > ref.json 2> ref.err || fail "reference: $(cat ref.err)"
# pipelines NAME FILE: the names and values of the first "pipelines" object, one per line.
pipelines() { awk '/"pipelines": \{/ { on = 1; next } on && /\}/ { exit } on { gsub(/[",]/, ""); print $1, $2 }' "$1"; }
pipelines ref.json | awk '$1 == "cpu:" && $2 > 0 { ok = 1 } END { exit !(ok && NR == 1) }' || fail "reference cost: $(cat ref.json)"
id_of() { sqlite3 p.sqlite "SELECT id FROM statements WHERE text = '$1'"; }
echo "delete $(id_of '++numbers;')" > same.patch          # only what goes to stderr changes
echo "delete $(id_of 'if (n % d == 0) return false;')" > wrong.patch
# outcome CONFIG DB PATCH: the evaluation's outcome and detail (the lines indented once).
outcome() { "$E" --config "$1" --db "$2" --patch "$3" | sed -n 's/^    "\(outcome\|detail\)": "\(.*\)",\{0,1\}$/\1 \2/p' \
  | awk '$1 == "outcome" { o = $2 } $1 == "detail" { sub(/^detail /, ""); d = $0 } END { print o, d }'; }
[ "$(outcome plain.yaml p.sqlite same.patch)" = "ok " ] || fail "same output: $(outcome plain.yaml p.sqlite same.patch)"
outcome plain.yaml p.sqlite wrong.patch | grep -q "^wrong_output small: check: exit 1" || fail "changed output: $(outcome plain.yaml p.sqlite wrong.patch)"

# A checker that prints a number gives the accuracy (here 0.25 for any correct output).
sed 's|^check: .*|check: [sh, -c, "cmp -s \\"$1\\" \\"$2\\" \&\& echo 0.25", check, "{output}", "{expected}"]|' plain.yaml > scored.yaml
grep -q 'echo 0.25' scored.yaml || fail "config rewrite"
"$I" --config scored.yaml --db s.sqlite 2>/dev/null
"$E" --config scored.yaml --db s.sqlite --reference > sref.json 2> sref.err || fail "scored reference: $(cat sref.err)"
# (The reference's own output is checked too: its accuracy is what the checker gives an exact answer.)
grep -q '"accuracy": 0.25,' sref.json || fail "reference not scored by the checker: $(cat sref.json)"
"$E" --config scored.yaml --db s.sqlite --patch same.patch > scored.json
grep -q '^    "outcome": "ok"' scored.json && grep -q '"accuracy": 0.25,' scored.json \
  || fail "checker's number not the accuracy: $(cat scored.json)"

# The deterministic cost needs no harness either: counts per pipeline of index.functions.
sed 's|^evaluation: {reference_repeats: 1}|evaluation: {reference_repeats: 1, cost: counts}|' plain.yaml > counts.yaml
"$I" --config counts.yaml --db c.sqlite 2>/dev/null
"$E" --config counts.yaml --db c.sqlite --reference > cref.json 2> cref.err || fail "counts reference: $(cat cref.err)"
pipelines cref.json | awk '$1 == "primes:" && $2 > 1e5 { p = 1 } $1 == "io:" && $2 > 0 { i = 1 } $1 == "cpu:" { c = 1 } END { exit !(p && i && !c) }' \
  || fail "counts: $(cat cref.json)"

# A search runs on it as on any target: a short novelty run with the counts, its front written.
cat > search.yaml <<YAML
target: $KFGI_TMP/counts.yaml
population: 4
generations: 2
descriptor: {lower: -45, increment: 10, bins: 18}
parents: 0.5
crossover: 0.5
weights: {delete: 1, insert: 1, replace: 1}
train_cases: [small]
build_slots: 1
YAML
"$KFGI_BIN/kf-search" --novelty --config search.yaml --db c.sqlite --run run --seed 2 2> search.err || fail "search: $(cat search.err)"
grep -q "^generation 2/2 " run/log.txt || fail "search log: $(cat run/log.txt)"
[ "$(wc -l < run/pareto.csv)" -ge 2 ] || fail "no front: $(cat run/pareto.csv)"

# Bad configs name the key.
sed 's|^metrics: none|metrics: nothing|' plain.yaml > bad1.yaml
expect_fail 1 "bad1.yaml: metrics: expected a map of JSON paths, or none" -- "$E" --config bad1.yaml --db p.sqlite --reference
sed 's|^check: .*|check: []|' plain.yaml > bad2.yaml
expect_fail 1 "bad2.yaml: 'check' is an empty command" -- "$E" --config bad2.yaml --db p.sqlite --reference
# A checker that rejects the unmodified program's own output is a broken config, said at the reference.
sed 's|^check: .*|check: [sh, -c, "exit 1"]|' plain.yaml > rejects.yaml
expect_fail 1 "bad_output.*the check rejects the unmodified program's own output" -- "$E" --config rejects.yaml --db p.sqlite --reference
# An output longer than limits.output_kb cannot be checked: the reference says so.
sed 's|^limits: {|limits: {output_kb: 0, |' plain.yaml > small-output.yaml
expect_fail 1 "bad_output.*longer than limits.output_kb \\(0; raise it in .*small-output.yaml\\)" -- "$E" --config small-output.yaml --db p.sqlite --reference
echo "plain_target: ok"
