# Validity of the scope rules on the real kernels: deleting any statement the rules allow to
# delete, alone, leaves a file that passes -fsyntax-only -Werror=return-type.
source "$(dirname "$0")/lib.sh"
(cd "$KFGI_SRC" && "$KFGI_BIN/kf-index" --config configs/kfusion.yaml -p "$KFGI_BIN/.." --db "$KFGI_TMP/k.sqlite" 2>/dev/null)
# Every variant differs from kernels.cpp only inside function bodies, so its #include lines are
# the file's own: they go into one precompiled header, built once and force-included into each
# check (the file's own includes are then no-ops behind their guards). A compile is ~2.5x faster.
grep '^#include' "$KFGI_SRC/target-kfusion/src/kernels.cpp" > kernels-includes.h
g++ -std=c++20 -Werror=return-type -I "$KFGI_SRC/target-kfusion/include" -x c++-header kernels-includes.h \
  -o kernels-includes.h.gch || fail "the precompiled header of kernels.cpp's includes"
CHECK="g++ -std=c++20 -fsyntax-only -Werror=return-type -Winvalid-pch -I $KFGI_SRC/target-kfusion/include -include $KFGI_TMP/kernels-includes.h"
"$KFGI_BIN/kfgi-edit-sampler" k.sqlite --deletions --compile "$CHECK" > out.txt
cat out.txt
grep -qE "deletions allowed by the rules: [0-9]{3}, compile: [0-9]+ \(100.0 %\)" out.txt || fail "a deletion does not compile"
echo ok
# Literal and operator edits as the search draws them compile too (a sample: each is a compile).
"$KFGI_BIN/kfgi-edit-sampler" k.sqlite --sites --samples 40 --compile "$CHECK" > sites.txt
cat sites.txt
grep -qE "site edits: 40, compile: 40 \(100.0 %\)" sites.txt || fail "a literal or operator edit does not compile"
echo ok
