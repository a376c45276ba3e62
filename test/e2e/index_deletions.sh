# Validity of the scope rules on the real kernels: deleting any statement the rules allow to
# delete, alone, leaves a file that passes -fsyntax-only -Werror=return-type.
source "$(dirname "$0")/lib.sh"
(cd "$KFGI_SRC" && "$KFGI_BIN/kf-index" --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/k.sqlite" 2>/dev/null)
"$KFGI_BIN/kfgi-edit-sampler" k.sqlite --deletions \
  --compile "g++ -std=c++20 -fsyntax-only -Werror=return-type -I $KFGI_SRC/target-kfusion/include" > out.txt
cat out.txt
grep -qE "deletions allowed by the rules: [0-9]{3}, compile: [0-9]+ \(100.0 %\)" out.txt || fail "a deletion does not compile"
echo ok
# Literal and operator edits as the search draws them compile too (a sample: each is a compile).
"$KFGI_BIN/kfgi-edit-sampler" k.sqlite --sites --samples 40 \
  --compile "g++ -std=c++20 -fsyntax-only -Werror=return-type -I $KFGI_SRC/target-kfusion/include" > sites.txt
cat sites.txt
grep -qE "site edits: 40, compile: 40 \(100.0 %\)" sites.txt || fail "a literal or operator edit does not compile"
echo ok
