# kf-init: a starter config for the tiny target from the build's compile database and ninja's
# link command, which indexes, builds and runs as written; its errors name the input at fault.
source "$(dirname "$0")/lib.sh"
INIT="$KFGI_BIN/kf-init"; BUILD="$KFGI_BIN/.."
cd "$KFGI_SRC"
"$INIT" --name tiny2 --file test/tiny-target/tiny.cpp --program tiny-bench -p "$BUILD" --accuracy ate.rmse \
  --case small=test/tiny-target/input.txt --test-case held=test/tiny-target/input.txt \
  --out "$KFGI_TMP/tiny2.yaml" 2> "$KFGI_TMP/init.err" || fail "kf-init: $(cat "$KFGI_TMP/init.err")"
cd "$KFGI_TMP"
grep -q '^  compile: \[.*"-o", "{object}", "-c", "{source}"\]' tiny2.yaml || fail "compile: $(grep compile: tiny2.yaml)"
! grep -q -- '"-MD"\|"-MF"\|"-Werror"' tiny2.yaml || fail "dependency-file or -Werror flags kept: $(grep compile: tiny2.yaml)"
grep -q '^  link: \[.*"{objects}", "-o", "{binary}", "{build}/lib/libkfgi_tiny_main.a"\]' tiny2.yaml || fail "link: $(grep link: tiny2.yaml)"
grep -q '^  prebuilt: \["{build}/lib/libkfgi_tiny_main.a"\]' tiny2.yaml || fail "prebuilt: $(grep prebuilt: tiny2.yaml)"
grep -q '{name: "held", role: test, input: "{root}/test/tiny-target/input.txt"}' tiny2.yaml || fail "cases"
grep -q '^metrics: {accuracy: "ate.rmse", pipelines: pipelines}$' tiny2.yaml || fail "metrics: $(grep metrics: tiny2.yaml)"
# As written it indexes, and the unmodified program and a variant build and run.
"$KFGI_BIN/kf-index" --config tiny2.yaml --db t.sqlite 2> index.err || fail "kf-index: $(cat index.err)"
"$KFGI_BIN/kf-eval" --config tiny2.yaml --db t.sqlite --reference > ref.json 2> ref.err || fail "reference: $(cat ref.err)"
grep -q '"small": {' ref.json && grep -q '"held": {' ref.json || fail "reference: $(cat ref.json)"
printf 'delete %s\n' "$(sqlite3 t.sqlite "SELECT id FROM statements WHERE text = 'static_cast<void>(check);'")" > p.patch
"$KFGI_BIN/kf-eval" --config tiny2.yaml --db t.sqlite --patch p.patch > var.json 2> var.err || fail "variant: $(cat var.err)"
grep -q '"outcome": "ok"' var.json || fail "variant not ok: $(cat var.json)"

# A program without a metrics JSON: metrics none and a check; the engine measures the cost.
cd "$KFGI_SRC"
"$INIT" --name tiny3 --file test/tiny-target/tiny.cpp --program tiny-bench -p "$BUILD" --no-metrics \
  --check 'cmp "{output}" "{expected}"' --case small=test/tiny-target/input.txt --out "$KFGI_TMP/tiny3.yaml" \
  2> "$KFGI_TMP/init3.err" || fail "kf-init --no-metrics: $(cat "$KFGI_TMP/init3.err")"
cd "$KFGI_TMP"
grep -q '^metrics: none$' tiny3.yaml && grep -q '^check: \["cmp", "{output}", "{expected}"\]$' tiny3.yaml || fail "no-metrics config: $(cat tiny3.yaml)"
"$KFGI_BIN/kf-index" --config tiny3.yaml --db t3.sqlite 2>/dev/null
"$KFGI_BIN/kf-eval" --config tiny3.yaml --db t3.sqlite --reference > ref3.json 2> ref3.err || fail "reference 3: $(cat ref3.err)"
# The starter's cost is the counted one (load cannot move it): the mutated file's counts, in
# its one pipeline ("other": no function is listed yet).
grep -q '^evaluation: {cost: counts}$' tiny3.yaml || fail "starter cost: $(grep -A1 'cost' tiny3.yaml)"
tr -d ' \n' < ref3.json | grep -qE '"pipelines":\{"other":[0-9]{4,}\.0\}' || fail "no counted cost: $(cat ref3.json)"
# The target config itself stands for a search config with the default settings.
"$KFGI_BIN/kf-search" --novelty --config tiny3.yaml --db t3.sqlite --run run3 --generations 1 --population 3 \
  > search3.out 2>&1 || fail "kf-search on the target config: $(cat search3.out)"
[ -s run3/pareto.csv ] || fail "no front from the target config's search: $(cat search3.out)"
# A program that writes its result to a file: output and a limit that holds an image.
cd "$KFGI_SRC"
"$INIT" --name tiny5 --file test/tiny-target/tiny.cpp --program tiny-bench -p "$BUILD" --no-metrics \
  --output result.ppm --check "cmp {output} {expected}" --case small=test/tiny-target/input.txt --out "$KFGI_TMP/tiny5.yaml" \
  2> "$KFGI_TMP/init5.err" || fail "kf-init --output: $(cat "$KFGI_TMP/init5.err")"
cd "$KFGI_TMP"
grep -q '^output: "result.ppm"$' tiny5.yaml && grep -q '^limits: {output_kb: 16384}$' tiny5.yaml || fail "--output: $(cat tiny5.yaml)"

# A checker named bare (check.py, as a user types it) that is a file here and no program on
# PATH: written as the file's path, not looked up on PATH.
printf '#!/bin/sh\ncmp "$1" "$2"\n' > "$KFGI_TMP/kfgi-check-here.sh"; chmod +x "$KFGI_TMP/kfgi-check-here.sh"
(cd "$KFGI_TMP" && "$INIT" --name tiny6 --file "$KFGI_SRC/test/tiny-target/tiny.cpp" --program tiny-bench -p "$BUILD" \
  --no-metrics --check "kfgi-check-here.sh {output} {expected}" --case small="$KFGI_SRC/test/tiny-target/input.txt" \
  --out "$KFGI_TMP/tiny6.yaml" 2> "$KFGI_TMP/init6.err") || fail "kf-init, bare checker: $(cat "$KFGI_TMP/init6.err")"
grep -q "^check: \[\"$KFGI_TMP/kfgi-check-here.sh\", \"{output}\", \"{expected}\"\]$" "$KFGI_TMP/tiny6.yaml" ||
  grep -q '^check: \["{[a-z]*}/[^"]*kfgi-check-here.sh", "{output}", "{expected}"\]$' "$KFGI_TMP/tiny6.yaml" ||
  fail "bare checker: $(grep check: "$KFGI_TMP/tiny6.yaml")"
# (One on PATH stays a PATH lookup, as the shell would run it: cmp above.)

# A program that reads no input: cases without one; a relative program made {root}-relative.
cd "$KFGI_SRC"
"$INIT" --name tiny4 --file test/tiny-target/tiny.cpp --program tiny-bench -p "$BUILD" \
  --run "{binary} -i $KFGI_SRC/test/tiny-target/input.txt --metrics {metrics}" --case small \
  --no-metrics --check './test/e2e/no-such-checker.sh {output} {expected}' \
  --out "$KFGI_TMP/tiny4.yaml" 2> "$KFGI_TMP/init4.err" || fail "kf-init without input: $(cat "$KFGI_TMP/init4.err")"
cd "$KFGI_TMP"
grep -q '^  - {name: "small", role: train}$' tiny4.yaml || fail "case without input: $(grep name: tiny4.yaml)"
grep -q '^check: \["{root}/test/e2e/no-such-checker.sh", "{output}", "{expected}"\]$' tiny4.yaml || fail "relative program: $(grep check: tiny4.yaml)"
"$KFGI_BIN/kf-index" --config tiny4.yaml --db t4.sqlite 2> index4.err || fail "kf-index tiny4: $(cat index4.err)"

# Errors name the input; nothing is written.
cd "$KFGI_SRC"
run_init() { "$INIT" --name t3 -p "$BUILD" --case small=$KFGI_SRC/test/tiny-target/input.txt --out "$KFGI_TMP/t3.yaml" "$@"; }
(cd "$KFGI_TMP" && expect_fail 1 "tiny2.yaml: exists" -- "$INIT" --name tiny2 --file "$KFGI_SRC/test/tiny-target/tiny.cpp" \
  --program tiny-bench -p "$BUILD" --case small=x --out tiny2.yaml)
cd "$KFGI_TMP"
expect_fail 1 "input.txt: .*does not compile it" -- run_init --file "$KFGI_SRC/test/tiny-target/input.txt" --program tiny-bench
expect_fail 1 "knows no target 'no-such-program'" -- run_init --file "$KFGI_SRC/test/tiny-target/tiny.cpp" --program no-such-program
expect_fail 1 "does not use .*tiny_main.cpp.o, the object of .*tiny_main.cpp" -- \
  run_init --file "$KFGI_SRC/test/tiny-target/tiny_main.cpp" --program tiny-bench
expect_fail 1 "no program named" -- run_init --file "$KFGI_SRC/test/tiny-target/tiny.cpp"
expect_fail 1 "case '=x': expected NAME=INPUT \(or NAME, without input\)" -- "$INIT" --name t3 --file "$KFGI_SRC/test/tiny-target/tiny.cpp" \
  --program tiny-bench -p "$BUILD" --case =x --out t3.yaml
expect_fail 1 "case 'small' has no input, but the run command passes \{input\}" -- "$INIT" --name t3 --file "$KFGI_SRC/test/tiny-target/tiny.cpp" \
  --program tiny-bench -p "$BUILD" --case small --out t3.yaml
expect_fail 1 "case 'small' is given twice" -- run_init --file "$KFGI_SRC/test/tiny-target/tiny.cpp" --program tiny-bench --case small=$KFGI_SRC/test/tiny-target/input.txt
expect_fail 1 "case 'big': input /nonexistent: no such file or folder" -- run_init --file "$KFGI_SRC/test/tiny-target/tiny.cpp" --program tiny-bench --case big=/nonexistent
expect_fail 1 "--name 'a b/../x': use letters, digits" -- "$INIT" --name "a b/../x" --file "$KFGI_SRC/test/tiny-target/tiny.cpp" \
  --program tiny-bench -p "$BUILD" --case small=$KFGI_SRC/test/tiny-target/input.txt --out t3.yaml
expect_fail 1 "'run': unknown placeholder \{nosuch\}" -- run_init --file "$KFGI_SRC/test/tiny-target/tiny.cpp" --program tiny-bench --run "{binary} {nosuch}"
expect_fail 1 "compile_commands.json: no compile database" -- "$INIT" --name t3 --file "$KFGI_SRC/test/tiny-target/tiny.cpp" \
  --program tiny-bench -p "$KFGI_TMP" --case small=$KFGI_SRC/test/tiny-target/input.txt --out t3.yaml
[ ! -e t3.yaml ] && [ -z "$(ls | grep 't3.yaml.tmp' || true)" ] || fail "a failed kf-init left a file"
echo "kf_init_tiny: ok"
