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

// The mutated file `path` is (the entry of `mutated` it ends with, after a '/'), or "".
std::string mutatedFile(const std::string& path, const std::vector<std::string>& mutated);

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
// `weights` (the config's evaluation.instruction_weights) say what one instruction weighs
// (instructionWeight); by default each weighs 1, so a line weighs its instructions.
LineWeights lineWeights(const std::string& objdump, const std::vector<std::string>& mutated,
                        const TargetConfig::InstructionWeights& weights = {});

// What one instruction of objdump's AT&T text ("vdivss %xmm1,%xmm0,%xmm0", "movss
// 0x4(%rax,%rdx,4),%xmm0") weighs: `divide` for a division or square root (div, idiv, the SSE,
// AVX and x87 forms), `memory` for one whose operand is memory at a computed address (a base
// register other than %rsp and %rip: not a spill, not a constant; lea, nop and prefetch touch
// none), the larger of the two when both hold, else 1.
double instructionWeight(const std::string& insn, const TargetConfig::InstructionWeights& weights);

// gcov's JSON (gcov --json-format --stdout) -> cost per pipeline: for every line of a mutated
// file, its execution count times its weight (1 when the line table has none), in the pipeline
// of the function gcov puts it in, or else the line table (`functions`, matched as roleOf does;
// "other" when none). A function whose config entry has pipeline `callers` (a helper that
// several pipelines call: kCallersPipeline) has its cost shared among the pipelines of the
// functions that call it, in proportion to how often each call site ran (transitively, when a
// caller is itself such a helper; "other" when no call site ran). With `lines`, also each line's
// cost (count times weight), by file and line: where the run spent its work, which a search aims
// its edits at (weights.hot). With `extra` (a line's cost beyond its instructions: its cache
// misses and library calls, memory.h), each line's extra adds to its cost, in the pipeline of its
// function, and each function's extra to that function's.
using LineCosts = std::map<std::string, std::map<int, double>>;  // file -> line -> cost
inline constexpr const char* kCallersPipeline = "callers";
struct ExtraCosts {
  LineCosts lines;                          // file -> line -> cost
  std::map<std::string, double> functions;  // function -> cost at no line of a mutated file
};
// The calibrated form of an extra cost (memory: reference): each original line's extra per
// execution, and the line maps of the files a variant changed (extraFromRates).
struct LineRates {
  const LineCosts& perExecution;
  const std::map<std::string, std::vector<int>>& lineMaps;
};
std::map<std::string, double> pipelineCosts(const std::string& gcovJson, const LineWeights& weights,
                                            const std::vector<std::string>& mutated,
                                            const std::map<std::string, FunctionRole>& functions,
                                            LineCosts* lines = nullptr,
                                            const ExtraCosts* extra = nullptr,
                                            const LineRates* rates = nullptr);

// A calibration run's extra cost (its cache simulation) per execution of each line: a line's
// extra over its count; a function's extra (code at no line of a mutated file) and that of a
// line gcov never saw run spread over the function's lines that ran, in proportion to their
// counted cost (count times weight), then over their counts.
LineCosts extraPerExecution(const std::string& gcovJson, const LineWeights& weights,
                            const std::vector<std::string>& mutated, const ExtraCosts& extra);
// A native run's extra cost from those rates: each line's count times the rate of the line it
// stands for in the calibrated program (`lineMaps[file][line]`, lineMap's; a file without one is
// unchanged; 0 stands for no line, whose extra is then none).
ExtraCosts extraFromRates(const std::string& gcovJson, const std::vector<std::string>& mutated,
                          const LineCosts& rates,
                          const std::map<std::string, std::vector<int>>& lineMaps);

}  // namespace kfgi
