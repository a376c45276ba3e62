# kf-eval with the real kfusion config, shrunk (16 frames of 160x120, 64^3 voxels): the mutated
# kernels compile alone, link with the prebuilt rest, run in the sandbox, report metrics.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; E="$KFGI_BIN/kf-eval"; P="$KFGI_BIN/kf-patch"
shrunk_kfusion_config > kfusion.yaml
grep -q -- '--width, "160"' kfusion.yaml && grep -q "workdir: $KFGI_TMP/work" kfusion.yaml || fail "config rewrite"
"$I" --config kfusion.yaml --db k.sqlite 2>/dev/null
"$E" --config kfusion.yaml --db k.sqlite --reference --case lr-kt1 > ref.json || fail "reference"
[ -f data/lr-kt1-60/depth/0015.png ] || fail "the case input was not prepared"
grep -q '"raycasting": ' ref.json || fail "reference metrics: $(cat ref.json)"
: > empty.patch
"$E" --config kfusion.yaml --db k.sqlite --patch empty.patch --case lr-kt1 > e.json || fail "empty patch"
grep -q '"outcome": "ok"' e.json || fail "the unmodified kernels: $(cat e.json)"
grep -q '"sandbox": "namespaces(pid,mount,net)+read-only fs+own uid+rlimits"' e.json || fail "sandbox: $(grep sandbox e.json)"
awk '/"compile_s":/ { gsub(/,/, ""); exit !($2 > 0) }' e.json || fail "nothing was compiled"
# The config's cost is counts: the unmodified kernels, built and run again, cost exactly what the
# reference cost, pipeline by pipeline, and every pipeline of the kernels file has a cost.
gains=$(tr -d ' \n' < e.json | grep -o '"gains":.*')
for p in preprocessing tracking integration raycasting rendering; do
  grep -q "\"$p\":0.0[,}]" <<< "$gains" || fail "empty patch, $p: $gains"
done
grep -q '"total":0.0' <<< "$gains" || fail "empty patch, total: $gains"
! grep -q '"other"' ref.json || fail "lines of kernels.cpp outside every configured function: $(cat ref.json)"
"$P" --db k.sqlite random --edits 2 --seed 4 > r.patch
"$E" --config kfusion.yaml --db k.sqlite --patch r.patch --case lr-kt1 > r.json || fail "random patch: $(cat r.json)"
grep -qE '"outcome": "(ok|build_failed|timeout|crashed|bad_exit|bad_metrics|not_valid)"' r.json || fail "outcome"
echo ok
