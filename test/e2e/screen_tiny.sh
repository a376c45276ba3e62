# The evaluation cascade: a case of role screen (here the first three numbers of the input) runs
# before the train cases; a variant that fails it gets that failure without the train cases being
# run or stored, one that passes is scored on the train cases alone, and held-out cases are
# never screened.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
head -3 "$KFGI_SRC/test/tiny-target/input.txt" > prefix.txt
tiny_config "cost: counts" | sed "s|^cases:|cases:\n  - {name: prefix, role: screen, input: $KFGI_TMP/prefix.txt}|" > tiny.yaml
grep -q "role: screen" tiny.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$I" --db t.sqlite --dump > dump.json
first=$(id_of "double sum = 0;"); abort=$(id_of "std::abort();")
[ -n "$first" ] && [ -n "$abort" ] || fail "no ids"
printf 'insert %s before %s\n' "$abort" "$first" > crash.patch
rows() { sqlite3 t.sqlite "SELECT count(*) FROM case_results WHERE case_name = '$1'"; }
# A crashing variant: rejected on the screen case, the train case neither run nor stored.
"$E" --config tiny.yaml --db t.sqlite --patch crash.patch --case small > crash.json 2>err.txt || fail "kf-eval: $(cat err.txt)"
grep -q '"outcome": "crashed"' crash.json || fail "crash not crashed: $(cat crash.json)"
grep -q '"detail": "screen prefix: ' crash.json || fail "detail does not name the screen: $(cat crash.json)"
grep -q '"cases": \[\]' crash.json || fail "train cases ran after a failed screen: $(cat crash.json)"
[ "$(rows small)" -eq 0 ] && [ "$(rows prefix)" -eq 1 ] || fail "stored: small $(rows small), prefix $(rows prefix)"
# The same again is answered from the cache without building (the stored screen failure).
"$E" --config tiny.yaml --db t.sqlite --patch crash.patch --case small > again.json 2>/dev/null
grep -q '"cached": true' again.json && grep -q '"detail": "screen prefix: ' again.json || fail "not cached: $(cat again.json)"
# The planted improvement passes the screen and is scored on the train case alone.
printf 'delete %s\n' "$(sqlite3 t.sqlite "SELECT id FROM statements WHERE kind = 'for' AND text LIKE '%check +=%'")" > good.patch
grep -q '^delete s[0-9a-f]' good.patch || fail "no id for the redundant loop"
"$E" --config tiny.yaml --db t.sqlite --patch good.patch > good.json 2>err.txt || fail "kf-eval good: $(cat err.txt)"
grep -q '"outcome": "ok"' good.json || fail "good: $(cat good.json)"
python3 - good.json <<'PY' || fail "good variant's cases: $(cat good.json)"
import json, sys
j = json.load(open(sys.argv[1]))
e = j["evaluation"] if "evaluation" in j else j
assert [c["case"] for c in e["screen"]] == ["prefix"] and e["screen"][0]["outcome"] == "ok", e
assert "prefix" not in [c["case"] for c in e["cases"]], e
assert [g["case"] for g in j["gains"]] == [c["case"] for c in e["cases"]], j
PY
# A held-out case is not screened: the crash is the held-out case's own.
"$E" --config tiny.yaml --db t.sqlite --patch crash.patch --case held-out > held.json 2>/dev/null
grep -q '"detail": "held-out: ' held.json && ! grep -q '"screen"' held.json || fail "held-out screened: $(cat held.json)"
# A search logs what the screen rejected; its gains are the train case's.
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" -e 's|^generations: 4|generations: 2|' \
  "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$KFGI_BIN/kf-search" --random --config search.yaml --db t.sqlite --run run --seed 3 2>err.txt || fail "search: $(cat err.txt)"
grep -q '^generation 2/2 ' run/log.txt || fail "search log: $(cat run/log.txt)"
failed=$(sqlite3 t.sqlite "SELECT count(*) FROM individuals WHERE outcome NOT IN ('ok', 'build_failed')")
if [ "$failed" -gt 0 ]; then grep -q 'screened out [1-9]' run/log.txt || fail "$failed failed, none logged as screened out: $(cat run/log.txt)"; fi
echo "  the search: $failed individual(s) failed, $(grep -o 'screened out [0-9]*' run/log.txt | awk '{ n += $3 } END { print n + 0 }') screened out"
echo ok
