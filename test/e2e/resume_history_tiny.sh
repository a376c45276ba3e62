# A run interrupted in one checkout and resumed in another: its folder (as campaign.sh commits it,
# history.json included) is all that is left, the database it ran on is gone. kf-search --resume
# carries the history into the new database as a new run and goes on: the same individuals, the
# same last archive and population and the same front as an uninterrupted run; run.json names
# the new database; a second resume takes the run it imported (no second copy); a history
# written without the resume state is refused naming the file; a folder carried to a checkout at
# another path resumes with --target naming that checkout's config.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$I" --config tiny.yaml --db base.sqlite 2>/dev/null
args=(--novelty --config search.yaml --seed 5 --population 6 --generations 3)
cp base.sqlite whole.sqlite
"$S" "${args[@]}" --db whole.sqlite --run whole 2>/dev/null || fail "the uninterrupted run"
# The interrupted run: killed as soon as its first generation is in its history.
cp base.sqlite first.sqlite
"$S" "${args[@]}" --db first.sqlite --run first 2>first.err & pid=$!
for _ in $(seq 600); do [ -f first/history.json ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
[ -f first/history.json ] || fail "no history written: $(cat first.err)"
done_before=$(python3 -c "import json; print(len(json.load(open('first/history.json'))['generations']))")
[ "$done_before" -lt 3 ] || fail "the run ended before it could be interrupted"
# Another checkout: the folder's small files (no lock), a fresh database, no first.sqlite.
mkdir moved && cp first/history.json first/run.json first/settings.json first/target.yaml first/log.txt moved/
rm first.sqlite
cp base.sqlite fresh.sqlite
"$S" --resume moved --db fresh.sqlite 2>moved.err || fail "resume from the history: $(cat moved.err)"
grep -q "carried over from history.json as its run 1" moved.err || fail "no word of the carried run: $(cat moved.err)"
grep -q "fresh.sqlite" moved/run.json || fail "run.json names another database: $(cat moved/run.json)"
[ "$(sqlite3 fresh.sqlite 'SELECT count(*) FROM generations')" -eq 3 ] || fail "generations: $(sqlite3 fresh.sqlite 'SELECT count(*) FROM generations')"
q() { sqlite3 "$1" "SELECT archive || next FROM generations ORDER BY generation DESC LIMIT 1"; }
[ "$(q whole.sqlite)" = "$(q fresh.sqlite)" ] || fail "final population or archive differs from the uninterrupted run"
hashes() { sqlite3 "$1" 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot'; }
[ "$(hashes whole.sqlite)" = "$(hashes fresh.sqlite)" ] || fail "individuals differ from the uninterrupted run"
cmp -s whole/pareto.csv moved/pareto.csv || fail "Pareto front differs: $(diff whole/pareto.csv moved/pareto.csv)"
started() { sqlite3 "$1" 'SELECT started_at FROM runs'; }
[ "$(started whole.sqlite | cut -c1-10)" = "$(started fresh.sqlite | cut -c1-10)" ] || fail "start time not kept: $(started fresh.sqlite)"
# Resumed again (finished: nothing to do): the imported run, not a second copy.
"$S" --resume moved --db fresh.sqlite 2>again.err || fail "second resume: $(cat again.err)"
[ "$(sqlite3 fresh.sqlite 'SELECT count(*) FROM runs')" -eq 1 ] || fail "the run was imported twice"
# A history without the resume state (written before it was kept) is refused, naming it.
mkdir old && cp moved/run.json moved/settings.json moved/target.yaml old/
python3 -c "import json; h=json.load(open('moved/history.json')); del h['resume']; json.dump(h, open('old/history.json', 'w'))"
cp base.sqlite other.sqlite
sqlite3 other.sqlite "INSERT INTO runs(method, seed, settings, folder, started_at) VALUES ('random', 9, '{}', '/elsewhere', datetime('now'))"
if "$S" --resume old --db other.sqlite 2>old.err; then fail "a history without its resume state was resumed"; fi
grep -q "old/history.json: cannot be resumed from: it was written before histories kept" old.err || fail "refusal: $(cat old.err)"
[ "$(sqlite3 other.sqlite 'SELECT count(*) FROM runs')" -eq 1 ] || fail "the refused import left a run behind"
# Carried to a checkout at another path, where the config it names is gone: --target names the
# config there (refused when it is not the run's, run.json as it was), and run.json then names it.
mkdir -p elsewhere carried && cp tiny.yaml elsewhere/tiny.yaml && mv tiny.yaml tiny.yaml.gone
cp first/history.json first/run.json first/settings.json first/target.yaml carried/
{ cat elsewhere/tiny.yaml; echo "# edited"; } > edited.yaml
cp base.sqlite carried.sqlite
if "$S" --resume carried --db carried.sqlite --target edited.yaml 2>edited.err; then fail "another target config was taken"; fi
grep -q "edited.yaml: --target: not the config the run started with" edited.err || fail "refusal: $(cat edited.err)"
cmp -s first/run.json carried/run.json || fail "a refused --target changed run.json"
if "$S" --novelty --config search.yaml --target elsewhere/tiny.yaml 2>notresumed.err; then fail "--target without --resume"; fi
grep -q "give --resume DIR" notresumed.err || fail "refusal: $(cat notresumed.err)"
"$S" --resume carried --db carried.sqlite --target elsewhere/tiny.yaml 2>carried.err || fail "resume with --target: $(cat carried.err)"
grep -q "\"target_config\": \"$KFGI_TMP/elsewhere/tiny.yaml\"" carried/run.json || fail "run.json: $(cat carried/run.json)"
cmp -s whole/pareto.csv carried/pareto.csv || fail "Pareto front differs: $(diff whole/pareto.csv carried/pareto.csv)"
echo "  interrupted after $done_before generation(s), resumed in a fresh database: the same run"
