// One case's run of a built variant in the sandbox: its limits and counters, its outcome, its
// metrics (the program's JSON, the check of its output, the counted cost).
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "eval_internal.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/sandbox.h"
#include "kfgi/shell.h"
#include "kfgi/stats.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

namespace {
void removeCounters(const std::string& runDir) {
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(runDir)) {
    if (e.path().extension() == ".gcda") stale.push_back(e.path());
  }
  for (const auto& p : stale) fs::remove(p);
}
}  // namespace

std::string Evaluator::outputPath(const std::string& runDir) const {
  return (fs::path(runDir) / (config_.output.empty() ? "stdout.txt" : config_.output)).string();
}

bool Evaluator::timeoutKnown(const TestCase& c) const {
  return !db_.referenceRuns(referenceKey(c.name), 1).empty();
}

double Evaluator::timeoutFor(const TestCase& c) const {
  const auto runs = db_.referenceRuns(referenceKey(c.name), config_.referenceRepeats);
  if (runs.empty()) return config_.limits.firstTimeoutSeconds;
  std::vector<double> t;
  for (const auto& r : runs) t.push_back(r.runSeconds);
  return config_.limits.timeoutFactor * median(t) + config_.limits.timeoutMarginSeconds;
}

// Reads the metrics JSON the program wrote into r.metrics; false (r is then bad_metrics) when it
// is missing or lacks a number the contract names.
bool Evaluator::readProgramMetrics(const std::string& metricsPath, CaseResult& r) const {
  std::ifstream in(metricsPath);
  if (!in) {
    r.outcome = Outcome::BadMetrics;
    r.detail = "no metrics file written";
    return false;
  }
  try {
    json j;
    in >> j;
    auto number = [&](const std::string& key, bool required) -> const json* {
      const json* v = at(j, key);
      if (!v && !required) return nullptr;
      if (!v || !v->is_number()) throw Error("missing or non-numeric " + key);
      return v;
    };
    const json* pipes = at(j, config_.metrics.pipelines);
    if (!pipes || !pipes->is_object())
      throw Error("missing " + config_.metrics.pipelines + " (an object: pipeline -> cost)");
    // (The check's number, when the accuracy is the check's, comes later.)
    if (!config_.accuracyFromCheck())
      r.metrics.accuracy = number(config_.metrics.accuracy, true)->get<double>();
    for (const auto& [name, v] : pipes->items()) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw Error(config_.metrics.pipelines + "." + name + " is not a finite number");
      }
      r.metrics.pipelines[name] = v.get<double>();
    }
    if (!std::isfinite(r.metrics.accuracy)) throw Error("accuracy is not finite");
    if (config_.valid.given()) {
      const Validity& rule = config_.valid;
      double value = number(rule.numerator, true)->get<double>();
      if (!rule.denominator.empty()) value /= number(rule.denominator, true)->get<double>();
      if (!(rule.atLeast ? value >= rule.bound : value <= rule.bound)) {
        char text[160];
        std::snprintf(text, sizeof text, "%s is %.6g, %s %.6g", rule.metric().c_str(), value,
                      rule.atLeast ? "at least" : "at most", rule.bound);
        r.outcome = Outcome::NotValid;
        r.detail = std::string(text) + " required";
        return false;
      }
    }
  } catch (const std::exception& e) {
    r.outcome = Outcome::BadMetrics;
    r.detail = e.what();
    return false;
  }
  return true;
}

namespace {

// The config's limits on what a program run for a case (or its check) may use.
SandboxLimits caseLimits(const Limits& l) {
  SandboxLimits limits;
  limits.addressSpaceBytes = l.addressSpaceMb << 20;
  limits.fileSizeBytes = l.fileSizeMb << 20;
  limits.processes = l.processes;
  return limits;
}

}  // namespace

// What a run's check compares (its standard output, or the config's output file), whole. Longer
// than limits.output_kb is an error naming the case (raise the limit, or have the program print
// less).
std::string Evaluator::wholeOutput(const std::string& runDir, const TestCase& c) const {
  const fs::path p = outputPath(runDir);
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) {
    if (config_.output.empty()) return "";
    throw Error("case '" + c.name + "': the unmodified program wrote no " + config_.output +
                " (the config's output)");
  }
  if (size > (config_.limits.outputKb << 10)) {
    throw Error("case '" + c.name + "': the " +
                (config_.output.empty() ? std::string("standard output") : config_.output) + " (" +
                std::to_string(size) + " bytes) is longer than limits.output_kb (" +
                std::to_string(config_.limits.outputKb) + "; raise it in " + config_.path + ")");
  }
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs the config's check on a run's output against `expectedOutput` (for a variant, the newest
// reference run's, stored with it; for a reference run, its own, so that the reference has the
// accuracy the checker gives an exact answer): exit 0 keeps the run ok (its last word, when a
// number, is the accuracy), anything else makes it wrong_output.
void Evaluator::checkOutput(CaseResult& r, const TestCase& c, const std::string& runDir,
                            const std::string& expectedOutput) {
  const fs::path expected = fs::path(runDir) / "expected.txt";
  {
    std::ofstream out(expected, std::ios::binary);
    out << expectedOutput;
  }
  auto argv =
      commandLine(config_.check, {{"output", outputPath(runDir)}, {"expected", expected.string()}});
  argv[0] = absoluteProgram(argv[0]);
  SandboxLimits limits = caseLimits(config_.limits);
  limits.timeoutSeconds = config_.limits.firstTimeoutSeconds;
  limits.keepOutputBytes = 4096;
  const fs::path checkDir = fs::path(runDir) / "check";
  fs::create_directories(checkDir);
  const SandboxResult s = runStarted(argv, checkDir.string(), limits, "check of case " + c.name);
  if (s.end != SandboxResult::End::Exited || s.exitCode != 0) {
    r.outcome = Outcome::WrongOutput;
    const std::string why = checkerMessage(s.stdoutTail + s.stderrTail);
    r.detail = "check: " +
               (s.end == SandboxResult::End::Exited ? "exit " + std::to_string(s.exitCode)
                                                    : std::string("did not finish")) +
               (why.empty() ? "" : ": " + why);
    return;
  }
  std::istringstream words(s.stdoutTail);
  std::string last;
  for (std::string w; words >> w;) last = w;
  char* end = nullptr;
  const double v = last.empty() ? 0 : std::strtod(last.c_str(), &end);
  if (!last.empty() && end && *end == '\0' && std::isfinite(v)) r.metrics.accuracy = v;
}

CaseResult Evaluator::runCase(const Built& b, const TestCase& c, const std::string& runDir,
                              const std::vector<std::string>& extraArgs, bool reference) {
  CaseResult r;
  r.caseName = c.name;
  prepare(c);
  fs::create_directories(runDir);
  // gcov's counters add up over runs into the same folder (a reference measured three times in
  // ref-CASE would count 1x, 2x, 3x): each counted run starts from none.
  if (b.counted) removeCounters(runDir);
  const std::string metricsPath = (fs::path(runDir) / "metrics.json").string();
  std::vector<std::string> args = c.args;
  args.insert(args.end(), extraArgs.begin(), extraArgs.end());
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", config_.valid.bound);
  auto argv = commandLine(
      config_.run,
      {{"binary", b.binary}, {"input", c.input}, {"metrics", metricsPath}, {"valid_limit", limit}},
      {{"args", args}});
  argv[0] = absoluteProgram(argv[0]);
  SandboxLimits limits = caseLimits(config_.limits);
  limits.timeoutSeconds = timeoutFor(c);
  limits.cpuSeconds = config_.limits.cpuSeconds;
  limits.keepOutputBytes = config_.limits.outputKb << 10;
  if (b.counted) countedRun(b, runDir, argv, limits, timeoutKnown(c));
  if (b.sanitized) {
    limits.addressSpaceBytes = RLIM_INFINITY;  // the shadow memory is reserved, not used
    limits.timeoutSeconds *= 5;
    limits.cpuSeconds *= 5;
    limits.env = {"ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=0",
                  "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1"};
  }
  r.load = loadAverage();
  const SandboxResult s = runAsItsOwn(argv, runDir, limits, "case " + c.name);
  r.runSeconds = s.wallSeconds;
  r.sandbox = s.containment;
  r.outcome = outcomeOfRun(s, r.detail);
  if (r.outcome != Outcome::Ok) return r;
  if (config_.metrics.fromProgram) {
    if (!readProgramMetrics(metricsPath, r)) return r;
  } else {
    // No harness: the cost is the sandbox's CPU time (or the counts below).
    r.metrics.pipelines = {{"cpu", s.cpuSeconds}};
  }
  if (!config_.check.empty() && reference) {
    try {
      r.metrics.output = wholeOutput(runDir, c);
    } catch (const Error& e) {
      r.outcome = Outcome::BadOutput;
      r.detail = e.what();
      return r;
    }
    checkOutput(r, c, runDir, r.metrics.output);
    if (r.outcome != Outcome::Ok) {
      r.outcome = Outcome::BadOutput;
      r.detail = "the check rejects the unmodified program's own output: " + r.detail;
      return r;
    }
  } else if (!config_.check.empty()) {
    const auto refs = db_.referenceRuns(referenceKey(c.name), 1);
    if (refs.empty())
      throw Error("case '" + c.name + "': no reference run to check the output against");
    // (A check that cannot start throws: the config's fault, not the variant's.)
    checkOutput(r, c, runDir, metricsFromJson(refs.back().metricsJson).output);
    if (r.outcome != Outcome::Ok) return r;
  }
  if (b.counted) {
    try {
      r.metrics.pipelines = countedCosts(b, c, runDir, &r.metrics.lines);
    } catch (const InfrastructureError&) {
      throw;
    } catch (const Error& e) {
      r.outcome = Outcome::BadMetrics;
      r.detail = e.what();
      return r;
    }
  }
  // (The `valid` rule, when there is one, readProgramMetrics applied.)
  return r;
}

}  // namespace kfgi
