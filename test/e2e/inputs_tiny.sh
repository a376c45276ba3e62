# Inputs a careful user gets wrong, each refused with a message that names the input and what is
# wrong, nothing changed: a folder for a patch, options a resume cannot change, a method or a
# pipeline the config does not know, a case named twice, runs of two targets, another target's
# database, oversized configs and names, CR-only patches, control bytes in messages.
source "$(dirname "$0")/lib.sh"
B="$KFGI_BIN"; S="$B/kf-search"; P="$B/kf-patch"
tiny_config > tiny.yaml
"$B/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
"$B/kf-index" --db t.sqlite --dump > dump.json
printf 'target: %s\npopulation: 3\ngenerations: 1\ntrain_cases: [small]\nweights: {delete: 1, insert: 1, replace: 1, pipelines: {none: 0}}\n' \
  "$KFGI_TMP/tiny.yaml" > search.yaml
"$S" --novelty --config search.yaml --db t.sqlite --run run --seed 1 2> run.err || fail "search: $(cat run.err)"
snapshot() { (cd run && find . -type f ! -name lock | LC_ALL=C sort | xargs sha256sum); sqlite3 t.sqlite .dump | md5sum; }
snapshot > before

# 3. A folder where a patch file was expected.
mkdir -p adir
for cmd in "$P --db t.sqlite check adir" "$P --db t.sqlite show adir" \
           "$B/kf-eval --config tiny.yaml --db t.sqlite --patch adir" \
           "$S --novelty --config search.yaml --db t.sqlite --run r2 --from adir"; do
  # shellcheck disable=SC2086
  expect_fail 1 "adir: a folder, not a patch file \(a run's member is RUN/pareto/NNN.patch\)" -- $cmd
done
[ ! -e r2 ] || fail "--from a folder left a run folder"

# 4. Options a resume cannot change: refused naming the setting the run keeps.
for opt in "--seed 9|seed 1 " "--generations 5|generations 1 " "--population 9|population 3 " \
           "--sweep|method \"novelty\" " "--time-limit 1m|time_limit_s 0.0 " "--config nowhere.yaml|the search config is not read again "; do
  args=${opt%%|*}
  # shellcheck disable=SC2086
  expect_fail 2 "${args%% *}: --resume goes on with the settings the run started with: (it keeps )?${opt#*|}\(run/settings.json\)" -- "$S" --resume run $args
done
# A method the file does not know, or another than the one given; a case or pipeline twice or
# unknown.
for bad in "method: bogus|unknown search method 'bogus' \(novelty, " "method: sweep|names method 'sweep', but --local was given" \
           "train_cases: [small, small]|'train_cases' names 'small' twice" \
           "weights: {pipelines: {prepar: 0}}|'weights.pipelines' names 'prepar', no pipeline of .*tiny.yaml's index.functions \(pipelines: \"\" \(functions not listed\), none, prepare, solve\)"; do
  { grep -v '^train_cases\|^weights' search.yaml; printf '%s\n' "${bad%%|*}"; } > bad.yaml
  case "$bad" in train_cases*) ;; *) echo 'train_cases: [small]' >> bad.yaml ;; esac
  expect_fail 1 "bad.yaml: ${bad#*|}" -- "$S" --local --config bad.yaml --db t.sqlite --run r3
done
[ ! -e r3 ] || fail "a refused search left a run folder"
: > empty.patch
expect_fail 1 "case 'small' is named twice" -- "$B/kf-eval" --config tiny.yaml --db t.sqlite --patch empty.patch --case small --case small
expect_fail 1 "run: --also-pairs is for a patch; a run folder is confirmed" -- "$P" confirm run --also-pairs 2
expect_fail 1 "run: --case is for a patch" -- "$P" confirm run --case small

# 5. Another target's database; runs of two targets compared.
sed -e "s|^root: .*|root: $KFGI_SRC|" "$KFGI_SRC/test/plain-target/plain.yaml" > plain.yaml
"$B/kf-index" --config plain.yaml --db plain.sqlite 2>/dev/null
printf 'delete %s\n' "$(id_of "static_cast<void>(check);")" > tiny.patch
expect_fail 1 "tiny.patch: none of its statements was ever indexed in plain.sqlite, the database of target 'plain': a patch of another target or database\?" -- \
  "$P" --db plain.sqlite check tiny.patch
for sub in "check tiny.patch" "show tiny.patch" "random --edits 1"; do
  # shellcheck disable=SC2086
  expect_fail 1 "plain.sqlite: indexes target 'plain', but tiny.yaml describes target 'tiny'" -- "$P" --config tiny.yaml --db plain.sqlite $sub
done
printf 'target: %s\npopulation: 2\ngenerations: 1\n' "$KFGI_TMP/plain.yaml" > psearch.yaml
"$S" --random --config psearch.yaml --db plain.sqlite --run prun --seed 1 2> prun.err || fail "plain search: $(cat prun.err)"
expect_fail 1 "prun: a run of target 'plain', but run is of target 'tiny': compare runs of one target" -- "$B/kf-compare" run prun --out cmp

# 6. Sizes: a config over 1 MiB, a name over 200 bytes (shown cut, with its length), nesting.
python3 -c "print('target: tiny.yaml\ntrain_cases: [' + ','.join(['small'] * 200000) + ']')" > huge.yaml
expect_fail 1 "huge.yaml: [0-9]+ bytes; a search config may hold at most 1048576 \(1 MiB\)" -- "$S" --novelty --config huge.yaml --db t.sqlite --run r4
python3 -c "print('target: tiny.yaml\ntrain_cases: [' + 'x' * 100000 + ']')" > longname.yaml
expect_fail 1 "longname.yaml: 'train_cases\[\]' is 100000 bytes long; a name may hold at most 200 \(x{40}\.\.\. \(100000 bytes in all\)\)" -- \
  "$S" --novelty --config longname.yaml --db t.sqlite --run r4
[ "$(wc -c < err.txt)" -lt 1000 ] || fail "a long name echoed whole: $(wc -c < err.txt) bytes of stderr"
python3 -c "print('target: tiny.yaml\npopulation: ' + '[' * 3000 + ']' * 3000)" > deep.yaml
expect_fail 1 "deep.yaml: nested deeper than [0-9]+ levels at line 2; a search config may nest at most" -- "$S" --novelty --config deep.yaml --db t.sqlite --run r4
[ ! -e r4 ] || fail "a refused config left a run folder"

# 7. A patch whose lines end in CR alone; a checker's control bytes shown escaped.
printf 'delete %s\rdelete %s\r' "$(id_of "static_cast<void>(check);")" "$(id_of "static_cast<void>(check);")" > cr.patch
expect_fail 1 "cr.patch:1: a carriage return \(\\\\r\) at byte [0-9]+ with more text after it: the file's lines end in CR alone" -- "$P" --db t.sqlite check cr.patch
printf 'delete %s\r\n' "$(id_of "static_cast<void>(check);")" > crlf.patch
"$P" --db t.sqlite check crlf.patch > /dev/null || fail "a CRLF patch is refused"

printf '#!/bin/sh\nprintf "\\033[31mred\\033[0m mismatch\\n"; exit 1\n' > esc-check.sh
printf 'import sys\nraise ValueError("the image is %%d pixels short" %% 7)\n' > crash-check.py
chmod +x esc-check.sh
for checker in "\"$KFGI_TMP/esc-check.sh\"|check: exit 1: \\\\x1B\\[31mred\\\\x1B\\[0m mismatch" \
               "/usr/bin/python3, \"$KFGI_TMP/crash-check.py\"|check: exit 1: \\(Python traceback\\) ValueError: the image is 7 pixels short"; do
  sed -e "s|^check: .*|check: [${checker%%|*}, \"{output}\", \"{expected}\"]|" plain.yaml > checked.yaml
  grep -q "^check: \[" checked.yaml || fail "config rewrite (check)"
  expect_fail 1 "${checker#*|}" -- "$B/kf-eval" --config checked.yaml --db plain.sqlite --reference
  ! grep -q $'\033' err.txt || fail "a raw ESC reached the terminal: $(od -c err.txt | head -3)"
done
# (Item 8's message, the checker's own error, is the second case above.)

snapshot > after
cmp -s before after || fail "a refused input changed the run folder or the database: $(diff before after)"
echo ok
