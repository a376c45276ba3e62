# bench/ate-noise.py on the shrunk kfusion config: each held-out case generated again at other
# noise seeds (the inputs really differ), the reference and a patch run on every one; the empty
# patch gains exactly nothing (p = 1, not worse); a patch that changes the trajectory gains
# something on each seed; an unknown case is refused naming it.
source "$(dirname "$0")/lib.sh"
shrunk_kfusion_config > kfusion.yaml
noise() { python3 "$KFGI_SRC/bench/ate-noise.py" --config kfusion.yaml --bin "$KFGI_BIN" --case lr-kt0 --seeds 3 "$@"; }
: > empty.patch
noise --patch empty.patch --out n > empty.out 2> empty.err || fail "empty patch: $(cat empty.err)"
cat empty.out
grep -qE '^\| lr-kt0 \| 3 \| \+0\.00 % \| \[\+0\.00, \+0\.00\] \| 1\.0000 \| no \|$' n/ate.md || fail "empty patch: $(cat n/ate.md)"
[ -f data/lr-kt0-60-s3/depth/0015.png ] || fail "seed 3's input was not generated: $(ls data)"
cmp -s data/lr-kt0-60/depth/0010.png data/lr-kt0-60-s2/depth/0010.png && fail "seed 2's depth is seed 1's"
[ "$(awk -F, 'NR > 1 { print $3 }' n/ate.csv | sort -u | wc -l)" -eq 3 ] || fail "the seeds' ATEs: $(cat n/ate.csv)"
# The raycast's large step doubled: another trajectory on every seed.
echo "literal l166d3b1cb118 1.5f" > step.patch
noise --patch step.patch --out n > step.out 2> step.err || fail "step patch: $(cat step.err)"
cat step.out
[ "$(awk -F, 'NR > 1 && $5 != 0 { n++ } END { print n + 0 }' n/ate.csv)" -eq 3 ] || fail "step patch: $(cat n/ate.csv)"
# Against a base in the reference's place (the same folder: its evaluations are cache hits):
# the patch against itself gains nothing.
noise --patch step.patch --against step.patch --out n > /dev/null 2> self.err || fail "against: $(cat self.err)"
grep -qE '^\| all \| 3 \| \+0\.00 % ' n/ate.md || fail "against itself: $(cat n/ate.md)"
expect_fail 1 "ate-noise: kfusion.yaml: no case 'nowhere'" -- python3 "$KFGI_SRC/bench/ate-noise.py" --config kfusion.yaml \
  --bin "$KFGI_BIN" --case nowhere --patch empty.patch --out bad
expect_fail 1 "ate-noise: missing.patch: no such patch file" -- python3 "$KFGI_SRC/bench/ate-noise.py" --config kfusion.yaml \
  --bin "$KFGI_BIN" --patch missing.patch --out bad
echo ok
