// The deterministic cost of a run: how often each line of the mutated files executed (counts
// the compiler inserts, read back with gcov), times what the line costs (the machine
// instructions the compiler emitted for it, from the object's line table), summed per pipeline.
// The same variant gets the same cost on any machine and under any load; no edit can remove
// the counters, since the compiler inserts them.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "kfgi/config.h"

namespace kfgi {

// Instructions per source line of the mutated files, from `objdump -d -l --inlines` of one
// object: each instruction counts for the innermost inlined frame that lies in a mutated file
// (code inlined from a header counts for the line that called it), the coverage counter
// updates themselves not at all; a line emitted in several copies (inlined into several
// callers) weighs the mean of its copies. Files are named by the paths `mutated` ends with.
// Also the (mangled) function each line's code belongs to, for lines gcov names no function
// of (inline functions never emitted out of line).
// And the call sites: the functions each line calls, inlined there (the line table's inline
// chain) or called out of line (a direct call instruction), as the object names them.
struct LineWeights {
  std::map<std::string, std::map<int, double>> weight;         // file -> line -> instructions
  std::map<std::string, std::map<int, std::string>> function;  // file -> line -> function
  std::map<std::string, std::map<int, std::set<std::string>>> calls;  // file -> line -> callees
};
LineWeights lineWeights(const std::string& objdump, const std::vector<std::string>& mutated);

// gcov's JSON (gcov --json-format --stdout) -> cost per pipeline: for every line of a mutated
// file, its execution count times its weight (1 when the line table has none), in the pipeline
// of the function gcov puts it in, or else the line table (`functions`, matched as roleOf does;
// "other" when none). A function whose config entry has pipeline `callers` (a helper that
// several pipelines call: kCallersPipeline) has its cost shared among the pipelines of the
// functions that call it, in proportion to how often each call site ran (transitively, when a
// caller is itself such a helper; "other" when no call site ran). With `lines`, also each line's
// cost (count times weight), by file and line: where the run spent its work, which a search aims
// its edits at (weights.hot).
using LineCosts = std::map<std::string, std::map<int, double>>;  // file -> line -> cost
inline constexpr const char* kCallersPipeline = "callers";
std::map<std::string, double> pipelineCosts(const std::string& gcovJson, const LineWeights& weights,
                                            const std::vector<std::string>& mutated,
                                            const std::map<std::string, FunctionRole>& functions,
                                            LineCosts* lines = nullptr);

}  // namespace kfgi
