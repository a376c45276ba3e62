# Bad input, as a new user gives it: each refused with a message naming the input and what is
# allowed, a non-zero exit, and the database and the user's files left as they were.
source "$(dirname "$0")/lib.sh"
B="$KFGI_BIN"
tiny_config > tiny.yaml
"$B/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
printf 'target: tiny.yaml\npopulation: 4\ngenerations: 1\n' > search.yaml
snapshot() { sqlite3 t.sqlite .dump | md5sum; }
before=$(snapshot)

# kf-search: nonsense settings refused before any run exists (no row, no folder).
expect_fail 2 "generations: Value -5 not in range 1 to 10000000" -- "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run r1 --generations -5
expect_fail 2 "population: Value 0 not in range 2 to 100000" -- "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run r1 --population 0
expect_fail 2 "jobs: Value 0 not in range 1 to 4096" -- "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run r1 --jobs 0
expect_fail 2 "population: Value 1000000000 not in range" -- "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run r1 --population 1000000000
expect_fail 1 "time-limit '-5m': use a positive number" -- "$B/kf-search" --novelty --config search.yaml --db t.sqlite --run r1 --time-limit -5m
for bad in "generations: -1|'generations' is -1; it must be from 1 to" "crossover: 1.5|'crossover' is 1.5; it must be from 0 to 1" \
           "train_cases: [nope]|train case 'nope' is not a case of .*tiny.yaml \(cases: small, held-out\)" \
           "population: 4|key 'population' is given twice" "weights: {delete: 0, insert: 0, replace: 0}|'weights': delete, insert and replace are all 0" \
           "weights: {hot: 2}|'weights.hot' is 2; it must be from 0 to 1" \
           "weights: {hot: 0.5}|'weights.hot' aims draws by the reference's line costs, which only cost counts measures"; do
  printf 'target: tiny.yaml\npopulation: 4\n%s\n' "${bad%%|*}" > bad.yaml
  expect_fail 1 "bad.yaml: ${bad#*|}" -- "$B/kf-search" --novelty --config bad.yaml --db t.sqlite --run r1
done
[ ! -e r1 ] || fail "a refused search left its run folder"
[ "$(sqlite3 t.sqlite 'SELECT count(*) FROM runs')" -eq 0 ] || fail "a refused search left a runs row"
# (The reference measured for the settings that were fine is the only change; nothing else.)
sqlite3 t.sqlite 'DELETE FROM reference_runs; DELETE FROM variants;'
[ "$(snapshot)" = "$before" ] || fail "refused searches changed the database"

# Configs: an empty file, a duplicate key, a missing key.
: > empty.yaml
expect_fail 1 "empty.yaml: the file is empty; expected a mapping with the keys" -- "$B/kf-eval" --config empty.yaml --db t.sqlite --reference
sed 's/^target: tiny/target: tiny\ntarget: other/' tiny.yaml > dup.yaml
expect_fail 1 "dup.yaml: key 'target' is given twice" -- "$B/kf-eval" --config dup.yaml --db t.sqlite --reference
grep -v '^target:' tiny.yaml > notarget.yaml
expect_fail 1 "notarget.yaml: missing 'target'" -- "$B/kf-eval" --config notarget.yaml --db t.sqlite --reference
expect_fail 2 "jobs: Value 0 not in range 1 to 4096" -- "$B/kf-eval" --config tiny.yaml --db t.sqlite --reference --jobs 0
# (Found by fuzz_target_config: a key that is a list escaped as a yaml-cpp exception.)
printf '? [a, b]\n: c\n' > listkey.yaml
expect_fail 1 "listkey.yaml: the file has a key that is not a plain name" -- "$B/kf-eval" --config listkey.yaml --db t.sqlite --reference
# Config mistakes that would otherwise pass silently: a misspelt placeholder, an empty metric,
# a case without the input its run passes, a case input that does not exist, a misspelt
# function in index.functions (kf-index refuses it, the database as it was).
cfgbad() {  # cfgbad SED_EXPRESSION > FILE: the tiny config with one change
  tiny_config | sed -e "$1"
}
cfgbad 's|"{metrics}"|"{metricz}"|' > ph.yaml
expect_fail 1 "ph.yaml: 'run': unknown placeholder \{metricz\} \(known here: \{args\}, \{binary\}, \{input\}, \{metrics\}" -- "$B/kf-eval" --config ph.yaml --db t.sqlite --reference
cfgbad 's|{name: ATE, metric: ate.rmse}|{name: ATE, metric: ""}|' > metric.yaml
expect_fail 1 "metric.yaml: objectives\[1\].metric is empty" -- "$B/kf-eval" --config metric.yaml --db t.sqlite --reference
cfgbad 's|{name: small, role: train, input: "{root}/test/tiny-target/input.txt"}|{name: small, role: train}|' > noinput.yaml
expect_fail 1 "noinput.yaml: case 'small' has no 'input', but 'run' passes \{input\}" -- "$B/kf-eval" --config noinput.yaml --db t.sqlite --reference
cfgbad 's|{name: small, role: train, input: "{root}/test/tiny-target/input.txt"}|{name: small, role: train, input: /nonexistent/in.txt}|' > missing.yaml
expect_fail 1 "missing.yaml: case 'small': its input /nonexistent/in.txt does not exist \(and the case has no 'prepare'" -- "$B/kf-eval" --config missing.yaml --db t.sqlite --reference
cfgbad 's|    solve:   {kernel: solve, pipeline: solve}|    slove:   {kernel: solve, pipeline: solve}|' > misspelt.yaml
cp t.sqlite t-before.sqlite
expect_fail 1 "index.functions names slove, which no indexed file defines \(misspelt\? functions found: .*solve" -- "$B/kf-index" --config misspelt.yaml --db t.sqlite
cmp -s t.sqlite t-before.sqlite || fail "a refused kf-index changed the database"
# A database whose pages are damaged (page 1 intact, so it opens): kf-index refuses to write.
cp t.sqlite damaged.sqlite
dd if=/dev/urandom of=damaged.sqlite bs=4096 seek=3 count=2 conv=notrunc 2>/dev/null
cp damaged.sqlite damaged-before.sqlite
expect_fail 1 "damaged.sqlite: fails SQLite's integrity check" -- "$B/kf-index" --config tiny.yaml --db damaged.sqlite
cmp -s damaged.sqlite damaged-before.sqlite || fail "kf-index wrote into a damaged database"

# Databases: read-only commands never write, and every SQLite error names the file.
: > zero.sqlite
printf 'delete s000000000000\n' > any.patch
expect_fail 1 "zero.sqlite: an empty file, not a kfgi mutation database" -- "$B/kf-patch" --db zero.sqlite check any.patch
[ ! -s zero.sqlite ] || fail "kf-patch check wrote into an empty file"
echo "not a database at all, but long enough to have a header......................................" > text.sqlite
expect_fail 1 "text.sqlite: .*file is not a database" -- "$B/kf-patch" --db text.sqlite check any.patch
head -c 8192 t.sqlite > cut.sqlite
expect_fail 1 "cut.sqlite: .*malformed" -- "$B/kf-patch" --db cut.sqlite check any.patch
# A binary patch: its bytes are shown escaped, never echoed raw.
printf '\x1b[31m\x01\x02garbage\n' > garbage.patch
expect_fail 1 "garbage.patch:1: unknown edit '\\\\x1b\[31m\\\\x01\\\\x02garbage'" -- "$B/kf-patch" --db t.sqlite check garbage.patch
# A 10 MB id is named by its first characters and its length, not echoed whole.
printf 'delete s%s\n' "$(head -c 10000000 /dev/zero | tr '\0' a)" > long.patch
expect_fail 1 "long.patch:1: 'saaaaaaaaa.*\\.\\.\\.' is 10000001 bytes long: not an id" -- "$B/kf-patch" --db t.sqlite check long.patch
[ "$(wc -c < err.txt)" -lt 1000 ] || fail "the long id echoed: $(wc -c < err.txt) bytes"
! grep -q $'\x1b' err.txt || fail "raw escape bytes echoed to the terminal"

expect_fail 2 "edits: Value 0 not in range 1 to 100000000" -- "$B/kf-patch" --db t.sqlite random --edits 0

# One target per database: a config of another target is refused, by kf-index too (no silent
# re-index), and the database stays as it was.
sed 's/^target: tiny$/target: other/' tiny.yaml > other.yaml
grep -q '^target: other$' other.yaml || fail "config rewrite (target)"
before=$(snapshot)
expect_fail 1 "t.sqlite: indexes target 'tiny', but other.yaml describes target 'other' \(one target per database" -- "$B/kf-eval" --config other.yaml --db t.sqlite --reference
expect_fail 1 "t.sqlite: indexes target 'tiny', but other.yaml describes target 'other'" -- "$B/kf-index" --config other.yaml --db t.sqlite
[ "$(snapshot)" = "$before" ] || fail "a config of another target changed the database"

# A reference that does not build: a clear error, and no workspace left behind.
sed 's|compile: \[g++,|compile: [g++, -fno-such-flag,|' tiny.yaml > nobuild.yaml
grep -q -- "-fno-such-flag" nobuild.yaml || fail "config rewrite (compile)"
rm -rf work
expect_fail 1 "nobuild.yaml: test/tiny-target/tiny.cpp does not compile as it is.*fno-such-flag" -- "$B/kf-eval" --config nobuild.yaml --db t.sqlite --reference
[ -z "$(ls work 2>/dev/null)" ] || fail "a failed reference build left its workspace: $(ls work)"

# kfusion-ate: no NaN printed as a result, no invalid JSON.
printf '1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n' > nan.txt
printf '1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n' > ok.txt
expect_fail 1 "nan.txt:2: not a number: 'nan'" -- "$B/kfusion-ate" nan.txt ok.txt --json
: > none.txt
expect_fail 1 "none.txt: no poses \(an empty trajectory file\)" -- "$B/kfusion-ate" none.txt ok.txt
expect_fail 2 "max-diff: .*must be a finite number above 0" -- "$B/kfusion-ate" ok.txt ok.txt --max-diff nan

# kfusion-bench: values no run can use.
"$B/kfusion-synth" --sequence lr-kt0 --frames 3 --width 80 --height 60 --out seq > /dev/null
for bad in "-s 0|-s \(or kfusion.volume_size\): the volume size must be above 0" "-s -1|the volume size must be above 0" \
           "-k 0,0,0,0|fx must be above 0" "-k nan,480,320,240|not a comma-separated list of finite numbers" \
           "-m -1|mu must be above 0" "-y 0,0,0|at least one pyramid level needs an iteration"; do
  # (word splitting of the option and its value is intended)
  # shellcheck disable=SC2086
  expect_fail 2 "${bad#*|}" -- "$B/kfusion-bench" -i seq -q ${bad%%|*}
done
cp -r seq seq-fx0
sed -i 's/^fx: .*/fx: 0/' seq-fx0/camera.yaml
expect_fail 1 "camera.yaml: 'fx' is 0; it must be a finite number above 0" -- "$B/kfusion-bench" -i seq-fx0 -q
cp -r seq seq-w
sed -i 's/^width: .*/width: -640/' seq-w/camera.yaml
expect_fail 1 "camera.yaml: 'width' is -640; it must be a finite number above 0" -- "$B/kfusion-bench" -i seq-w -q
echo "fx: 100" >> seq-w/camera.yaml
expect_fail 1 "camera.yaml: key 'fx' is given twice" -- "$B/kfusion-bench" -i seq-w -q

# Without root, kf-eval runs on a workdir it does not own (limits alone contain the variant).
mkdir -p nr/work && chmod 1777 nr/work && cp t.sqlite nr/ && chown -R nobody nr/t.sqlite && chmod 777 nr
sed "s|workdir: $KFGI_TMP/work|workdir: $KFGI_TMP/nr/work|" tiny.yaml > nr/tiny.yaml
setpriv --reuid=nobody --regid=nogroup --clear-groups "$B/kf-eval" --config nr/tiny.yaml --db nr/t.sqlite --reference \
  > nr/out.json 2> nr/err.txt || fail "kf-eval without root: $(cat nr/err.txt)"
grep -q '"small"' nr/out.json || fail "kf-eval without root printed no reference: $(cat nr/out.json)"
echo ok
