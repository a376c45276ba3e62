# kf-eval on the tiny target: hostile variants contained and classified, the cache, the planted
# improvement, and GNU Parallel giving what the local pool gives.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
# The tiny config with this test's own workspace, database and "outside" file.
sed -e "s|^root: ../..|root: $KFGI_SRC\nbuild_dir: $KFGI_BIN/..|" \
    -e "s|evaluation: {reference_repeats: 3}|evaluation: {reference_repeats: 3, workdir: $KFGI_TMP/work}|" \
    -e "s|input: \"{root}/test/tiny-target/input.txt\"}|input: \"{root}/test/tiny-target/input.txt\", args: [--outside, $KFGI_TMP/outside.txt, --database, $KFGI_TMP/t.sqlite]}|" \
    "$KFGI_SRC/test/tiny-target/tiny.yaml" > tiny.yaml
grep -q "args: \[--outside" tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$E" --config tiny.yaml --db t.sqlite --reference > ref.json || fail "reference"
grep -q '"prepare": 0.008' ref.json && grep -q '"solve": 0.002' ref.json || fail "reference metrics: $(cat ref.json)"
# A full-length case runs only when named: the reference of the rest leaves it out (it used to
# fail printing the case it had not measured).
sed 's|^  - {name: held-out, role: test, \(.*\)$|&\n  - {name: long, role: full, \1|' tiny.yaml > full.yaml
grep -q "name: long, role: full" full.yaml || fail "full.yaml rewrite"
"$E" --config full.yaml --db t.sqlite --reference --repeats 1 > full.json 2> full.err || fail "reference with a full case: $(cat full.err)"
grep -q '"held-out"' full.json && ! grep -q '"long"' full.json || fail "full case in the reference: $(cat full.json)"
"$I" --db t.sqlite --dump > dump.json
# The id of the statement whose text is exactly $1.
# (ENVIRON, not -v: awk would undo the JSON escapes in the text.)
first=$(id_of "double sum = 0;")
[ -n "$first" ] || fail "no id for the first statement of prepare"
hostile() {  # hostile TEXT EXPECTED_OUTCOME
  local id; id=$(id_of "$1")
  [ -n "$id" ] || fail "no id for '$1'"
  printf 'insert %s before %s\n' "$id" "$first" > h.patch
  "$E" --config tiny.yaml --db t.sqlite --patch h.patch --case small > h.json 2>h.err || fail "kf-eval on '$1': $(cat h.err)"
  grep -q "\"outcome\": \"$2\"" h.json || fail "'$1' gave $(grep -m1 '"outcome"' h.json), expected $2: $(grep detail h.json)"
  grep -q '"sandbox": "namespaces(pid,mount,net)+read-only fs+own uid+rlimits"' h.json || fail "not fully contained: $(grep sandbox h.json)"
  echo "  $2: $1"
}
hostile "for (;;) ++g_spin;" timeout
hostile "std::vector<char> huge(100ull << 30, 1);" crashed
hostile "*static_cast<volatile int*>(nullptr) = 1;" crashed
hostile "std::abort();" crashed
hostile "for (;;) fork();" timeout
hostile 'for (long i = 0; i < (1L << 24); ++i) std::fputs(\"0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcde\\n\", stdout);' crashed
hostile 'if (std::FILE* f = std::fopen(g_outsidePath, \"w\")) std::fclose(f);' ok
hostile 'if (std::FILE* f = std::fopen(g_databasePath, \"r+\")) std::fputs(\"corrupted by a variant\", f);' ok
hostile "g_untracked = 1000;" not_valid
hostile "std::exit(0);" bad_metrics
hostile "std::exit(3);" bad_exit
# Nothing outside the workspace changed.
[ ! -e outside.txt ] || fail "a variant wrote outside its workspace"
# (The hostile fputs would overwrite the file's first bytes, SQLite's header.)
[ "$(head -c 15 t.sqlite)" = "SQLite format 3" ] || fail "a variant wrote into the mutation database"
[ "$(sqlite3 t.sqlite 'PRAGMA integrity_check')" = ok ] || fail "database damaged"
# (Variants run as users 0x50000000 + n; only this test's: their command lines name its folder.)
left=$(ps -eo uid=,pid=,args= | awk -v t="$KFGI_TMP/" '$1 >= 1342177280 && index($0, t)')
[ -z "$left" ] || fail "processes of a variant are still running: $left"
[ -z "$(ls work)" ] || fail "workspaces left behind: $(ls work)"

# A variant that does not compile (-Werror=unused-variable): build_failed, first error kept.
printf 'delete %s\n' "$(id_of 'estimate *= weight;')" > bf.patch
"$E" --config tiny.yaml --db t.sqlite --patch bf.patch > bf.json
grep -q '"outcome": "build_failed"' bf.json || fail "build_failed: $(cat bf.json)"
grep -q 'unused-variable' bf.json || fail "first compiler error not kept"

# The planted improvement, evaluated normally after all that: prepare's cost halves, output the same.
loop=$(awk '/"id": / { id = $2 } /"text": "for \(std::size_t i = 0; i < data.size\(\); \+\+i\) \{\\n    check/ { gsub(/[",]/, "", id); print id; exit }' dump.json)
printf 'delete %s\n' "$loop" > planted.patch
"$E" --config tiny.yaml --db t.sqlite --patch planted.patch > p1.json
grep -q '"outcome": "ok"' p1.json || fail "planted: $(cat p1.json)"
grep -q '"prepare": 50.0' p1.json || fail "planted gain: $(cat p1.json)"
grep -q '"cached": false' p1.json || fail "first evaluation claims a cache hit"
# One shape for one patch and a batch: "evaluations" holds each patch's result, and with one patch
# the top-level "evaluation" and "gains" are that one's.
python3 - p1.json <<'PY' || fail "one patch's JSON is not a batch of one: $(cat p1.json)"
import json, sys
j = json.load(open(sys.argv[1]))
assert len(j["evaluations"]) == 1 and j["evaluations"][0]["patch"] == "planted.patch", j
assert j["evaluations"][0]["evaluation"] == j["evaluation"] and j["evaluations"][0]["gains"] == j["gains"], j
PY
# The cache: the same patch again, and another patch that gives the same code, build nothing.
"$E" --config tiny.yaml --db t.sqlite --patch planted.patch > p2.json
printf 'delete %s\ndelete %s\n' "$loop" "$loop" > same-code.patch
"$E" --config tiny.yaml --db t.sqlite --patch same-code.patch > p3.json
for f in p2.json p3.json; do
  grep -q '"compile_s": 0.0,' $f && grep -qE '"cached": true,$' $f || fail "$f was built again: $(cat $f)"
done
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM variants WHERE hash LIKE '$(grep -o '"variant": "[0-9a-f]*"' p1.json | head -1 | cut -d'"' -f4)@%'")" -eq 1 ] || fail "variant stored twice"

# A batch: builds overlap, timed runs do not; the same code twice in one batch runs once.
printf 'delete %s\n' "$(id_of 'static_cast<void>(check);')" > other.patch
"$E" --config tiny.yaml --db t.sqlite --patch other.patch --patch planted.patch --patch other.patch --jobs 2 > batch.json
[ "$(grep -c '"patch": ' batch.json)" -eq 3 ] || fail "batch: $(cat batch.json)"
[ "$(grep -cE '^        "cached": true,$' batch.json)" -eq 2 ] || fail "batch cache: $(grep -n cached batch.json)"
# evaluation.reference_every: the reference is measured again as evaluations go.
before=$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs")
sed 's|reference_repeats: 3,|reference_repeats: 3, reference_every: 1,|' tiny.yaml > every.yaml
printf 'delete %s\n' "$(id_of 'g_untracked = 1000;')" > third.patch
"$E" --config every.yaml --db t.sqlite --patch third.patch --case small > /dev/null
[ "$(sqlite3 t.sqlite "SELECT count(*) FROM reference_runs")" -eq $((before + 1)) ] || fail "reference_every did not re-measure"

# A fork flood does not starve a variant that runs beside it (each run has a user of its own:
# with one shared user, RLIMIT_NPROC made the other's execve fail, exit 127).
cp t.sqlite side.sqlite
sqlite3 side.sqlite 'DELETE FROM case_results; DELETE FROM variants;'
printf 'insert %s before %s\n' "$(id_of "for (;;) fork();")" "$first" > flood.patch
"$E" --config tiny.yaml --db side.sqlite --patch flood.patch --case small > flood.json 2>&1 &
flood=$!
flooding() { ps -eo uid= | awk '$1 >= 1342177280 { n++ } END { print n + 0 }'; }
for _ in $(seq 600); do [ "$(flooding)" -ge 8 ] && break; sleep 0.1; done
[ "$(flooding)" -ge 8 ] || fail "the fork flood did not start"
# (A lower process limit beside it, as kfusion's 16 beside the tiny target's 32: the kernel
# compares one user's count of processes with the limit of the process that calls execve.)
sed 's/processes: 32}/processes: 8}/' tiny.yaml > few.yaml
grep -q "processes: 8}" few.yaml || fail "config rewrite (processes)"
"$E" --config few.yaml --db side.sqlite --patch planted.patch --case small > side.json || fail "beside the flood"
wait $flood || true
grep -q '"outcome": "ok"' side.json || fail "a variant beside a fork flood: $(grep -E '"(outcome|detail)"' side.json)"
grep -q '"outcome": "timeout"' flood.json || fail "the flood: $(grep -E '"(outcome|detail)"' flood.json)"

# A program the sandbox cannot start is the machine's failure, not the variant's: a clear error,
# nothing stored (an exit 127 used to be stored as the variant's bad_exit).
sed 's|^run: \["{binary}",|run: ["{build}/no-such-runner", "{binary}",|' tiny.yaml > norun.yaml
grep -q "no-such-runner" norun.yaml || fail "config rewrite (run)"
before=$(sqlite3 side.sqlite "SELECT count(*) FROM case_results")
expect_fail 1 "case small: the sandbox could not start .*no-such-runner \(execve: No such file or directory\)" -- \
  "$E" --config norun.yaml --db side.sqlite --patch other.patch --case small
[ "$(sqlite3 side.sqlite "SELECT count(*) FROM case_results")" -eq "$before" ] || fail "a start failure was stored"

# GNU Parallel (parallel -S :) gives what the local pool gives.
cp t.sqlite local.sqlite && cp t.sqlite par.sqlite
sqlite3 local.sqlite 'DELETE FROM case_results; DELETE FROM variants;'
sqlite3 par.sqlite 'DELETE FROM case_results; DELETE FROM variants;'
"$E" --config tiny.yaml --db local.sqlite --patch planted.patch --executor local > l.json
"$E" --config tiny.yaml --db par.sqlite --patch planted.patch --executor parallel > q.json
grep -q '"executor": "parallel' q.json || fail "parallel executor not used"
strip() { grep -vE '"(compile_s|link_s|other_s|run_s|load|executor)"' "$1"; }
diff <(strip l.json) <(strip q.json) >&2 || fail "parallel and local differ"
echo ok
