# cost_pipelines: the search's cost objective is the gain of the named pipelines' summed cost
# (kfusion's computation, rendering left out), checked against the stored metrics of every
# individual; a pipeline the reference's cost does not have is refused, naming those it has.
source "$(dirname "$0")/lib.sh"
tiny_config "cost: counts" > tiny.yaml
"$KFGI_BIN/kf-index" --config tiny.yaml --db t.sqlite 2>/dev/null
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" -e 's|^generations: 4|generations: 2|' \
  "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
printf 'cost_pipelines: [solve]\n' >> search.yaml
"$KFGI_BIN/kf-search" --random --config search.yaml --db t.sqlite --run run --seed 2 2> err.txt || fail "search: $(cat err.txt)"
python3 -c 'import json, sys; assert json.load(open(sys.argv[1]))["cost_pipelines"] == ["solve"]' run/settings.json || fail "settings: $(cat run/settings.json)"
python3 - t.sqlite <<'PY' || fail "cost gains are not the solve pipeline's"
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
ref = json.loads(db.execute("SELECT metrics FROM reference_runs WHERE case_name LIKE 'small+counts#%' ORDER BY id DESC").fetchone()[0])["pipelines"]
checked = differs = 0
for h, cost in db.execute("SELECT variant_hash, cost_gain FROM individuals WHERE outcome = 'ok'"):
    m = json.loads(db.execute("SELECT metrics FROM case_results WHERE variant_hash LIKE ? AND case_name = 'small'", (h + "%",)).fetchone()[0])["pipelines"]
    want = (ref["solve"] - m["solve"]) / ref["solve"] * 100
    whole = (sum(ref.values()) - sum(m.values())) / sum(ref.values()) * 100
    assert abs(cost - want) < 1e-6, (h, cost, want)
    checked += 1
    differs += abs(want - whole) > 1e-6
assert checked > 0, "no ok individual"
print(f"  {checked} individuals: cost gain = solve's gain ({differs} differ from the whole cost's)")
PY
# Held out, the pick's cost gain is the same pipelines' (here the held-out case reads the training
# case's input, so it is the training gain), not the whole cost's.
"$KFGI_BIN/kf-compare" --held-out --db t.sqlite --target tiny.yaml --out cmp run > cmp.out 2>&1 || fail "kf-compare: $(cat cmp.out)"
python3 - cmp/runs.csv <<'PY' || fail "the held-out cost gain is not the solve pipeline's: $(cat cmp/runs.csv)"
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
train, held = float(row["best_cost_no_accuracy_loss_train"]), float(row["pick_cost_held_out"])
assert abs(train - held) < 1e-3, (train, held)
print(f"  the pick: {train:+.4f} % in training (solve), {held:+.4f} % held out")
PY
# kf-patch ablate --cost-pipeline: the same cost (the front's first member's training gain), not
# the whole cost's; a pipeline the reference lacks is refused.
"$KFGI_BIN/kf-patch" --config tiny.yaml --db t.sqlite ablate --cost-pipeline solve run/pareto/000.patch --case small > abl.out 2>&1 \
  || fail "ablate: $(cat abl.out)"
want=$(awk -F, 'NR == 2 { printf "%+.2f", $3 }' run/pareto.csv)
grep -q "^ablation of .* (cost: solve); whole patch: EXT $want %" abl.out || fail "ablate's cost is not solve's ($want %): $(cat abl.out)"
expect_fail 1 "--cost-pipeline names 'nope', which the reference's cost does not have \(pipelines: prepare, solve\)" -- \
  "$KFGI_BIN/kf-patch" --config tiny.yaml --db t.sqlite ablate run/pareto/000.patch --cost-pipeline nope
printf 'target: %s/tiny.yaml\npopulation: 4\ngenerations: 1\ncost_pipelines: [nope]\n' "$KFGI_TMP" > bad.yaml
expect_fail 1 "cost_pipelines names 'nope', which the reference's cost does not have \(pipelines: prepare, solve\)" -- \
  "$KFGI_BIN/kf-search" --random --config bad.yaml --db t.sqlite --run bad
[ ! -e bad ] && [ "$(sqlite3 t.sqlite 'SELECT count(*) FROM runs')" -eq 1 ] || fail "a refused search left its run"
echo ok
