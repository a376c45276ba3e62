# Faults of the evaluator itself on the tiny target: a variant never outlives the kf-eval that
# runs it (killed, timed out, stopped), and what a killed evaluator left is cleaned up.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"
tiny_config > tiny.yaml
# The evaluator's own timeout far away: only its death can stop the variant.
sed 's/timeout_margin_s: 3,/timeout_margin_s: 60,/' tiny.yaml > slow.yaml
grep -q "timeout_margin_s: 60" slow.yaml || fail "config rewrite"
"$I" --config tiny.yaml --db t.sqlite 2>/dev/null
"$E" --config tiny.yaml --db t.sqlite --reference > /dev/null || fail "reference"
"$I" --db t.sqlite --dump > dump.json
printf 'insert %s before %s\n' "$(id_of "for (;;) ++g_spin;")" "$(id_of "double sum = 0;")" > spin.patch
printf 'insert %s before %s\n' "$(id_of "for (;;) fork();")" "$(id_of "double sum = 0;")" > flood.patch
# Processes of this test's sandboxes (users 0x50000000 + n, command lines naming this folder),
# and of its variants alone (not their compiler: the linked program is WORKSPACE/target).
variants() { ps -eo uid=,pid=,args= | awk -v t="$KFGI_TMP/" '$1 >= 1342177280 && index($0, t)' || true; }
running_variant() { ps -eo uid=,pid=,args= | awk -v t="$KFGI_TMP/" '$1 >= 1342177280 && index($0, t) && / [^ ]*\/target -i /' || true; }
wait_for_variant() {
  for _ in $(seq 300); do [ -n "$(running_variant)" ] && return 0; sleep 0.05; done
  fail "the variant did not start"
}
none_left() {  # none_left WHAT: no variant process 3 s later
  for _ in $(seq 30); do [ -z "$(variants)" ] && return 0; sleep 0.1; done
  fail "$1: the variant still runs: $(variants)"
}

# SIGTERM from timeout(1), SIGINT (Ctrl-C) and SIGKILL of the evaluator end the variant.
# (Job control on: without it a script's background jobs ignore SIGINT.)
set -m
for sig in TERM INT KILL; do
  "$E" --config slow.yaml --db t.sqlite --patch spin.patch --case small > /dev/null 2>&1 &
  ev=$!
  wait_for_variant
  kill -s $sig $ev
  wait $ev 2>/dev/null || true
  none_left "kf-eval killed by SIG$sig"
  echo "  SIG$sig: variant gone"
done
set +m
# A fork flood too (its processes are in the variant's PID namespace).
"$E" --config slow.yaml --db t.sqlite --patch flood.patch --case small > /dev/null 2>&1 &
ev=$!
wait_for_variant
sleep 0.5
kill -KILL $ev; wait $ev 2>/dev/null || true
none_left "fork flood, kf-eval killed"
# The same through timeout(1), as the issue reproduced it.
set +e; timeout 4 "$E" --config slow.yaml --db t.sqlite --patch spin.patch --case small > /dev/null 2>&1; set -e
none_left "timeout 4 kf-eval"
# (Each evaluator removes what the earlier killed ones left; the last one's is still there.)
[ -n "$(ls work)" ] || fail "expected the workspace left by the killed evaluator"

# A stopped evaluator cannot enforce its deadline: the sandbox's init does, a little after it.
# (The worker is the process that waits on the sandbox: stop it, not the kf-eval above it.)
"$E" --config tiny.yaml --db t.sqlite --patch spin.patch --case small > stopped.json 2>&1 &
ev=$!
wait_for_variant
worker=$(ps -eo pid=,args= | awk -v t="$KFGI_TMP/" '/kf-eval/ && /--worker/ && index($0, t) { print $1; exit }')
[ -n "$worker" ] || fail "no kf-eval worker found"
kill -STOP "$worker"
deadline=$(sqlite3 t.sqlite "SELECT 3 * run_s + 3 FROM reference_runs WHERE case_name LIKE 'small#%' LIMIT 1")
# (The init's alarm is four deadlines, the most a program held back by load may run, rounded up
# plus 2 s; a few seconds more for a loaded machine.)
sleep "$(awk -v d="$deadline" 'BEGIN { print 4 * d + 6 }')"
left=$(variants)
kill -CONT "$worker"
wait $ev || fail "kf-eval after SIGSTOP/SIGCONT of its worker: $(cat stopped.json)"
[ -z "$left" ] || fail "the variant outlived its deadline while the evaluator was stopped: $left"
grep -q '"outcome": "timeout"' stopped.json || fail "stopped evaluator: $(grep -E '"(outcome|detail)"' stopped.json)"

# A new evaluator removes the workspaces of evaluators that are gone, and only those.
mkdir -p "work/0123abcd-$$-0"  # this shell is alive: kept
"$E" --config tiny.yaml --db t.sqlite --reference > /dev/null
[ "$(ls work)" = "0123abcd-$$-0" ] || fail "workspaces of killed evaluators not removed: $(ls work)"
echo ok
