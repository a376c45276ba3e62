// What the counted cost does not see by itself: the cache misses of each line of the mutated
// files and the work of the calls they make out of them (libm's expf, libstdc++'s sort, the
// target's prebuilt code), from a run under valgrind's callgrind with fixed caches. The same
// run gives the same numbers on any machine and under any load (a simulation, not a timer).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "kfgi/config.h"
#include "kfgi/cost.h"

namespace kfgi {

// valgrind's arguments that run a program under callgrind with the cache simulation, the fixed
// cache geometry of TargetConfig::Memory and its output in `outFile` (names and positions
// uncompressed); the program's own argv follows them.
std::vector<std::string> callgrindArgs(const TargetConfig::Memory& memory,
                                       const std::string& outFile);

// A callgrind output (callgrind.out.*) read as extra cost in instructions:
// - `lines`: for each line of a mutated file (named by the path `mutated` ends with), its first-
//   level cache misses times d1 plus its last-level misses times ll (reads and writes), and for
//   each call from it to a function outside the mutated files, everything that call executed:
//   its instructions and its misses, weighed the same;
// - `functions`: the same for code of a mutated file's function whose line lies in another
//   file (a header's code inlined there), by the function's name as callgrind gives it.
// A call out of the mutated files that comes back into them (std::function's invoker calling a
// kernel, a comparator given to std::sort) is charged only the share of its total spent outside
// them (from the call graph outside the mutated files, transitively); a malformed file is an
// Error.
struct MemoryCosts : ExtraCosts {
  double total() const;
};
MemoryCosts callgrindCosts(const std::string& callgrindOut, const std::vector<std::string>& mutated,
                           const TargetConfig::Memory& memory);

}  // namespace kfgi
