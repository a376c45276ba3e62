// lib/eval: costs from counts, gains, the metrics and evaluation JSON, the worker command line,
// the safety flags, the sandbox's word on a timeout.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "kfgi/config.h"
#include "kfgi/cost.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/executor.h"
#include "kfgi/memory.h"
#include "kfgi/sandbox.h"

using namespace kfgi;

// The worker protocol is written and read in one place: what an executor runs is what a worker
// reads back, and a wrong command line is refused naming the argument.
TEST(WorkerCommand, ArgumentsReadBackAndBadOnesRefused) {
  const kfgi::WorkerCommand w{
      "/bin/kf-eval", "/t/target.yaml", "/t/db.sqlite", {"a", "b"}, 3, true};
  const std::vector<std::string> args = w.toArgs({"/t/1.patch", "/t/2.patch"});
  ASSERT_GE(args.size(), 2u);
  EXPECT_EQ(args[0], "/bin/kf-eval");
  EXPECT_EQ(args[1], "--worker");
  const kfgi::WorkerJob job = kfgi::workerJobFromArgs({args.begin() + 2, args.end()});
  EXPECT_EQ(job.command.config, w.config);
  EXPECT_EQ(job.command.db, w.db);
  EXPECT_EQ(job.command.cases, w.cases);
  EXPECT_EQ(job.command.jobs, 3);
  EXPECT_TRUE(job.command.keep);
  EXPECT_EQ(job.patchFiles, (std::vector<std::string>{"/t/1.patch", "/t/2.patch"}));
  const auto refused = [](const std::vector<std::string>& a, const std::string& says) {
    try {
      kfgi::workerJobFromArgs(a);
      ADD_FAILURE() << "accepted: " << says;
    } catch (const kfgi::Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({"--config", "c", "--db", "d", "--bogus"}, "unknown argument '--bogus'");
  refused({"--config", "c", "--db"}, "--db needs a value");
  refused({"--config", "c", "--db", "d", "--jobs", "x"}, "--jobs 'x': not a count");
  refused({"--config", "c"}, "needs --config and --db");
}

// Line weights from objdump -d -l --inlines: header code counts for the mutated line that
// inlined it, counter updates not at all, a line in two copies weighs the mean of them.
TEST(Cost, LineWeightsAndPipelineCosts) {
  const std::string objdump =
      "0000000000000000 <_Z1fv>:\n"
      "_Z1fv():\n"
      "/ws/src/k.cpp:10\n"
      "       0:\tpush   %r12\n"
      "       2:\tpxor   %xmm2,%xmm2\n"
      "       6:\taddq   $0x1,0x0(%rip)        # e <_Z1fv+0xe>\n"
      "_ZSt5floorf():\n"
      "/usr/include/c++/12/cmath:261\n"
      "inlined by /ws/src/k.cpp:11 (_Z1fv)\n"
      "      20:\tmovss  0x0(%rip),%xmm5\n"
      "inlined by /ws/src/k.cpp:11 (_Z1fv)\n"
      "      28:\troundss $0x9,%xmm0,%xmm0\n"
      "/ws/src/k.cpp:20 (discriminator 3)\n"
      "      30:\tmov    %rax,%r9\n"
      "0000000000000040 <_Z1gv>:\n"
      "/ws/src/k.cpp:20\n"
      "      40:\tmov    %rax,%r9\n"
      "      43:\tmov    %rax,%r9\n"
      "      46:\tmov    %rax,%r9\n"
      "_Z10voxelIndexv():\n"
      "/ws/src/k.cpp:29\n"
      "inlined by /ws/src/k.cpp:21 (_Z1gv)\n"
      "      50:\tmov    %rax,%r9\n";
  const LineWeights w = lineWeights(objdump, {"src/k.cpp"});
  ASSERT_EQ(w.weight.count("src/k.cpp"), 1u);
  const auto& k = w.weight.at("src/k.cpp");
  EXPECT_EQ(k.at(10), 2);  // push, pxor; not the counter update
  EXPECT_EQ(k.at(11), 2);  // floorf's two instructions, inlined at line 11
  EXPECT_EQ(k.at(20), 2);  // one in f, three in g: the mean of two copies
  EXPECT_EQ(w.function.at("src/k.cpp").at(11), "_Z1fv");  // the call site's function
  const std::string gcov = R"J({"files": [
    {"file": "/usr/include/c++/12/cmath", "functions": [], "lines": [{"line_number": 261, "count": 99}]},
    {"file": "/ws/src/k.cpp",
     "functions": [{"name": "_Z1fv", "demangled_name": "ns::(anonymous namespace)::f()"},
                   {"name": "_Z1gv", "demangled_name": "g(int, float)"}],
     "lines": [{"line_number": 10, "count": 5, "function_name": "_Z1fv"},
               {"line_number": 11, "count": 5, "function_name": "_Z1fv"},
               {"line_number": 12, "count": 7, "function_name": "_Z1fv"},
               {"line_number": 20, "count": 3, "function_name": "_Z1gv"},
               {"line_number": 21, "count": 0, "function_name": "_Z1gv"},
               {"line_number": 29, "count": 6},
               {"line_number": 30, "count": 4, "function_name": "_Z1hv"}]}]})J";
  const std::map<std::string, FunctionRole> roles = {
      {"f", {"f", "tracking"}}, {"g", {"g", "raycasting"}}, {"voxelIndex", {"v", "integration"}}};
  const auto cost = pipelineCosts(gcov, w, {"src/k.cpp"}, roles);
  EXPECT_EQ(cost.at("tracking"), 5 * 2 + 5 * 2 + 7 * 1);  // line 12 has no instructions: weight 1
  EXPECT_EQ(cost.at("raycasting"), 3 * 2);
  EXPECT_EQ(cost.at("other"), 4);  // a function the config does not name
  // An inline function never emitted alone: gcov names none, the line table does.
  EXPECT_EQ(cost.at("integration"), 6);
  EXPECT_EQ(cost.size(), 4u);  // the header's own lines are not counted
  EXPECT_THROW(pipelineCosts("{", w, {"src/k.cpp"}, roles), Error);
  // Each line's cost, for the search's hot draws: count times weight, by file and line.
  LineCosts lines;
  pipelineCosts(gcov, w, {"src/k.cpp"}, roles, &lines);
  EXPECT_EQ(lines.at("src/k.cpp").at(10), 5 * 2);
  EXPECT_EQ(lines.at("src/k.cpp").at(12), 7);
  EXPECT_EQ(lines.at("src/k.cpp").count(21), 0u);  // never ran
  EXPECT_EQ(lines.count("/usr/include/c++/12/cmath"), 0u);
  // They travel in a reference run's metrics JSON.
  CaseMetrics m;
  m.lines = lines;
  EXPECT_EQ(metricsFromJson(metricsToJson(m)).lines, lines);
}

// A helper that several pipelines call (pipeline: callers) is paid for by its callers, in
// proportion to how often each call site ran: inlined into f (the line table's chain) and
// called out of line from g (a direct call; a relocation's "<sym+0x48>" is no call site).
TEST(Cost, HelpersAreChargedToTheirCallersPipelines) {
  const std::string objdump =
      "0000000000000000 <_Z1fv>:\n"
      "_Z1fv():\n"
      "/ws/k.cpp:10\n"
      "       0:\tmov    %rax,%r9\n"
      "_Z1hv():\n"
      "/ws/k.cpp:30\n"
      "inlined by /ws/k.cpp:11 (_Z1fv)\n"
      "       3:\tmov    %rax,%r9\n"
      "0000000000000010 <_Z1gv>:\n"
      "_Z1gv():\n"
      "/ws/k.cpp:20\n"
      "      10:\tmov    %rax,%r9\n"
      "/ws/k.cpp:21\n"
      "      13:\tcall   40 <_Z1hv>\n"
      "      18:\tcall   58 <_Z1gv+0x48>\n"
      "0000000000000040 <_Z1hv>:\n"
      "_Z1hv():\n"
      "/ws/k.cpp:30\n"
      "      40:\tmov    %rax,%r9\n"
      "0000000000000050 <_Z1uv>:\n"
      "_Z1uv():\n"
      "/ws/k.cpp:40\n"
      "      50:\tmov    %rax,%r9\n";
  const LineWeights w = lineWeights(objdump, {"k.cpp"});
  EXPECT_EQ(w.calls.at("k.cpp").at(11), std::set<std::string>{"_Z1hv"});
  EXPECT_EQ(w.calls.at("k.cpp").at(21), std::set<std::string>{"_Z1hv"});
  const std::string gcov = R"J({"files": [{"file": "/ws/k.cpp", "functions": [],
     "lines": [{"line_number": 10, "count": 1, "function_name": "_Z1fv"},
               {"line_number": 11, "count": 3, "function_name": "_Z1fv"},
               {"line_number": 20, "count": 1, "function_name": "_Z1gv"},
               {"line_number": 21, "count": 1, "function_name": "_Z1gv"},
               {"line_number": 30, "count": 4, "function_name": "_Z1hv"},
               {"line_number": 40, "count": 2, "function_name": "_Z1uv"}]}]})J";
  const std::map<std::string, FunctionRole> roles = {{"f", {"f", "tracking"}},
                                                     {"g", {"g", "raycasting"}},
                                                     {"h", {"helpers", kCallersPipeline}},
                                                     {"u", {"helpers", kCallersPipeline}}};
  const auto cost = pipelineCosts(gcov, w, {"k.cpp"}, roles);
  // f: 1 + 3 of its own, 3 of h's 4 calls; g: 1 + 1 x 2 instructions, 1 of h's calls; h's
  // line weighs the mean of its two copies (1). u is called from nowhere that ran: other.
  EXPECT_EQ(cost.at("tracking"), 1 + 3 + 3);
  EXPECT_EQ(cost.at("raycasting"), 1 + 2 + 1);
  EXPECT_EQ(cost.at("other"), 2);
  EXPECT_EQ(cost.count(kCallersPipeline), 0u);
  EXPECT_EQ(cost.size(), 3u);
}

// Templates: gcov names a member template's instantiation with its class's and its own template
// arguments and its return type; debug information names an inlined function without its scope.
// Both find the config's entry ("Tree::search"; "Cloud::get" for "get" alone, unless two entries
// of different pipelines end in it).
TEST(Cost, TemplateAndUnqualifiedFunctionNames) {
  const std::string objdump =
      "0000000000000000 <_ZNK2ns4TreeINS_12_GLOBAL__N_15CloudELi3EE6searchINS_3SetEEEbRT_>:\n"
      "get():\n"
      "/ws/t.h:5\n"
      "inlined by /ws/t.h:12 (_ZNK2ns4TreeINS_12_GLOBAL__N_15CloudELi3EE6searchINS_3SetEEEbRT_)\n"
      "       0:\tmov    %rax,%r9\n"
      "init():\n"
      "/ws/t.h:7\n"
      "inlined by /ws/t.h:12 (_ZNK2ns4TreeINS_12_GLOBAL__N_15CloudELi3EE6searchINS_3SetEEEbRT_)\n"
      "       3:\tmov    %rax,%r9\n";
  const LineWeights w = lineWeights(objdump, {"t.h"});
  const std::string gcov = R"J({"files": [{"file": "/ws/t.h", "functions": [],
     "lines": [{"line_number": 12, "count": 2, "function_name": "_ZNK2ns4TreeINS_12_GLOBAL__N_15CloudELi3EE6searchINS_3SetEEEbRT_"},
               {"line_number": 5, "count": 3}, {"line_number": 7, "count": 5}]}]})J";
  const std::map<std::string, FunctionRole> roles = {{"Tree::search", {"search", "query"}},
                                                     {"Cloud::get", {"get", "data"}},
                                                     {"Set::init", {"i", "query"}},
                                                     {"Tree::init", {"i", "build"}}};
  const auto cost = pipelineCosts(gcov, w, {"t.h"}, roles);
  EXPECT_EQ(cost.at("query"), 2);
  EXPECT_EQ(cost.at("data"), 3);
  EXPECT_EQ(cost.at("other"), 5);  // "init": two entries, two pipelines
  EXPECT_EQ(cost.size(), 3u);
}

// A gain is positive when the variant is better: lower than the reference for a cost or an
// error, higher for a score (an accuracy objective with better: higher).
// evaluation.instruction_weights: a division or square root weighs `divide`, an instruction that
// touches memory at a computed address `memory`; spills, constants, lea, nop and counter-free
// code weigh 1; by default every instruction weighs 1.
TEST(Cost, InstructionWeightsByKind) {
  const TargetConfig::InstructionWeights w{3, 10};
  EXPECT_EQ(instructionWeight("vdivss %xmm1,%xmm0,%xmm0", w), 10);
  EXPECT_EQ(instructionWeight("sqrtss %xmm1,%xmm0", w), 10);
  EXPECT_EQ(instructionWeight("idiv   %ecx", w), 10);
  EXPECT_EQ(instructionWeight("fdivrp %st,%st(1)", w), 10);
  EXPECT_EQ(instructionWeight("divss  0x4(%rax),%xmm0", w), 10);  // both: the larger
  EXPECT_EQ(instructionWeight("movss  0x4(%rax,%rdx,4),%xmm0", w), 3);
  EXPECT_EQ(instructionWeight("movw   %ax,(%rdi)", w), 3);
  EXPECT_EQ(instructionWeight("rep stos %rax,%es:(%rdi)", w), 3);
  EXPECT_EQ(instructionWeight("movss  0x10(%rsp),%xmm0", w), 1);  // a spill
  EXPECT_EQ(instructionWeight("movss  0x0(%rip),%xmm5        # 28 <_Z1fv+0x28>", w), 1);
  EXPECT_EQ(instructionWeight("lea    0x1(%rax,%rdx,1),%rcx", w), 1);
  EXPECT_EQ(instructionWeight("nopw   0x0(%rax,%rax,1)", w), 1);
  EXPECT_EQ(instructionWeight("rsqrtss %xmm0,%xmm1", w), 1);  // the fast estimate
  EXPECT_EQ(instructionWeight("mulss  %xmm1,%xmm0", w), 1);
  EXPECT_EQ(instructionWeight("vdivss %xmm1,%xmm0,%xmm0", {}), 1);
  const std::string objdump =
      "0000000000000000 <_Z1fv>:\n"
      "/ws/k.cpp:10\n"
      "       0:\tmovss  (%rdi,%rax,4),%xmm0\n"
      "       5:\tdivss  %xmm1,%xmm0\n"
      "       9:\taddq   $0x1,0x0(%rip)        # e <_Z1fv+0xe>\n"
      "      11:\tmulss  %xmm1,%xmm0\n";
  EXPECT_EQ(lineWeights(objdump, {"k.cpp"}).weight.at("k.cpp").at(10), 3);
  EXPECT_EQ(lineWeights(objdump, {"k.cpp"}, w).weight.at("k.cpp").at(10), 3 + 10 + 1);
}

// The line table the counted build makes puts each instruction on a line of the file it came
// from: compiled with the engine's counted flags, no instruction of the standard headers lands
// on a line of the mutated file (a 12-line file here; std::function's inline code sits at lines
// 150 to 300 of its header, where GCC 12's DWARF 5 and objdump 2.40 used to put it in ours).
TEST(Cost, CountedLineTableKeepsHeaderCodeOutOfTheMutatedFile) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("kfgi-lines-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string source = (dir / "t.cpp").string(), object = (dir / "t.o").string();
  std::ofstream(source) << "#include <functional>\n"
                           "static int g;\n"
                           "static void timed(const std::function<void()>& f) { f(); }\n"
                           "void step(int n) {\n"
                           "  for (int i = 0; i < n; ++i) {\n"
                           "    timed([&] { g += i; });\n"
                           "    timed([&] { g ^= i * 3; });\n"
                           "  }\n"
                           "}\n"
                           "int value() { return g; }\n"
                           "int twice() { return 2 * g; }\n"
                           "int thrice() { return 3 * g; }\n";
  std::string compile = "g++ -std=c++20 -O2 -c " + source + " -o " + object;
  for (const auto& f : countedBuildFlags()) compile += " " + f;
  ASSERT_EQ(std::system(compile.c_str()), 0) << compile;
  const std::string dump = (dir / "t.dump").string();
  ASSERT_EQ(
      std::system(("objdump -d -l --inlines --no-show-raw-insn " + object + " > " + dump).c_str()),
      0);
  std::ifstream in(dump);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const LineWeights w = lineWeights(text, {"t.cpp"});
  ASSERT_EQ(w.weight.count("t.cpp"), 1u) << text.substr(0, 2000);
  for (const auto& [line, weight] : w.weight.at("t.cpp"))
    EXPECT_LE(line, 12) << "an instruction of another file on line " << line << " of t.cpp";
  std::filesystem::remove_all(dir);
}

// The cache simulation's output read as extra cost: a mutated line's own misses (its
// instructions are counted already), a call out of the mutated files whole (instructions and
// misses), a header's code inlined into a mutated function by the function; calls into a
// mutated file and lines elsewhere not at all.
TEST(Memory, CallgrindCostsByLineAndCall) {
  const std::string out =
      "# callgrind format\n"
      "version: 1\n"
      "positions: line\n"
      "events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw\n"
      "summary: 1000\n"
      "ob=/ws/target\n"
      "fl=/ws/src/k.cpp\n"
      "fn=walk(int)\n"
      "8 400 100 0 0 16 0 0 2\n"  // 16 D1 misses, 2 LL misses
      "8 4 1\n"                   // no misses: nothing
      "fi=/usr/include/c++/12/bits/stl_vector.h\n"
      "1126 10 5 0 0 3\n"  // inlined header code: 3 D1 misses, by the function
      "fe=/ws/src/k.cpp\n"
      "cob=/usr/lib/x86_64-linux-gnu/libm.so.6\n"
      "cfi=./math/e_expf.c\n"
      "cfn=__expf_fma\n"
      "calls=100 67\n"
      "9 2900 800 0 0 1 0 0 1\n"  // exp's 2900 instructions and its misses
      "cfn=helper(int)\n"
      "calls=5 30\n"
      "9 500 10 0 0 4\n"  // a call into the mutated file: its own lines count it
      "fn=helper(int)\n"
      "30 50 10 0 0 1\n"
      "fl=/usr/src/other.cpp\n"
      "fn=(below main)\n"
      "3 10 10 0 0 7 0 0 7\n";  // not a mutated file
  TargetConfig::Memory memory;
  memory.d1Miss = 10;
  memory.llMiss = 100;
  const MemoryCosts c = callgrindCosts(out, {"src/k.cpp"}, memory);
  const auto& k = c.lines.at("src/k.cpp");
  EXPECT_DOUBLE_EQ(k.at(8), 16 * 10 + 2 * 100);
  EXPECT_DOUBLE_EQ(k.at(9), 2900 + 1 * 10 + 1 * 100);
  EXPECT_DOUBLE_EQ(k.at(30), 10);
  EXPECT_EQ(k.size(), 3u);
  EXPECT_EQ(c.lines.size(), 1u);
  EXPECT_DOUBLE_EQ(c.functions.at("walk(int)"), 30);
  EXPECT_DOUBLE_EQ(c.total(), 360 + 3010 + 10 + 30);
  // Added to the pipelines beside the counts: a line's extra in its function's pipeline.
  const std::string gcov = R"J({"files": [{"file": "/ws/src/k.cpp", "functions": [],
     "lines": [{"line_number": 8, "count": 4, "function_name": "_Z4walki"},
               {"line_number": 9, "count": 1, "function_name": "_Z4walki"},
               {"line_number": 30, "count": 5, "function_name": "_Z6helperi"}]}]})J";
  const std::map<std::string, FunctionRole> roles = {{"walk", {"walk", "walk"}},
                                                     {"helper", {"helper", "help"}}};
  LineCosts lines;
  const auto cost = pipelineCosts(gcov, {}, {"src/k.cpp"}, roles, &lines, &c);
  EXPECT_DOUBLE_EQ(cost.at("walk"), 4 + 1 + 360 + 3010 + 30);  // weight 1 per line, no objdump
  EXPECT_DOUBLE_EQ(cost.at("help"), 5 + 10);
  EXPECT_DOUBLE_EQ(lines.at("src/k.cpp").at(9), 1 + 3010);
  // A call out of the mutated files that comes back into them (std::function's invoker calling
  // the kernel): only the part spent outside is charged. The invoker spends 100 itself and
  // calls kernel (in k.cpp) for 900: the call site pays 100 of its 1000.
  const std::string invoke =
      "events: Ir D1mr\n"
      "fl=/ws/src/k.cpp\n"
      "fn=frame()\n"
      "cfi=/usr/include/c++/12/bits/std_function.h\n"
      "cfn=std::_Function_handler::_M_invoke\n"
      "calls=1 10\n"
      "40 1000\n"
      "fn=kernel()\n"
      "50 900\n"
      "fl=/usr/include/c++/12/bits/std_function.h\n"
      "fn=std::_Function_handler::_M_invoke\n"
      "10 100\n"
      "cfi=/ws/src/k.cpp\n"
      "cfn=kernel()\n"
      "calls=1 50\n"
      "11 900\n";
  const MemoryCosts back = callgrindCosts(invoke, {"src/k.cpp"}, memory);
  EXPECT_DOUBLE_EQ(back.lines.at("src/k.cpp").at(40), 100);
  EXPECT_EQ(back.lines.at("src/k.cpp").count(50), 0u);  // kernel's own instructions: counted
  // Not a callgrind file, or one compressed: refused.
  EXPECT_THROW(callgrindCosts("fn=f\n8 1\n", {"src/k.cpp"}, memory), Error);
  EXPECT_THROW(
      callgrindCosts("events: Ir\nfl=(1) /ws/src/k.cpp\nfn=(2) f\n+2 1\n", {"src/k.cpp"}, memory),
      Error);
}

// Calibrated once on the original: a line's extra per execution, a function's spread over its
// lines by their counted cost; a variant's extra is its counts times the rates of the lines its
// lines stand for.
TEST(Memory, RatesPerExecutionAndTheirUseOnAVariant) {
  const std::string calibration = R"J({"files": [{"file": "/ws/src/k.cpp", "functions": [],
     "lines": [{"line_number": 8, "count": 4, "function_name": "_Z4walki"},
               {"line_number": 9, "count": 2, "function_name": "_Z4walki"}]}]})J";
  LineWeights w;
  w.weight["src/k.cpp"] = {{8, 3}, {9, 1}};
  ExtraCosts extra;
  extra.lines["src/k.cpp"][8] = 40;
  extra.functions["walk(int)"] = 70;  // over 4 x 3 + 2 x 1 = 14 of counted cost
  const LineCosts rates = extraPerExecution(calibration, w, {"src/k.cpp"}, extra);
  EXPECT_DOUBLE_EQ(rates.at("src/k.cpp").at(8), 40.0 / 4 + 70.0 * 3 / 14);
  EXPECT_DOUBLE_EQ(rates.at("src/k.cpp").at(9), 70.0 * 1 / 14);
  // A variant: a new line 1 on top (lines 9 and 10 are the old 8 and 9), line 8 runs twice as
  // often, line 9 not at all.
  const std::string variant = R"J({"files": [{"file": "/ws/src/k.cpp", "functions": [],
     "lines": [{"line_number": 1, "count": 5}, {"line_number": 9, "count": 8},
               {"line_number": 10, "count": 0}]}]})J";
  const ExtraCosts v = extraFromRates(variant, {"src/k.cpp"}, rates,
                                      {{"src/k.cpp", {0, 0, 0, 0, 0, 0, 0, 0, 0, 8, 9}}});
  EXPECT_DOUBLE_EQ(v.lines.at("src/k.cpp").at(9), 8 * rates.at("src/k.cpp").at(8));
  EXPECT_EQ(v.lines.at("src/k.cpp").size(), 1u);  // line 1 stands for nothing, line 10 never ran
}

TEST(Gain, LowerOrHigherIsBetter) {
  EXPECT_DOUBLE_EQ(gain(2, 1), 50);
  EXPECT_DOUBLE_EQ(gain(2, 3), -50);
  EXPECT_DOUBLE_EQ(gain(2, 3, true), 50);
  EXPECT_DOUBLE_EQ(gain(-2, -1, true), 50);  // closer to zero from below is higher
  EXPECT_DOUBLE_EQ(gain(0, 0, true), 0);
  EXPECT_DOUBLE_EQ(gain(0, 1, true), 100);
  EXPECT_DOUBLE_EQ(gain(0, -1, true), -100);
  CaseMetrics ref, var;
  ref.accuracy = 4;
  var.accuracy = 5;
  EXPECT_DOUBLE_EQ(gains(ref, var, "c", false).accuracy, -25);
  EXPECT_DOUBLE_EQ(gains(ref, var, "c", true).accuracy, 25);
}

// Metrics read back from the database: JSON of the wrong shape is an Error; the frames and
// tracked that databases from before the engine dropped them keep are not read.
TEST(MetricsJson, RefusesWrongShapesAndSkipsOlderKeys) {
  const CaseMetrics m = metricsFromJson(
      R"({"frames": 60, "tracked": 58, "accuracy": 0.01, "pipelines": {"a": 1.5}})");
  EXPECT_EQ(m.accuracy, 0.01);
  EXPECT_EQ(m.pipelines.at("a"), 1.5);
  EXPECT_EQ(metricsToJson(m), R"({"accuracy":0.01,"pipelines":{"a":1.5}})");
  for (const char* bad : {R"([1, 2])", R"({"pipelines": {"a": "x"}})", "{", ""}) {
    EXPECT_THROW(metricsFromJson(bad), Error) << bad;
  }
  EXPECT_THROW(
      evaluationFromJson(
          R"({"outcome": "ok", "cases": [{"outcome": "ok", "metrics": {"pipelines": 3}}]})"),
      Error);
  EXPECT_THROW(evaluationFromJson("[]"), Error);
}

// An evaluation's outcomes travel between kf-eval workers and kf-search, and into the run folder,
// as their words: each one reads back as itself, and a word that names no outcome is refused.
TEST(EvaluationJson, OutcomesTravelAsTheirWords) {
  std::set<std::string> words;
  for (int k = 0; k <= static_cast<int>(Outcome::BadOutput); ++k) {
    const auto o = static_cast<Outcome>(k);
    words.insert(toString(o));
    EXPECT_EQ(outcomeNamed(toString(o)), o) << toString(o);
  }
  EXPECT_EQ(words.size(), 9u);
  EXPECT_EQ(toString(Outcome::BuildFailed), "build_failed");
  // What databases from before the valid rule was the only one stored for it reads as not_valid.
  EXPECT_EQ(outcomeNamed("too_many_untracked"), Outcome::NotValid);
  EXPECT_FALSE(outcomeNamed("OK"));
  Evaluation e;
  e.hash = "abc";
  e.outcome = Outcome::WrongOutput;
  e.cases.push_back({"c1", Outcome::Ok, "", "", {}, 1, 0, false});
  e.cases.push_back({"c2", Outcome::WrongOutput, "differs", "", {}, 1, 0, false});
  const std::string text = evaluationToJson(e);
  EXPECT_NE(text.find(R"("outcome":"wrong_output")"), std::string::npos) << text;
  const Evaluation back = evaluationFromJson(text);
  EXPECT_EQ(back.outcome, Outcome::WrongOutput);
  ASSERT_EQ(back.cases.size(), 2u);
  EXPECT_EQ(back.cases[0].outcome, Outcome::Ok);
  EXPECT_EQ(back.cases[1].outcome, Outcome::WrongOutput);
  try {
    evaluationFromJson(R"({"variant": "abc", "outcome": "meh"})");
    ADD_FAILURE() << "an unknown outcome was read";
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("evaluation JSON of abc: unknown outcome 'meh'"),
              std::string::npos)
        << x.what();
  }
}

// The engine's safety flags go by the compiler's name; an unknown compiler gets none.
TEST(SafetyFlags, ByCompilerName) {
  auto has = [](const std::vector<std::string>& v, const std::string& f) {
    return std::find(v.begin(), v.end(), f) != v.end();
  };
  EXPECT_TRUE(has(safetyFlags("g++"), "-Werror=return-type"));
  EXPECT_TRUE(has(safetyFlags("/usr/bin/g++-12"), "-Werror=aggressive-loop-optimizations"));
  EXPECT_TRUE(has(safetyFlags("clang++-19"), "-Werror=division-by-zero"));
  EXPECT_FALSE(has(safetyFlags("clang++-19"), "-Werror=div-by-zero"));
  EXPECT_TRUE(has(safetyFlags("/usr/bin/c++"), "-Werror=uninitialized"));
  EXPECT_FALSE(
      has(safetyFlags("c++"), "-Werror=div-by-zero"));  // g++ or clang: only what both accept
  EXPECT_TRUE(safetyFlags("nvcc").empty());
}

// A timeout is the variant's own only when the variant had the CPU: a busy loop killed at its
// timeout used it, a sleeping program did not wait for it, and both are timeouts; a busy loop
// that spent its time waiting behind other work on a loaded machine was starved, and a timeout
// stored for it would poison the cache with the machine's load.
namespace {
SandboxResult runFor(const std::vector<std::string>& argv, double timeout) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("kfgi-starve-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  SandboxLimits limits;
  limits.timeoutSeconds = timeout;
  const SandboxResult r = runSandboxed(argv, dir.string(), limits);
  std::filesystem::remove_all(dir);
  return r;
}
// This process pinned to CPU 0 (false when it cannot be), and a busy loop forked beside it there.
bool pinToCpu0() {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(0, &one);
  return sched_setaffinity(0, sizeof one, &one) == 0;
}
pid_t forkBusyLoop() {
  const pid_t p = fork();
  if (p == 0) {
    volatile unsigned long spin = 0;
    for (;;) spin = spin + 1;
  }
  return p;
}
}  // namespace

TEST(Sandbox, TimeoutsOfBusyAndSleepingProgramsAreTheirOwn) {
  const SandboxResult busy = runFor({"/bin/sh", "-c", "while :; do :; done"}, 1.0);
  ASSERT_EQ(busy.end, SandboxResult::End::TimedOut);
  ASSERT_TRUE(busy.usageKnown);
  const SandboxResult sleeping = runFor({"/bin/sleep", "30"}, 1.0);
  ASSERT_EQ(sleeping.end, SandboxResult::End::TimedOut);
  ASSERT_TRUE(sleeping.usageKnown);
  EXPECT_LT(sleeping.cpuSeconds, 0.2);
  EXPECT_FALSE(sleeping.runnable);
  EXPECT_FALSE(starvedByLoad(sleeping, 1.0)) << sleeping.waitSeconds << " s waiting";
  // A loaded machine slows the busy loop but its timeout is CPU time: it has had its second of
  // CPU when it is killed, within four seconds of wall clock. (Unless the machine was loaded
  // enough to give it under a quarter of a CPU: starved, which the next test is about.)
  if (busy.cpuSeconds < 0.9 && busy.wallSeconds > 3.9)
    GTEST_SKIP() << "the busy loop had " << busy.cpuSeconds << " s of CPU in " << busy.wallSeconds
                 << " s: a machine loaded beyond four runnable programs a CPU";
  EXPECT_GE(busy.cpuSeconds, 0.9) << busy.wallSeconds << " s wall, " << busy.waitSeconds
                                  << " s waiting";
  EXPECT_FALSE(starvedByLoad(busy, 1.0)) << busy.cpuSeconds << " s CPU, " << busy.waitSeconds;
}

TEST(Sandbox, ABusyLoopStarvedByLoadIsToldApart) {
  // In a child of its own: pinned to one CPU beside three busy loops at nice 0, the sandboxed
  // busy loop at nice 19 gets almost none of it.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (!pinToCpu0()) _exit(3);
    std::vector<pid_t> load;
    for (int i = 0; i < 3; ++i) load.push_back(forkBusyLoop());
    if (setpriority(PRIO_PROCESS, 0, 19) != 0) _exit(4);
    const SandboxResult r = runFor({"/bin/sh", "-c", "while :; do :; done"}, 1.0);
    for (const pid_t p : load) kill(p, SIGKILL);
    for (const pid_t p : load) waitpid(p, nullptr, 0);
    if (r.end != SandboxResult::End::TimedOut || !r.usageKnown) _exit(5);
    std::fprintf(stderr, "starved: %.3f s CPU, %.3f s waiting in %.3f s, %s at the kill\n",
                 r.cpuSeconds, r.waitSeconds, r.wallSeconds,
                 r.runnable ? "runnable" : "not runnable");
    // (It may never have been scheduled at all: the kernel adds a task's run-queue wait to its
    // schedstat when the task gets a CPU, so its runnable state at the kill must tell.)
    _exit(starvedByLoad(r, 1.0) ? 0 : 6);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: affinity, 4: nice, 5: no timeout or no usage, "
                                       "6: not told apart";
}

// A program slowed by the machine's load, not stopped: it needs 0.8 s of CPU within a timeout of
// 1.2 s, but shares its CPU with a busy loop (half of it each, so 1.6 s of wall-clock time). The
// timeout is CPU time for a program held back by load: it runs to its end. (Killed at 1.2 s with
// 0.6 s of CPU, it was stored as the variant's timeout: more than a third of the timeout in CPU
// is not starved.) A program that needs more CPU than its timeout is still a timeout, its own.
TEST(Sandbox, AProgramSlowedByLoadHasItsTimeoutInCpuTime) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (!pinToCpu0()) _exit(3);
    const pid_t load = forkBusyLoop();
    // Spins until its own CPU time (utime + stime, in clock ticks of 1/100 s) reaches N ticks.
    const auto spinFor = [](int ticks) {
      return "while :; do read -r l < /proc/self/stat; set -- ${l#*) }; "
             "[ $(( ${12} + ${13} )) -ge " +
             std::to_string(ticks) + " ] && exit 0; done";
    };
    const SandboxResult slowed = runFor({"/bin/sh", "-c", spinFor(80)}, 1.2);
    const SandboxResult tooLong = runFor({"/bin/sh", "-c", spinFor(300)}, 1.2);
    kill(load, SIGKILL);
    waitpid(load, nullptr, 0);
    std::fprintf(stderr,
                 "slowed: end %d after %.2f s, %.2f s CPU; too long: end %d after %.2f s, "
                 "%.2f s CPU\n",
                 static_cast<int>(slowed.end), slowed.wallSeconds, slowed.cpuSeconds,
                 static_cast<int>(tooLong.end), tooLong.wallSeconds, tooLong.cpuSeconds);
    // (A machine so loaded beside the test that even four timeouts gave neither its CPU time:
    // starved, as the rule says, and nothing shown.)
    if (starvedByLoad(slowed, 1.2) || starvedByLoad(tooLong, 1.2)) _exit(9);
    // (Nor where the long one had under 1.1 s of CPU in the four timeouts of wall clock after
    // which the rule stops waiting for its CPU time: killed at that cap, as the rule says.)
    if (tooLong.end == SandboxResult::End::TimedOut && tooLong.cpuSeconds < 1.1 &&
        tooLong.wallSeconds >= 4 * 1.2)
      _exit(9);
    if (slowed.end != SandboxResult::End::Exited || slowed.exitCode != 0) _exit(5);
    if (slowed.wallSeconds < 1.2) _exit(6);  // (the load did not slow it: nothing was shown)
    if (tooLong.end != SandboxResult::End::TimedOut || tooLong.cpuSeconds < 1.1) _exit(7);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 9) GTEST_SKIP() << "the machine beside the test starved it";
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "3: affinity, 5: the slowed program not run to its end, 6: not slowed, 7: the program "
         "needing 3 s of CPU not timed out at 1.2 s of CPU";
}

// A run the kernel's out-of-memory killer ended is the machine's: its SIGKILL (or timeout) says
// nothing about the program and must not be stored. A program that kills itself the same way,
// with no out-of-memory kill meanwhile, keeps its end.
namespace {
// A memory cgroup of `bytes` below this process's own (cgroup v1's memory hierarchy, or v2's),
// or "" with `why` when none can be made here.
std::string makeMemoryCgroup(std::uint64_t bytes, std::string& why) {
  std::ifstream self("/proc/self/cgroup");
  std::string v1, v2;
  for (std::string line; std::getline(self, line);) {
    const std::size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    if (controllers == "memory") v1 = "/sys/fs/cgroup/memory" + path;
    if (controllers.empty()) v2 = "/sys/fs/cgroup" + path;
  }
  const std::string name = "/kfgi-oom-" + std::to_string(getpid());
  for (const auto& [base, limit] : {std::pair{v1, "memory.limit_in_bytes"}, {v2, "memory.max"}}) {
    if (base.empty() || !std::filesystem::exists(base + "/" + limit)) continue;
    std::error_code ec;
    if (!std::filesystem::create_directory(base + name, ec)) continue;
    std::ofstream(base + name + "/" + limit) << bytes << std::flush;
    std::ifstream back(base + name + "/" + limit);
    std::uint64_t set = 0;
    if (back >> set && set == bytes) return base + name;
    std::filesystem::remove(base + name, ec);
  }
  why = "no memory cgroup can be made here (/proc/self/cgroup names none this process may limit)";
  return "";
}
}  // namespace

// The sandbox's monitor killed from outside while the program runs (by a user, or chosen by the
// out-of-memory killer): how the program would have ended is unknown, so the run is lost, not a
// timeout (a timeout stored for it would be the machine's doing taken for the variant's).
TEST(Sandbox, AMonitorKilledFromOutsideLosesTheRunInsteadOfTimingItOut) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // In a child of its own: a thread kills every process this one forked (the monitor) after
    // half a second, while the sandboxed sleep has 29.5 s to go before its 20 s timeout.
    std::thread killer([parent = getpid()] {
      usleep(500000);
      for (const auto& e : std::filesystem::directory_iterator("/proc")) {
        std::ifstream stat(e.path() / "stat");
        std::string line;
        if (!std::getline(stat, line) || line.rfind(')') == std::string::npos) continue;
        std::istringstream rest(line.substr(line.rfind(')') + 2));
        std::string state;
        long ppid = 0;
        rest >> state >> ppid;
        if (ppid == parent) kill(std::stoi(e.path().filename().string()), SIGKILL);
      }
    });
    const SandboxResult r = runFor({"/bin/sleep", "30"}, 20.0);
    killer.join();
    std::fprintf(stderr, "end %d after %.1f s: %s\n", static_cast<int>(r.end), r.wallSeconds,
                 r.stderrTail.c_str());
    const bool said = r.stderrTail.find("monitor died") != std::string::npos;
    _exit(r.end != SandboxResult::End::MonitorLost ? 5 : r.wallSeconds > 10 ? 6 : !said ? 7 : 0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "5: not told lost, 6: waited for the timeout, 7: the reason not said";
}

TEST(Sandbox, AKillByTheOutOfMemoryKillerIsTheMachines) {
  const SandboxResult own = runFor({"/bin/sh", "-c", "kill -9 $$"}, 10.0);
  ASSERT_EQ(own.end, SandboxResult::End::Signaled);
  EXPECT_EQ(own.signal, SIGKILL);
  EXPECT_FALSE(own.machineOutOfMemory);
  if (oomKillCount() < 0) GTEST_SKIP() << "/proc/vmstat has no oom_kill count";
  std::string why;
  const std::string cgroup = makeMemoryCgroup(64ull << 20, why);
  if (cgroup.empty()) GTEST_SKIP() << why;
  // In a child of its own, moved into the 64 MiB cgroup: dd's 256 MiB buffer, filled, cannot fit.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::ofstream(cgroup + "/cgroup.procs") << getpid() << std::flush;
    const SandboxResult r =
        runFor({"/bin/dd", "if=/dev/zero", "of=/dev/null", "bs=256M", "count=1"}, 30.0);
    std::fprintf(stderr, "in 64 MiB: %s, signal %d\n",
                 r.end == SandboxResult::End::Signaled ? "signaled" : "not signaled", r.signal);
    _exit(r.end != SandboxResult::End::Signaled ? 5 : r.machineOutOfMemory ? 0 : 6);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  std::error_code ec;
  for (int i = 0; i < 50 && !std::filesystem::remove(cgroup, ec); ++i) usleep(100000);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "5: dd was not killed, 6: not told the machine's";
}
