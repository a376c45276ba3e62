# kf-patch sanitize on the tiny target: the variant built with AddressSanitizer and UBSan and run
# in the sandbox on the test cases. The unmodified program is clean (exit 0); a loop bound moved
# one past the end (`i < data.size()` -> `<=` in prepare, a write past the series' last element)
# runs "ok" in an ordinary evaluation but is reported here, naming the overflow and the line
# (exit 1); a config whose compiler is not g++ or clang is refused naming it.
source "$(dirname "$0")/lib.sh"
P="$KFGI_BIN/kf-patch"
tiny_config > tiny.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
: > empty.patch
"$P" --config tiny.yaml --db t.sqlite sanitize empty.patch > clean.out 2>&1 || fail "the unmodified program: $(cat clean.out)"
grep -q '^held-out: clean$' clean.out && grep -q '1 of 1 case(s) clean' clean.out || fail "clean: $(cat clean.out)"
site=$(sqlite3 t.sqlite "SELECT s.id FROM sites s JOIN functions f ON f.id = s.function_id
  WHERE f.name = 'prepare' AND s.kind = 'operator' AND s.text = '<' ORDER BY s.begin_offset LIMIT 1")
[ -n "$site" ] || fail "no '<' site in prepare"
echo "operator $site <=" > past-end.patch
# An ordinary evaluation takes it as ok: the write lands in the heap unnoticed.
"$KFGI_BIN/kf-eval" --config tiny.yaml --db t.sqlite --patch past-end.patch --case held-out > eval.json 2>eval.err \
  || fail "kf-eval: $(cat eval.err)"
grep -q '"outcome": "ok"' eval.json || fail "kf-eval did not run it ok: $(head -c 600 eval.json)"
if "$P" --config tiny.yaml --db t.sqlite sanitize past-end.patch > dirty.out 2>&1; then
  fail "the write past the end was not reported: $(cat dirty.out)"
fi
grep -q '^held-out: sanitizer report$' dirty.out && grep -q 'AddressSanitizer: heap-buffer-overflow' dirty.out \
  && grep -q 'tiny.cpp:2[0-9]' dirty.out && grep -q '0 of 1 case(s) clean' dirty.out || fail "report: $(cat dirty.out)"
expect_fail 1 "confirm, minimise, ablate, sanitize and validate need --config" -- "$P" --db t.sqlite sanitize empty.patch
sed 's/compile: \[g++,/compile: [nvcc,/' tiny.yaml > other.yaml
grep -q 'compile: \[nvcc,' other.yaml || fail "config rewrite"
expect_fail 1 "the sanitizers need g\\+\\+ or clang \\(build.compile runs 'nvcc'\\)" -- "$P" --config other.yaml --db t.sqlite sanitize empty.patch
echo "  $(grep -m1 'AddressSanitizer' dirty.out | sed 's/^==[0-9]*==//' | cut -c1-60)"
