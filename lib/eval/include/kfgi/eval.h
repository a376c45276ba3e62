// Evaluation of variants: build only the mutated translation units and link them with the
// prebuilt rest, run each test case in the sandbox, classify the outcome, read the metrics,
// store everything by the variant's content hash so the same code is never built or run twice.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "kfgi/config.h"
#include "kfgi/cost.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/index_model.h"
#include "kfgi/outcome.h"
#include "kfgi/patch.h"

namespace kfgi {

struct SandboxLimits;

// What one run of a case measured.
struct CaseMetrics {
  double accuracy = 0;
  std::map<std::string, double> pipelines;  // seconds (or the target's cost unit)
  // With cost counts, in reference runs only: each mutated line's cost (where the work went).
  LineCosts lines;
  // With a check, in reference runs only: the standard output a variant's is checked against.
  std::string output;
  double totalCost() const;
};

struct CaseResult {
  std::string caseName;
  Outcome outcome = Outcome::Ok;
  std::string detail, sandbox;
  CaseMetrics metrics;
  double runSeconds = 0, load = 0;
  bool cached = false;
};

struct Evaluation {
  std::string hash;
  Outcome outcome = Outcome::Ok;
  std::string detail;
  std::vector<CaseResult> cases;
  // The screen cases run first (the config's cases of role screen, when train cases were asked
  // for): one that failed is the evaluation's outcome, and `cases` is then empty.
  std::vector<CaseResult> screen;
  double compileSeconds = 0, linkSeconds = 0, otherSeconds = 0;
  bool cached = false;  // nothing was built or run
};

// gain = (reference - variant) / reference * 100, positive when better (for a metric where higher
// is better, (variant - reference) / |reference| * 100). The accuracy's direction is the config's
// (TargetConfig::accuracyObjective); costs are always lower-is-better.
struct CaseGains {
  std::string caseName;
  double accuracy = 0;
  std::map<std::string, double> pipelines;
  double total = 0;
};
double gain(double reference, double variant, bool higherIsBetter = false);
// `costPipelines` not empty (a search's cost_pipelines): the total is the gain of those
// pipelines' summed cost, not of the whole cost.
CaseGains gains(const CaseMetrics& reference, const CaseMetrics& variant,
                const std::string& caseName, bool accuracyHigherIsBetter,
                const std::vector<std::string>& costPipelines = {});
// Throws, naming `what` and the reference's pipelines, where `costPipelines` names one the
// reference's cost does not have.
void checkCostPipelines(const std::vector<std::string>& costPipelines, const CaseMetrics& reference,
                        const std::string& what);

// Flags the engine puts before the config's own in every compile of a variant (so the config can
// still override them): an edit can turn defined code into undefined behaviour that runs as a
// crash, a hang or a wrong answer (a non-void function that falls off its end, a variable read
// before it is set, a shift or division by a constant out of range, a loop whose iteration the
// compiler proves undefined); these make it a build failure instead. By the compiler's name:
// g++/gcc, clang, another c++/cc (the flags both accept), anything else none.
std::vector<std::string> safetyFlags(const std::string& compiler);

// Flags the engine puts after the config's own when the cost is counts: counters on every arc,
// updated without atomics (one thread), and a DWARF 4 line table. (With GCC 12's default DWARF 5,
// binutils 2.40's objdump puts some instructions inlined from headers on the mutated file's line
// of the same number, so an edit that moved lines moved weight between unrelated lines: one
// inserted statement that compiles to nothing "gained" 5.6 % of kfusion's preprocessing.)
std::vector<std::string> countedBuildFlags();

std::string metricsToJson(const CaseMetrics& m);
// A case's gains as JSON, {"case", "accuracy", "pipelines", "total"}: kf-eval's output and a
// run's stored individuals (one writer, one reader); the reader throws on another shape.
std::string caseGainsToJson(const CaseGains& g);
CaseGains caseGainsFromJson(const std::string& json);
CaseMetrics metricsFromJson(const std::string& json);
std::string evaluationToJson(const Evaluation& e);
Evaluation evaluationFromJson(const std::string& json);

// A variant is the database's copy of the indexed files with its edits: an indexed file whose
// bytes on disk differ from that copy (edited after kf-index) would be answered for code that is
// no longer the program. Throws naming the file, the database and kf-index as the fix. Every
// tool that builds or writes a variant calls it (the Evaluator on construction).
void checkSourcesCurrent(const TargetConfig& config, const Index& index, const std::string& dbPath);

// An evaluation that failed for a cause outside the variant (no space left, a compiler killed
// from outside, a sandbox that cannot start, output that cannot be stored): nothing of it is
// stored, and a search stops (resumably) rather than score a good variant as a failure.
class InfrastructureError : public Error {
 public:
  using Error::Error;
};

// What measurePairs throws when the variant (not the reference) fails to build or on a case.
class VariantFailed : public Error {
 public:
  using Error::Error;
};

// One case of a variant built with AddressSanitizer and UBSan (Evaluator::sanitize).
struct SanitizedRun {
  std::string caseName;
  bool clean = false;     // ran to its end, no sanitizer report
  bool reported = false;  // a sanitizer report: a memory error or undefined behaviour
  std::string detail;     // the report's first lines, or how the run ended when not clean
};

// Interleaved A/B runs of one case: reference[i] and variant[i] ran back to back.
struct PairedRuns {
  std::string caseName;
  std::vector<CaseMetrics> reference, variant;
};

class Evaluator {
 public:
  Evaluator(const TargetConfig& config, const Index& index, MutationDb& db);
  void keepWorkspaces(bool keep) { keep_ = keep; }
  const Index& index() const { return index_; }
  const TargetConfig& config() const { return config_; }

  // The named cases (when empty: all but those of roles full and screen). Cached results are
  // returned as they are. When they include a train case, the config's screen cases run first
  // (the evaluation cascade): a variant that fails one is not run on the others.
  Evaluation evaluate(const Patch& patch, const std::vector<std::string>& caseNames = {});
  // Many patches: builds run ahead on `buildSlots` threads while the cases are timed one at a
  // time on this thread (a machine with few cores keeps one core for timing). With cost counts
  // nothing is timed, so buildSlots + 1 threads each build a variant and run its cases at once.
  // Patches that give the same code are built and run once. Results in the order of `patches`.
  std::vector<Evaluation> evaluateBatch(const std::vector<Patch>& patches,
                                        const std::vector<std::string>& caseNames, int buildSlots);
  // Runs the unmodified target `repeats` times per case and stores each run. Batches also
  // re-measure it once per case every evaluation.reference_every evaluations, so that gains are
  // taken against a reference measured under the same machine load.
  void measureReference(const std::vector<std::string>& caseNames, int repeats);
  // The cases `caseNames` select, by name: those named, or (none named) every case but the
  // full-length and screen ones, which run only when named.
  std::vector<std::string> selectedCases(const std::vector<std::string>& caseNames) const;
  // Measures it (evaluation.reference_repeats runs) for each of the cases, picked as evaluate
  // picks them, that has no stored reference run yet.
  void ensureReference(const std::vector<std::string>& caseNames);
  // Builds the reference and the variant once, then per case `pairs` times runs both back to
  // back (who goes first alternates pair by pair), stores every run (ab_runs) and returns them.
  // Throws when either fails on a case (VariantFailed when it is the variant). Nothing is taken
  // from the cache: this is the re-measure.
  // `against`: the A side is that patch's variant instead of the unmodified program (a staged
  // search's base, say: what the patch adds to it); its runs are stored as arm "base".
  std::vector<PairedRuns> measurePairs(const Patch& patch,
                                       const std::vector<std::string>& caseNames, int pairs,
                                       const Patch& against = Patch{});
  // The target config's render picture of `patch` (the empty patch: the reference) on one case,
  // copied to `outPath`: the render image, or the image the program writes as its `output`.
  // Builds and runs afresh; nothing is stored. Throws when the config has neither or the run
  // wrote no image.
  void renderPicture(const Patch& patch, const std::string& caseName, const std::string& outPath);
  // The variant built with AddressSanitizer and UBSan (the config's compile and link commands,
  // the sanitizers' flags after them; g++ or clang only, else it throws) and run on each case
  // (named, or the config's test cases) in the sandbox, its address-space limit lifted (the
  // sanitizers reserve their shadow memory), timeouts five times longer, leaks not checked.
  // The sandbox's "ok" does not prove an edit memory-safe: a read past a buffer can run and give
  // plausible numbers. Builds and runs afresh; nothing is stored.
  std::vector<SanitizedRun> sanitize(const Patch& patch, const std::vector<std::string>& caseNames);
  // Medians of the newest `repeats` reference runs of a case (throws when there are none); the
  // line costs are the newest run's (counts are deterministic).
  CaseMetrics reference(const std::string& caseName) const;
  // Whether the cost repeats exactly: counted, or the case's newest `repeats` reference runs
  // (at least two) report the very same pipeline costs (a target counting its own work). A
  // single run of a cost that does not repeat is noise, not a measurement.
  bool costRepeats(const std::string& caseName) const;
  int cacheHits() const { return cacheHits_; }
  // Results are stored under the variant's hash, and reference runs under the case's name, each
  // with "+counts" appended when the config's cost is counts, then "@" and the fingerprint of
  // everything else that decides a result (settingsFingerprint): a result made under other
  // settings is never taken for this one, the same settings hit across processes and machines.
  std::string resultKey(const std::string& hash, const std::string& caseName) const;
  // (Also keyed by the indexed files' content: a re-index of edited sources measures the
  // reference afresh.)
  std::string referenceKey(const std::string& caseName) const;
  // 16 hex digits over: the compile, link and run commands (the project root and build folder
  // as placeholders, so that another checkout hits), the content of every prebuilt file, the
  // cost and what it attributes by (gcov, functions), the metrics contract, the limits, the
  // content of every file the mutated units include that is not indexed (the compiler's
  // dependency list of the original units: the target's own headers and the system's), and the
  // case's args and input (the content of the file, or of every file under the folder; the
  // input is prepared first when missing). Computed once per process and case; caseName ""
  // gives the case-independent part, which keys builds (variant hash "@" it).
  std::string settingsFingerprint(const std::string& caseName) const;

 private:
  // A workspace folder, removed (unless kept) when the last Built that holds it goes, whether
  // the evaluation ends normally or by an exception.
  struct Workspace;
  struct Built {
    std::shared_ptr<Workspace> dir;
    std::string workspace, binary;
    Outcome outcome = Outcome::Ok;
    std::string detail;
    double compileSeconds = 0, linkSeconds = 0;
    // With cost counts: instrumented for coverage; its notes files and line weights.
    bool counted = false;
    bool sanitized = false;  // built with AddressSanitizer and UBSan (sanitize)
    std::vector<std::string> notes, mutated;
    LineWeights weights;
    std::map<std::size_t, CaseResult> ran;  // cases already run beside the build (cost counts)
    bool simulated = false;  // its counted runs under the cache simulation (a calibration)
  };
  // evaluateBatch's parts: the plan of each variant (its code, what the cache holds), the builds
  // that run ahead, and each variant's evaluation from its plan and build.
  struct Planned;
  class BuildAhead;
  std::vector<Planned> planBatch(const std::vector<Patch>& patches,
                                 const std::vector<const TestCase*>& cases);
  // The config's screen cases to run before `cases` (none unless one of them is a train case).
  std::vector<const TestCase*> screenFor(const std::vector<const TestCase*>& cases) const;
  // The named cases (selectCases) after the screen cases they call for: what a batch runs.
  std::vector<const TestCase*> withScreens(const std::vector<std::string>& names) const;
  void finishPlanned(Planned& p, const Patch& patch, std::size_t k, BuildAhead& ahead,
                     const std::vector<const TestCase*>& cases,
                     const std::vector<std::string>& caseNames, Evaluation& e);
  // counted: compiled with coverage counters (the config's cost is counts and this build is
  // not one that times, as A/B pairs and pictures do).
  Built build(const Variant& v, bool counted, bool sanitized = false);
  // The variant's files and the target's own unindexed headers into b's workspace; the paths
  // of the variant's files.
  std::vector<std::string> writeSources(const Variant& v, Built& b) const;
  bool counting() const { return config_.cost == "counts"; }
  // Makes a case's run a counted one (its counters in runDir; under the cache simulation with
  // evaluation.memory); timeoutKnown: a reference run of the case sets its timeout.
  void countedRun(const Built& b, const std::string& runDir, std::vector<std::string>& argv,
                  SandboxLimits& limits, bool timeoutKnown) const;
  // Reads the execution counts a counted run left in runDir into pipeline costs (and the cache
  // simulation's misses and library calls with evaluation.memory).
  std::map<std::string, double> countedCosts(const Built& b, const TestCase& c,
                                             const std::string& runDir, LineCosts* lines);
  std::string gcovJsonOf(const Built& b, const std::string& runDir) const;
  // With memory: reference, the unmodified program's extra cost per execution of each line of
  // case c, simulated once (calibrateMemory, from measureReference) and stored beside the
  // reference runs; a variant's extra cost from them (its lines mapped to the original's).
  void calibrateMemory(const Built& reference, const TestCase& c);
  std::string calibrationKey(const std::string& caseName) const;
  const LineCosts& memoryRates(const TestCase& c) const;
  // For each file the variant changed, what each of its lines stands for in the original.
  std::map<std::string, std::vector<int>> changedLineMaps(const Built& b) const;
  // reference: a run of the unmodified program (with a check, its output is kept; a variant's
  // run is checked against it).
  CaseResult runCase(const Built& b, const TestCase& c, const std::string& runDir,
                     const std::vector<std::string>& extraArgs = {}, bool reference = false);
  bool readProgramMetrics(const std::string& metricsPath, CaseResult& r) const;
  std::string wholeOutput(const std::string& runDir, const TestCase& c) const;
  // What the check compares: the config's output file in the run's folder, else the standard
  // output.
  std::string outputPath(const std::string& runDir) const;
  void checkOutput(CaseResult& r, const TestCase& c, const std::string& runDir,
                   const std::string& expectedOutput);
  std::vector<const TestCase*> selectCases(const std::vector<std::string>& names) const;
  void prepare(const TestCase& c) const;
  double timeoutFor(const TestCase& c) const;
  bool timeoutKnown(const TestCase& c) const;
  std::shared_ptr<Workspace> newWorkspace(const std::string& hash) const;
  // The files the original units include, found once by the compiler (-M): the fingerprint of
  // those not indexed, and the target's own headers among them (under the root, relative to it),
  // which every build copies beside the variant's files so that a header the variant includes
  // through one of them resolves to the variant's copy, never to the original.
  struct Dependencies {
    std::vector<std::pair<std::string, std::string>> files;  // absolute path, content hash
    std::vector<std::string> ownHeaders;
  };
  const Dependencies& dependencies() const;  // call with fingerprintMutex_ held
  // Removes the workspaces of evaluators that are no longer running (killed, say).
  void removeAbandonedWorkspaces() const;

  const TargetConfig& config_;
  const Index& index_;
  MutationDb& db_;
  bool keep_ = false;
  int cacheHits_ = 0;
  mutable std::atomic<int> counter_{0};
  std::string referenceHash_;  // the unmodified variant's content hash
  mutable std::optional<Dependencies> dependencies_;
  int runsSinceReference_ = 0;
  mutable std::mutex ratesMutex_;
  mutable std::map<std::string, LineCosts> memoryRates_;  // by case (memory: reference)
  mutable std::mutex fingerprintMutex_;
  mutable std::string buildFingerprint_;  // the case-independent part
  mutable std::map<std::string, std::string> caseFingerprint_;
};

}  // namespace kfgi
