# kfusion-bench end to end on short kfusion-synth sequences: outputs, formats, conventions, errors.
source "$(dirname "$0")/lib.sh"
S="$KFGI_BIN/kfusion-synth"; B="$KFGI_BIN/kfusion-bench"
SMALL=(--frames 24 --width 160 --height 120)
"$S" --sequence lr-kt1 --out kt1 "${SMALL[@]}" --format both >/dev/null
"$S" --sequence lr-kt1 --out kt1neg "${SMALL[@]}" --negative-fy >/dev/null

# A folder with camera.yaml just works; 128^3 keeps the test fast.
"$B" -i kt1 -v 128 -z 8 --log log.txt --trajectory traj.txt --metrics m.json --render render --kernel-timings 2>err.txt
[ "$(wc -l < log.txt)" -eq 25 ] || fail "log lines: $(wc -l < log.txt)"
head -1 log.txt | grep -q $'^frame\tacquisition\tpreprocessing\ttracking\tintegration\traycasting\trendering\tcomputation\ttotal\tX\tY\tZ\ttracked\tintegrated$' || fail "log header"
awk -F'\t' 'NR > 1 && NF != 14 { exit 1 }' log.txt || fail "log columns"
# The first four frames are integrated, frame 0..3 cannot track (no raycast yet).
awk -F'\t' 'NR >= 2 && NR <= 5 && $14 != 1 { exit 1 }' log.txt || fail "first frames not integrated"
get() { grep -oE "\"$1\": [0-9.e+-]+" m.json | head -1 | awk '{print $2}'; }
[ "$(get version)" = 1 ] || fail "metrics version"
[ "$(get frames)" = 24 ] || fail "metrics frames"
tracked=$(get tracked); [ "$tracked" -ge 19 ] || fail "tracked only $tracked of 24"
rmse=$(get rmse); awk -v r="$rmse" 'BEGIN { exit !(r < 0.02) }' || fail "ATE RMSE $rmse"
for p in acquisition preprocessing tracking integration raycasting rendering; do
  grep -q "\"$p\": " m.json || fail "metrics lack $p"
done
grep -q '"status": "ok"' m.json || fail status
grep -q '"raycast": ' m.json || fail "kernel timings"
[ "$(grep -vc '^#' traj.txt)" -eq 24 ] || fail "trajectory poses"
# kfusion-ate on the written trajectory agrees with the metrics.
"$KFGI_BIN/kfusion-ate" --json kt1/groundtruth.txt traj.txt | grep -q '"compared_pose_pairs": 24' || fail "kfusion-ate pairs"
for k in depth track volume; do [ -s render/${k}_0016.png ] || fail "render/${k}_0016.png"; done

# --max-untracked: a run that has lost that share of its frames stops there (tracking every
# other frame loses half of them: 0.25 of 24 frames is reached at the 6th untracked frame).
"$B" -i kt1 -v 64 -t 2 --max-untracked 0.25 --metrics stop.json -q 2>stop.err || fail "stopped run: $(cat stop.err)"
grep -q "stopped after frame .*: 6 of 24 frames untracked (--max-untracked 0.25)" stop.err || fail "stop message: $(cat stop.err)"
grep -q '"status": "stopped"' stop.json || fail "stopped status"
grep -q '"frames": 24' stop.json || fail "a stopped run still reports every frame"
processed=$(grep -oE '"frames_processed": [0-9]+' stop.json | awk '{print $2}')
[ -n "$processed" ] && [ "$processed" -lt 24 ] || fail "frames processed: $processed"
# --min-tracked: 0.75 of 24 frames tracked cannot be reached after the 7th untracked frame.
"$B" -i kt1 -v 64 -t 2 --min-tracked 0.75 --metrics stop2.json -q 2>stop2.err || fail "stopped run: $(cat stop2.err)"
grep -q "stopped after frame .*: 7 of 24 frames untracked (--min-tracked 0.75)" stop2.err || fail "stop message: $(cat stop2.err)"
grep -q '"status": "stopped"' stop2.json || fail "stopped status (--min-tracked)"
"$B" -i kt1 -v 64 -t 2 --metrics nostop.json -q 2>/dev/null
grep -q '"status": "ok"' nostop.json || fail "without --max-untracked the run goes on"
expect_fail 2 "max-untracked" -- "$B" -i kt1 --max-untracked 1.5

# The same sequence as .raw (depth in mm) tracks the same.
"$B" -i kt1/lr-kt1.raw -v 128 -q --metrics raw.json 2>/dev/null
grep -q "\"tracked\": $tracked" raw.json || fail "raw tracked $(grep tracked raw.json) vs $tracked"
# Stored bottom-up with fy < 0 (real ICL-NUIM's convention): the same trajectory.
"$B" -i kt1neg -v 128 -q --trajectory neg.txt --metrics neg.json 2>/dev/null
grep -q "\"tracked\": $tracked" neg.json || fail "negative fy tracked $(grep tracked neg.json)"
"$KFGI_BIN/kfusion-ate" traj.txt neg.txt | grep -qE "rmse 0\.000[0-9]+ m" || fail "negative fy trajectory differs"
# Command-line options win over camera.yaml.
"$B" -i kt1 -v 128 -q --frames 6 -s 4.0 --metrics s.json 2>/dev/null
grep -A3 '"volume_size"' s.json | grep -q "4.0" || fail "-s did not override camera.yaml"
# --repeat gives medians, the same counts.
"$B" -i kt1 -v 64 -q --frames 6 --repeat 3 --timer cpu --metrics r.json 2>/dev/null
grep -q '"repeat": 3' r.json && grep -q '"timer": "cpu"' r.json || fail "repeat/timer"

# The map against the true surface (camera.yaml names kfusion-synth's scene): the final volume's zero
# crossings lie within a voxel of it (128^3 over 5 m: 39 mm voxels); the same with the scene
# given on the command line, and the same again with the sequence stored bottom-up.
recon() { awk -v k="$2" '/"reconstruction"/ { r = 1 } r && $0 ~ "\"" k "\"" { gsub(/[",]/, ""); print $2; exit }' "$1"; }
points=$(recon m.json points); median=$(recon m.json median)
[ "${points:-0}" -ge 1000 ] || fail "map error points: $(grep -A7 reconstruction m.json)"
awk -v m="$median" 'BEGIN { exit !(m > 0 && m < 0.039) }' || fail "map error median $median m"
scene=$(awk '/^scene:/ { print $2 }' kt1/camera.yaml)
"$B" -i kt1 -v 128 -q --scene "$scene" --metrics scene.json 2>scene.err
grep -q "map error median" scene.err || fail "the summary line has no map error: $(cat scene.err)"
[ "$(recon scene.json median)" = "$median" ] || fail "--scene: $(recon scene.json median) vs $median"
awk -v m="$(recon neg.json median)" -v n="$median" 'BEGIN { exit !(m > 0 && m < 0.039 && m / n < 1.2 && n / m < 1.2) }' \
  || fail "negative fy map error $(recon neg.json median) vs $median"
# A kernel broken on purpose (each update's tsdf pulled half the truncation towards the camera):
# the same trajectory nearly, a map that moved.
sed 's|const float sdf = minf(1.f, diff / mu);|const float sdf = minf(1.f, diff / mu) - 0.5f;|' \
  "$KFGI_SRC/target-kfusion/src/kernels.cpp" > broken.cpp
grep -q 'diff / mu) - 0.5f;' broken.cpp || fail "the integrate kernel changed: update this test's sed"
L="$KFGI_BIN/../lib"
g++ -std=c++20 -O2 -I"$KFGI_SRC/target-kfusion/include" -c broken.cpp -o broken.o
g++ broken.o "$L/libkfusion_bench_main.a" "$L/libkfusion_core.a" "$L/libkfusion_scene.a" "$L/libkfusion_solve.a" \
  "$L/libkfusion_io.a" "$L/libkfusion_ate.a" -lyaml-cpp -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -o broken-bench
./broken-bench -i kt1 -v 128 -q --metrics broken.json 2>/dev/null || fail "the broken kernels do not run"
awk -v b="$(recon broken.json median)" -v m="$median" 'BEGIN { exit !(b > 2 * m) }' \
  || fail "broken integration: map error $(recon broken.json median) m, reference $median m"
echo "  map error median: reference $median m, broken integration $(recon broken.json median) m"
# No scene: no map error (null), and a scene that is not there is refused by name.
sed '/^scene:/d' kt1/camera.yaml > kt1/camera.yaml.new && mv kt1/camera.yaml.new kt1/camera.yaml
"$B" -i kt1 -v 64 -q --frames 6 --metrics noscene.json 2>/dev/null
grep -q '"reconstruction": null' noscene.json || fail "no scene: $(grep -A3 reconstruction noscene.json)"
expect_fail 1 "nowhere.json" -- "$B" -i kt1 -v 64 -q --frames 6 --scene nowhere.json

# Bad input: one clear line naming the file and the problem, non-zero exit.
expect_fail 1 "nowhere: no such file or folder" -- "$B" -i nowhere
head -c 1000 kt1/lr-kt1.raw > trunc.raw
expect_fail 1 "trunc.raw: truncated .raw file" -- "$B" -i trunc.raw
mkdir bad8; cp kt1/depth.txt bad8/; mkdir bad8/depth; for f in kt1/depth/*.png; do cp kt1/rgb/$(basename $f) bad8/depth/; done
expect_fail 1 "bad8/depth/0000.png: expected a 16-bit greyscale depth PNG, got 8-bit colour" -- "$B" -i bad8
mkdir corrupt; cp -r kt1/depth kt1/depth.txt corrupt/; head -c 100 kt1/depth/0002.png > corrupt/depth/0002.png
expect_fail 1 "corrupt/depth/0002.png: corrupt PNG" -- "$B" -i corrupt -v 64 -q
"$S" --sequence lr-kt1 --out big --frames 2 --width 320 --height 240 --noise none >/dev/null
mkdir mixed; cp -r kt1/depth kt1/depth.txt mixed/; cp big/depth/0001.png mixed/depth/0001.png
expect_fail 1 "mixed/depth/0001.png: size 320x240 differs from the first frame's 160x120" -- "$B" -i mixed -v 64 -q
head -10 kt1/groundtruth.txt > short-gt.txt
expect_fail 1 "short-gt.txt: ground truth has 7 poses for 24 frames" -- "$B" -i kt1 --groundtruth short-gt.txt -q
expect_fail 2 "kfusion-bench: .*--nonsense" -- "$B" -i kt1 --nonsense
expect_fail 2 "-p.*needs 3 values" -- "$B" -i kt1 -p 0.5,0.5
expect_fail 1 "--frames 99 but the input has only 24 frames" -- "$B" -i kt1 --frames 99
echo ok
