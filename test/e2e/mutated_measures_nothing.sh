# Nothing that measures a kfusion run is mutable. The mutated file (configs/kfusion.yaml's
# index.files: the kernels and the per-frame algorithm) reads no clock, writes no file and
# reaches nothing outside itself but the pose solve, the exponential map, the C/C++ runtime and
# KFusion::timed (which times a kernel only for --kernel-timings, not for the pipelines). Edits
# take their ingredients from the mutated file alone, so no edit can bring a clock, the
# pipeline timers, the metrics or the ATE into it: an edit changes what is reported only
# through the work the kernels do.
source "$(dirname "$0")/lib.sh"
cfg="$KFGI_SRC/configs/kfusion.yaml"
files=$(grep -E '^  files:' "$cfg")
[ "$files" = "  files: [target-kfusion/src/kernels.cpp]" ] || fail "mutated files changed ($files): update this test"
src="$KFGI_SRC/target-kfusion/src/kernels.cpp"
g++ -std=c++20 -O3 -DNDEBUG -I"$KFGI_SRC/target-kfusion/include" -c "$src" -o kernels.o
nm -u -C kernels.o | awk '{ $1 = ""; sub(/^ /, ""); print }' | sort -u > undefined.txt
allowed='^(_Unwind_Resume|__gxx_personality_v0|__cxa_.*|vtable for __cxxabiv1::.*|operator (new|delete).*|mem(move|cpy|set)|(exp|sqrt|fmin|fmax|floor|fabs|ceil|round|pow|log)f?|std::__throw_[a-z_]+\(char const\*\)|std::__throw_bad_function_call\(\)|kfusion::exponentialMap\(float const\*\)|kfusion::solveNormalEquations\(float const\*, float\*\)|kfusion::KFusion::timed\(char const\*, std::function<void \(\)> const&\))$'
if grep -vE "$allowed" undefined.txt > outside.txt; then
  fail "the mutated file reaches outside itself: $(tr '\n' ';' < outside.txt)"
fi
# The measuring members of KFusion appear nowhere in it, so no ingredient can carry them.
for name in clock_ kernelClock_ kernelSink_ setClock setKernelTimer processFrame; do
  ! grep -qw "$name" "$src" || fail "kernels.cpp names $name, which measures"
done
# And the timers are where processFrame reads them, outside.
grep -q "seconds\[kTracking\] += t2 - t1" "$KFGI_SRC/target-kfusion/src/pipeline.cpp" || fail "pipeline timers moved"
# The check above can fail: a clock in the mutated file is caught.
sed 's|^bool KFusion::trackFrame(unsigned frame) {|&\n  (void)std::chrono::steady_clock::now();|' "$src" > clocked.cpp
sed -i 's|#include <cstring>|&\n#include <chrono>|' clocked.cpp
g++ -std=c++20 -O3 -DNDEBUG -I"$KFGI_SRC/target-kfusion/include" -c clocked.cpp -o clocked.o
nm -u -C clocked.o | awk '{ $1 = ""; sub(/^ /, ""); print }' | grep -vE "$allowed" | grep -q chrono \
  || fail "a clock in the mutated file went unnoticed"
echo ok
