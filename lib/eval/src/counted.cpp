// The counted cost of a run: its execution counts (gcov) times the instructions of each line,
// and with evaluation.memory the cache misses and library calls that callgrind simulates, in
// every run or calibrated once on the unmodified program.
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eval_internal.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/memory.h"
#include "kfgi/sandbox.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

namespace {
constexpr const char* kCallgrindOut = "callgrind.out";  // a simulated run's output, in its folder
}  // namespace

namespace {
std::string wholeFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw Error("cannot read " + p.string());
  return text.str();
}
}  // namespace

// A counted run: its counters go to its own folder (gcov's GCOV_PREFIX; the object's own folder
// stripped); simulated (memory: every_run, or a calibration), it runs under callgrind, which
// writes callgrind.out there. The simulation is some 35 to 60 times slower than the program:
// without a reference run to time it by, the first timeout is stretched as much.
void Evaluator::countedRun(const Built& b, const std::string& runDir,
                           std::vector<std::string>& argv, SandboxLimits& limits,
                           bool timeoutKnown) const {
  limits.env = {"GCOV_PREFIX=" + runDir, "GCOV_PREFIX_STRIP=1000"};
  if (!config_.memory.everyRun() && !b.simulated) return;
  std::vector<std::string> sim =
      callgrindArgs(config_.memory, (fs::path(runDir) / kCallgrindOut).string());
  sim[0] = absoluteProgram(sim[0]);
  argv.insert(argv.begin(), sim.begin(), sim.end());
  limits.addressSpaceBytes = RLIM_INFINITY;  // valgrind reserves its own address space
  limits.cpuSeconds *= 60;
  if (!timeoutKnown || b.simulated) limits.timeoutSeconds *= 60;
}

std::string Evaluator::gcovJsonOf(const Built& b, const std::string& runDir) const {
  std::vector<std::string> argv = config_.gcov;
  argv[0] = absoluteProgram(argv[0]);
  argv.insert(argv.end(), {"--json-format", "--stdout"});
  for (const auto& notes : b.notes) {
    const fs::path name = fs::path(notes).filename();
    const fs::path counts = fs::path(runDir) / name.stem().concat(".gcda");
    if (!fs::exists(counts))
      throw Error("no execution counts written (" + counts.filename().string() +
                  "): the run did not end normally");
    fs::copy_file(notes, fs::path(runDir) / name, fs::copy_options::overwrite_existing);
    argv.push_back(counts.string());
  }
  SandboxLimits limits;
  limits.timeoutSeconds = 120;
  limits.keepOutputBytes = 512u << 20;
  const SandboxResult r = runStarted(argv, runDir, limits, "gcov");
  if (r.end != SandboxResult::End::Exited || r.exitCode != 0) {
    std::string why = firstError(r.stderrTail + "\n" + r.stdoutTail.substr(0, 4096));
    if (why.empty()) {
      why = r.end == SandboxResult::End::Exited
                ? "exit " + std::to_string(r.exitCode) + ", no message"
            : r.end == SandboxResult::End::TimedOut
                ? "timed out after 120 s"
                : "killed by signal " + std::to_string(r.signal);
    }
    failIfOutOfSpace("gcov", why, runDir);
    throw Error("gcov failed (" + argv[0] + " on " + std::to_string(b.notes.size()) +
                " counts file(s) in " + runDir + "): " + why);
  }
  return r.stdoutTail;
}

namespace {
MemoryCosts simulatedCosts(const std::string& runDir, const std::vector<std::string>& mutated,
                           const TargetConfig::Memory& memory) {
  const fs::path simulated = fs::path(runDir) / kCallgrindOut;
  if (!fs::exists(simulated))
    throw Error("no cache simulation written (" + simulated.string() + "): did valgrind run?");
  return callgrindCosts(wholeFile(simulated), mutated, memory);
}
}  // namespace

std::map<std::string, double> Evaluator::countedCosts(const Built& b, const TestCase& c,
                                                      const std::string& runDir, LineCosts* lines) {
  const std::string gcov = gcovJsonOf(b, runDir);
  if (config_.memory.everyRun() || b.simulated) {
    const MemoryCosts extra = simulatedCosts(runDir, b.mutated, config_.memory);
    return pipelineCosts(gcov, b.weights, b.mutated, config_.functions, lines, &extra);
  }
  if (config_.memory.calibrated()) {
    const std::map<std::string, std::vector<int>> maps = changedLineMaps(b);
    const LineRates rates{memoryRates(c), maps};
    return pipelineCosts(gcov, b.weights, b.mutated, config_.functions, lines, nullptr, &rates);
  }
  return pipelineCosts(gcov, b.weights, b.mutated, config_.functions, lines);
}

std::string Evaluator::calibrationKey(const std::string& caseName) const {
  return referenceKey(caseName) + "#memory";
}

// One simulated run of the unmodified program (its counted build) with the calibration args;
// each line's extra cost per execution, stored as a reference run's metrics under its own key.
void Evaluator::calibrateMemory(const Built& reference, const TestCase& c) {
  if (!db_.referenceRuns(calibrationKey(c.name), 1).empty()) return;
  Built sim = reference;
  sim.simulated = true;
  const std::string runDir = (fs::path(reference.workspace) / ("calibrate-" + c.name)).string();
  const CaseResult r = runCase(sim, c, runDir, config_.memory.calibrationArgs, true);
  if (r.outcome != Outcome::Ok) {
    std::string args;
    for (const auto& a : config_.memory.calibrationArgs) args += " " + a;
    throw Error("the cache simulation of the unmodified target fails on case '" + c.name +
                "' (with evaluation.memory.calibration_args:" + (args.empty() ? " none" : args) +
                "): " + toString(r.outcome) + " " + r.detail);
  }
  const LineCosts rates = extraPerExecution(gcovJsonOf(sim, runDir), sim.weights, sim.mutated,
                                            simulatedCosts(runDir, sim.mutated, config_.memory));
  json j = json::object();
  for (const auto& [file, perLine] : rates) {
    for (const auto& [line, rate] : perLine) j["memory_rates"][file][std::to_string(line)] = rate;
  }
  db_.storeReferenceRun(
      {calibrationKey(c.name), Outcome::Ok, "", j.dump(), r.sandbox, r.runSeconds, r.load});
}

const LineCosts& Evaluator::memoryRates(const TestCase& c) const {
  std::lock_guard<std::mutex> lock(ratesMutex_);
  const auto known = memoryRates_.find(c.name);
  if (known != memoryRates_.end()) return known->second;
  const auto runs = db_.referenceRuns(calibrationKey(c.name), 1);
  if (runs.empty())
    throw Error("case '" + c.name +
                "': no calibration of the cost's memory term (measure the reference: kf-eval "
                "--reference)");
  LineCosts rates;
  try {
    const json j = json::parse(runs.front().metricsJson);
    if (j.contains("memory_rates")) {
      for (const auto& [file, perLine] : j.at("memory_rates").items()) {
        for (const auto& [line, rate] : perLine.items())
          rates[file][std::stoi(line)] = rate.get<double>();
      }
    }
  } catch (const std::exception& e) {
    throw Error("case '" + c.name +
                "': the stored calibration of the memory term is damaged: " + e.what());
  }
  return memoryRates_[c.name] = std::move(rates);
}

std::map<std::string, std::vector<int>> Evaluator::changedLineMaps(const Built& b) const {
  std::map<std::string, std::vector<int>> maps;
  for (const auto& path : b.mutated) {
    const SourceFile* original = nullptr;
    for (const SourceFile& f : index_.files) {
      if (f.path == path) original = &f;
    }
    if (!original) continue;
    const std::string text = wholeFile(fs::path(b.workspace) / "src" / path);
    if (text != original->content) maps[path] = lineMap(original->content, text);
  }
  return maps;
}

}  // namespace kfgi
