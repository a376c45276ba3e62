// Target configs (configs/*.yaml): everything the engine knows of a target. Unknown keys and
// wrong types are errors naming the file, the key and what was expected.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace kfgi {

// The one check of a YAML mapping every kfgi config goes through: a mapping (an empty file is
// named as such), only `allowed` keys, none twice (YAML would silently keep the first).
// `where` is the dotted path of the node ("" for the file itself).
void checkKeys(const YAML::Node& node, const std::string& where,
               const std::set<std::string>& allowed, const std::string& file);
// The readers of YAML values every kfgi config uses, each error naming the file and the key:
// the file (what: "config", "search config"), a string, a list of strings, a number, a whole
// number, a map of names to numbers.
// Limits that keep reading linear and messages short (docs/targets.md): a config file of at
// most 1 MiB, nested at most yaml-cpp's own limit (500 levels, named in the message), and names
// (the target, cases, pipelines, functions) of at most 200 bytes without control characters.
inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;
inline constexpr std::size_t kMaxNameBytes = 200;
YAML::Node loadYamlFile(const std::string& path, const std::string& what);
// A name (yamlString within the limits above); checkName the same check of a name read otherwise.
std::string yamlName(const YAML::Node& n, const std::string& key, const std::string& file);
void checkName(const std::string& name, const std::string& key, const std::string& file);
std::string yamlString(const YAML::Node& n, const std::string& key, const std::string& file);
std::vector<std::string> yamlStrings(const YAML::Node& n, const std::string& key,
                                     const std::string& file);
double yamlNumber(const YAML::Node& n, const std::string& key, const std::string& file);
long long yamlInteger(const YAML::Node& n, const std::string& key, const std::string& file);
int yamlInt(const YAML::Node& n, const std::string& key, const std::string& file);
std::uint64_t yamlUnsigned(const YAML::Node& n, const std::string& key, const std::string& file);
std::map<std::string, double> yamlNumbers(const YAML::Node& n, const std::string& key,
                                          const std::string& file);

struct FunctionRole {
  std::string kernel;    // the kernel this function is, or belongs to
  std::string pipeline;  // the pipeline it is timed in
};

// What a case is for: train cases guide the search, test cases are held out, full cases are held
// out and long (run only when asked), screen cases are the evaluation cascade's first step (a
// short run, a prefix of a train case say, run before the train cases: a variant that fails it
// is given that failure without the train cases being run; no gain is taken from it). Written
// train, test, full and screen in configs and reports. Validation cases cover the program's
// contract, the settings and inputs its users run it with beyond the benchmark's one (another
// option of the program, faster motion): never fitness, they judge every candidate before it is
// picked, confirmed or made a stage's base (validateOnCases in kfgi/eval.h). Written validation.
enum class CaseRole { Train, Test, Full, Screen, Validation };
const std::string& toString(CaseRole role);

// One test case: a command line run on one input.
struct TestCase {
  std::string name;
  CaseRole role = CaseRole::Train;
  std::string input;                 // expanded path
  std::vector<std::string> args;     // extra run arguments, spliced where the run has {args}
  std::vector<std::string> prepare;  // command that creates `input` when it is missing ([] = none)
};

// Where the numbers are in the metrics JSON the target writes (dotted paths).
struct MetricsContract {
  // false (`metrics: none`): the program writes no metrics JSON; a run that exits 0 counts, its
  // cost the CPU time the sandbox measured (pipeline "cpu") or its counts, its accuracy what
  // `check` says (0 without one).
  bool fromProgram = true;
  // accuracy: no default; a config with a metrics JSON names it here or in `objectives`.
  std::string accuracy, pipelines = "pipelines";
  // The pipelines whose sum confirm and the report give as "computation" beside the total
  // (SLAMBench's computation time: everything but acquisition and rendering); [] = none.
  std::vector<std::string> computation;
};

// The search's two objectives, each a gain in % over the reference (positive is better), named as
// the config says (`objectives:`; kfusion's EXT and ATE; by default cost and accuracy): the cost,
// the sum of the pipelines' costs, lower is better; and the accuracy, one number of the metrics
// JSON (a dotted path) or the check's (`check`), lower or higher is better.
struct Objective {
  std::string name;
  std::string metric;
  bool higherIsBetter = false;
  // Its CSV column, the name in lower case: "ext_gain".
  std::string column() const;
};

// When a run counts (`valid:`): a metric of the JSON, or the ratio of two (kfusion's
// "tracked/frames"), at least or at most `bound`; otherwise the outcome not_valid. Not given:
// every run that exits 0 with its metrics counts. The run command's {valid_limit} is `bound`.
struct Validity {
  std::string numerator, denominator;  // denominator "": the metric alone
  bool atLeast = true;
  double bound = 0;
  bool given() const { return !numerator.empty(); }
  std::string metric() const {
    return denominator.empty() ? numerator : numerator + "/" + denominator;
  }
};

struct Limits {
  double timeoutFactor = 3, timeoutMarginSeconds = 10, firstTimeoutSeconds = 300;
  std::uint64_t addressSpaceMb = 4096, cpuSeconds = 900, fileSizeMb = 256, outputKb = 1024;
  int processes = 64;
};

struct TargetConfig {
  std::string path;                // the config file
  std::string name;                // target name: the default database is mutation-db/<name>.sqlite
  std::string root;                // project root, absolute
  std::string buildDir;            // the project's build folder, absolute ({build})
  std::vector<std::string> files;  // files to index, relative to root
  std::map<std::string, FunctionRole> functions;  // function name -> role

  // Evaluation (empty when the config only describes indexing).
  std::vector<std::string> compile;   // {source} -> {object}; placeholders expanded at use
  std::vector<std::string> link;      // {object} -> {binary}
  std::vector<std::string> prebuilt;  // what link needs besides the object (must exist)
  std::vector<std::string> run;       // {binary} {input} {metrics} {args}
  // Optional: compares a variant's standard output ({output}) with the unmodified program's on
  // the same case ({expected}); exit 0 is a correct output (its last word, when a number, the
  // accuracy: lower is better), anything else the outcome wrong_output.
  std::vector<std::string> check;
  // Optional, with a check: the file the program writes its result to (relative to the folder it
  // runs in, or absolute with {run}), which the check compares instead of the standard output.
  std::string output;
  std::vector<TestCase> cases;
  MetricsContract metrics;
  Limits limits;
  std::string workdir;  // workspaces live here
  // validation.accuracy_tolerance: how much worse (%) a variant's accuracy may be than the
  // reference's on a validation case before it is refused (its noise, as the target's author
  // measured it; default 0: not worse).
  double validationTolerance = 0;
  int referenceRepeats = 3;
  int referenceEvery = 0;  // re-measure the reference after this many evaluations (0: never)
  Objective costObjective{"cost", "pipelines"}, accuracyObjective{"accuracy", ""};
  Validity valid;
  bool accuracyFromCheck() const { return accuracyObjective.metric == "check"; }
  // What a pipeline costs: "metrics", the numbers the target reports (its timers); or "counts",
  // deterministic: the execution counts the compiler inserts into the mutated files (gcov), each
  // line weighted by the instructions emitted for it, summed per pipeline of `functions`.
  std::string cost = "metrics";
  std::vector<std::string> gcov = {"gcov"};  // the gcov of the compiler in build.compile
  // With counts, what one emitted instruction weighs (evaluation.instruction_weights): 1, or
  // `memory` for one that reads or writes memory through a computed address (not the stack, not
  // a constant), `divide` for a division or square root. All 1: each line weighs its instructions.
  struct InstructionWeights {
    double memory = 1, divide = 1;
    bool given() const { return memory != 1 || divide != 1; }
  } instructionWeights;
  // With counts, the work the counts do not see (evaluation.memory), from valgrind's callgrind
  // with fixed caches (32 KiB 8-way L1s, an 8 MiB 16-way last level, 64-byte lines: the same
  // misses on any machine): a line of a mutated file costs, beside its instructions, its cache
  // misses (a first-level miss weighs `d1` instructions, one that also misses the last level
  // `ll` more) and what its calls out of the mutated files (libm, libstdc++, the prebuilt rest)
  // execute, their misses included. `every_run`: each counted run is simulated (exact; some 35
  // to 60 times slower). `reference`: the unmodified program is simulated once per case (with
  // `calibration_args` appended, e.g. fewer frames), which gives each line its extra cost per
  // execution; a variant's runs are native, each line's extra its count times the rate of the
  // line it stands for in the original (lineMap).
  struct Memory {
    enum class Simulate { None, EveryRun, Reference } simulate = Simulate::None;
    double d1Miss = 10, llMiss = 100;
    std::vector<std::string> valgrind = {"valgrind"};
    std::vector<std::string> calibrationArgs;
    bool everyRun() const { return simulate == Simulate::EveryRun; }
    bool calibrated() const { return simulate == Simulate::Reference; }
  } memory;
  // Optional picture of a run (kf-report): `renderArgs` appended to a case's run write images
  // into the folder {render}; the last file there matching `renderImage` (one * allowed) is shown.
  std::vector<std::string> renderArgs;
  std::string renderImage;
  std::string renderTitle = "rendered picture";  // what the report calls it (render.title)
  // The picture kf-report shows of a run: the render image, or else an `output` that is an image
  // (.png, or binary .ppm): its extension; empty when there is none.
  std::string pictureExtension() const;
  bool hasEvaluation() const { return !compile.empty(); }
};

// A file that is only included (.h .hh .hpp .hxx .inl .ipp .tcc): it may be mutated, never
// compiled on its own.
bool isHeader(const std::string& path);

// Expands {root} and {build} (and any other `vars`) in `text`.
std::string expand(const std::string& text, const std::map<std::string, std::string>& vars);

// placedAt: read `path` (a run folder's copy, say) as if it stood there: its relative root and
// build folder are taken from that place.
TargetConfig loadTargetConfig(const std::string& path, const std::string& placedAt = "");

// The role of a function named as the compiler names it ("ns::(anonymous namespace)::f"): the
// entry of `functions` for its qualified name or, failing that, for ever shorter suffixes
// ("Volume::init", "init"); empty when none matches.
FunctionRole roleOf(const std::map<std::string, FunctionRole>& functions, std::string qualified);

// The names of the config's cases of one role (train, test or full), in config order.
std::vector<std::string> casesWithRole(const TargetConfig& config, CaseRole role);
// The case named `name`, or null.
const TestCase* findCase(const TargetConfig& config, const std::string& name);

}  // namespace kfgi
