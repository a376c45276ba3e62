# kfusion-synth: the files it writes, their formats, determinism, and its errors.
source "$(dirname "$0")/lib.sh"
S="$KFGI_BIN/kfusion-synth"
"$S" --list > list.txt
grep -qE "^lr-kt0 +1510 " list.txt || fail "list: $(cat list.txt)"
grep -qE "^lr-kt3 +1242 " list.txt || fail "list: $(cat list.txt)"
# Its name until 2026-12-18, kept for one release, runs the same tool.
"$KFGI_BIN/kf-synth" --list | cmp -s - list.txt || fail "the kf-synth alias differs"

"$S" --sequence lr-kt1 --out a --frames 4 --width 80 --height 60 --format both --seed 5 >/dev/null
for f in camera.yaml depth.txt rgb.txt groundtruth.txt depth/0000.png depth/0003.png rgb/0003.png lr-kt1.raw; do
  [ -s "a/$f" ] || fail "missing a/$f"
done
[ ! -e a/depth/0004.png ] || fail "wrote more frames than asked"
# .raw: exactly (16 + 5 w h) bytes per frame.
[ "$(stat -c %s a/lr-kt1.raw)" -eq $(( 4 * (16 + 5 * 80 * 60) )) ] || fail "raw size $(stat -c %s a/lr-kt1.raw)"
# PNG header: 16-bit (byte 24 = 16) greyscale (byte 25 = 0) for depth; 8-bit RGB (8, 2) for rgb.
hdr() { od -An -tu1 -j24 -N2 "$1" | tr -s ' '; }
[ "$(hdr a/depth/0000.png)" = " 16 0" ] || fail "depth PNG kind: $(hdr a/depth/0000.png)"
[ "$(hdr a/rgb/0000.png)" = " 8 2" ] || fail "rgb PNG kind: $(hdr a/rgb/0000.png)"
# Timestamps strictly increasing, quaternions of unit norm.
awk '!/^#/ { if (NR > 1 && seen && $1 <= prev) { print "not increasing at " $1; exit 1 }
             prev = $1; seen = 1
             n = $5*$5 + $6*$6 + $7*$7 + $8*$8; if (n < 0.999999 || n > 1.000001) { print "norm " n; exit 1 } }' \
  a/groundtruth.txt || fail "groundtruth.txt"
awk '!/^#/ { if (seen && $1 <= prev) exit 1; prev = $1; seen = 1 }' a/depth.txt || fail "depth.txt stamps"
grep -q "^fx: 60.150000" a/camera.yaml || fail "camera.yaml fx: $(cat a/camera.yaml)"
grep -q "initial_pose_factor" a/camera.yaml || fail "camera.yaml pose factor"

# Deterministic: the same arguments give the same bytes; another seed other noise; a prefix
# of a longer run is the same as a shorter run.
"$S" --sequence lr-kt1 --out b --frames 4 --width 80 --height 60 --format both --seed 5 >/dev/null
cmp a/lr-kt1.raw b/lr-kt1.raw || fail "not deterministic (raw)"
cmp a/depth/0002.png b/depth/0002.png || fail "not deterministic (png)"
"$S" --sequence lr-kt1 --out c --frames 4 --width 80 --height 60 --seed 6 >/dev/null
! cmp -s a/depth/0002.png c/depth/0002.png || fail "another seed gave the same noise"
"$S" --sequence lr-kt1 --out d --frames 2 --width 80 --height 60 --seed 5 >/dev/null
cmp a/depth/0001.png d/depth/0001.png || fail "prefix differs"

# Errors: one line naming the problem, non-zero exit, nothing half-written.
expect_fail 1 "unknown sequence 'lr-kt7'" -- "$S" --sequence lr-kt7 --out e
[ ! -e e ] || fail "left e/ behind"
expect_fail 1 "a: folder exists and is not empty" -- "$S" --sequence lr-kt1 --out a --frames 2
cmp a/lr-kt1.raw b/lr-kt1.raw || fail "refused run changed a/"
expect_fail 1 "lr-kt2 has only 882 frames" -- "$S" --sequence lr-kt2 --out f --frames 900
expect_fail 2 "kfusion-synth: .*--bogus" -- "$S" --bogus
expect_fail 2 "--format" -- "$S" --sequence lr-kt1 --out g --format jpeg
echo '{"primitives": []}' > empty.json
expect_fail 1 "empty.json: needs a non-empty 'primitives' array" -- "$S" --sequence lr-kt1 --out h --scene empty.json
ls -d *.partial-* 2>/dev/null && fail "partial folder left behind"
"$S" --contact-sheet sheet.png --every 400 >/dev/null
[ "$(hdr sheet.png)" = " 8 2" ] || fail "contact sheet"
echo ok
