#include "kfgi/eval.h"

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
#include "kfgi/sandbox.h"
#include "kfgi/shell.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

std::vector<std::string> safetyFlags(const std::string& compiler) {
  const std::string name = fs::path(compiler).filename().string();
  const std::vector<std::string> both = {"-Werror=return-type", "-Werror=uninitialized",
                                         "-Werror=shift-count-overflow",
                                         "-Werror=shift-count-negative"};
  std::vector<std::string> out = both;
  if (name.find("clang") != std::string::npos) {
    out.insert(out.end(), {"-Werror=division-by-zero", "-Werror=sometimes-uninitialized"});
  } else if (name.find("g++") != std::string::npos || name.find("gcc") != std::string::npos) {
    out.insert(out.end(), {"-Werror=div-by-zero", "-Werror=aggressive-loop-optimizations",
                           "-Werror=init-self"});
  } else {
    auto endsWith = [&](const std::string& tail) {
      return name.size() >= tail.size() &&
             name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    // The system's c++ or cc (either of the two), else a compiler we do not know (nvcc, icx):
    // its flags are the config's alone.
    if (!(name == "c++" || name == "cc" || endsWith("-c++") || endsWith("-cc"))) out.clear();
  }
  return out;
}

namespace detail {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double loadAverage() {
  double l[1] = {0};
  return getloadavg(l, 1) == 1 ? l[0] : 0;
}

// Expands placeholders; an argument that is exactly "{args}" or "{objects}" becomes a list.
std::vector<std::string> commandLine(const std::vector<std::string>& pattern,
                                     const std::map<std::string, std::string>& vars,
                                     const std::map<std::string, std::vector<std::string>>& lists) {
  std::vector<std::string> out;
  for (const auto& p : pattern) {
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      const auto it = lists.find(p.substr(1, p.size() - 2));
      if (it != lists.end()) {
        out.insert(out.end(), it->second.begin(), it->second.end());
        continue;
      }
    }
    out.push_back(expand(p, vars));
  }
  return out;
}

// A program named without a folder, looked up as a shell would: on this process's PATH (the
// sandbox runs it by its path, with an environment of its own), then the system's folders.
std::string absoluteProgram(const std::string& program) {
  if (program.empty() || program.find('/') != std::string::npos) return program;
  std::vector<std::string> dirs;
  if (const char* path = std::getenv("PATH")) {
    std::istringstream in(path);
    for (std::string d; std::getline(in, d, ':');) dirs.push_back(d.empty() ? "." : d);
  }
  dirs.insert(dirs.end(), {"/usr/local/bin", "/usr/bin", "/bin"});
  for (const auto& d : dirs) {
    const fs::path p = fs::path(d) / program;
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0)
      return fs::absolute(p, ec).string();
  }
  return program;
}

// The line of a tool's messages that says what went wrong, fit to store and show (valid UTF-8).
// The linker's causes carry no "error" and come before the driver's summary ("collect2: error:
// ld returned 1 exit status"), which says nothing of the cause: the cause wins.
std::string firstError(const std::string& text) {
  std::istringstream in(text);
  std::string line, error, linkerCause, fallback;
  while (std::getline(in, line)) {
    if (linkerCause.empty() && (line.find("multiple definition") != std::string::npos ||
                                line.find("undefined reference") != std::string::npos)) {
      linkerCause = line;
    }
    if (error.empty() && line.find("error") != std::string::npos) error = line;
    if (fallback.empty() && !line.empty()) fallback = line;
  }
  const bool summary = error.find("ld returned") != std::string::npos;
  return printableUtf8(!linkerCause.empty() && (error.empty() || summary) ? linkerCause
                       : !error.empty()                                   ? error
                                                                          : fallback);
}

// What a checker that refuses (or crashes) says, shown safely: its error line, and for a Python
// traceback its last line, the exception itself (the first, "Traceback (most recent call
// last):", says nothing).
std::string checkerMessage(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  bool traceback = false;
  while (std::getline(in, line)) {
    if (line.rfind("Traceback (most recent call last):", 0) == 0) traceback = true;
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return shownText(traceback ? "(Python traceback) " + last : firstError(text), 400);
}

// Whether a failure (its message) was the machine's lack of space, not the variant's doing:
// the message says so, or the filesystem of `dir` has (nearly) nothing left.
bool outOfSpace(const std::string& message, const std::string& dir) {
  if (message.find("No space left on device") != std::string::npos ||
      message.find("Disk quota exceeded") != std::string::npos)
    return true;
  struct statvfs v{};
  if (statvfs(dir.c_str(), &v) != 0) return false;
  return static_cast<unsigned long long>(v.f_bavail) * v.f_frsize < (1ull << 20);
}

// A compiler or linker killed by a signal was killed from outside (the sandbox's own limits end
// it by time, or make it fail with a message): the machine's doing, not the variant's.
void failIfKilled(const std::string& what, const SandboxResult& r) {
  if (r.end != SandboxResult::End::Signaled) return;
  throw InfrastructureError(what + " killed by signal " + std::to_string(r.signal) + " (" +
                            strsignal(r.signal) + "); nothing stored for this variant");
}

// What a compile, link or include listing may use.
SandboxLimits buildLimits() {
  SandboxLimits limits;
  limits.timeoutSeconds = 300;
  limits.addressSpaceBytes = 8ull << 30;
  limits.processes = 256;
  return limits;
}

// Refuses to store a failure that the machine, not the variant, caused.
void failIfOutOfSpace(const std::string& what, const std::string& message, const std::string& dir) {
  if (outOfSpace(message, dir)) {
    throw InfrastructureError(what + ": no space left under " + dir +
                              (message.empty() ? "" : " (" + message + ")") +
                              "; nothing stored for this variant: free space and run again");
  }
}

// Flags that make a compile see the variant's copies of the indexed files before the originals:
// each -I folder under the root that holds an indexed file gets its copy in the workspace first,
// and quoted includes look in the copies' folders, then in the originals' (for the files next
// to an indexed one that are not indexed themselves).
std::vector<std::string> overlayFlags(const std::vector<std::string>& argv, const fs::path& root,
                                      const fs::path& copies,
                                      const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (std::size_t k = 1; k < argv.size(); ++k) {
    std::string dir;
    if (argv[k].rfind("-I", 0) == 0)
      dir = argv[k].size() > 2 ? argv[k].substr(2) : (k + 1 < argv.size() ? argv[k + 1] : "");
    if (dir.empty()) continue;
    const fs::path rel = fs::path(dir).lexically_normal().lexically_relative(root);
    if (rel.empty() || *rel.begin() == "..") continue;
    if (fs::exists(copies / rel)) out.push_back("-I" + (copies / rel).string());
  }
  std::set<std::string> folders;
  for (const auto& p : paths) folders.insert(fs::path(p).parent_path().string());
  for (const auto& f : folders) out.insert(out.end(), {"-iquote", (copies / f).string()});
  for (const auto& f : folders) out.insert(out.end(), {"-iquote", (root / f).string()});
  return out;
}

const json* at(const json& j, const std::string& dotted) {
  const json* cur = &j;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key =
        dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return cur;
}

// A sandbox that cannot start the program (the machine out of processes, say), or whose monitor
// died while the program ran, says nothing about the variant: try again a little later, then
// fail the evaluation rather than store it.
SandboxResult runStarted(const std::vector<std::string>& argv, const std::string& dir,
                         const SandboxLimits& limits, const std::string& what) {
  SandboxResult s;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::seconds(2 * attempt));
    s = runSandboxed(argv, dir, limits);
    if (s.end != SandboxResult::End::StartFailed && s.end != SandboxResult::End::MonitorLost)
      return s;
    if (s.end == SandboxResult::End::MonitorLost)
      std::fprintf(stderr, "kfgi: %s: %s, run again\n", what.c_str(),
                   printableUtf8(s.stderrTail).c_str());
  }
  throw InfrastructureError(
      what + ": the sandbox " +
      (s.end == SandboxResult::End::MonitorLost ? "lost the run of " : "could not start ") +
      argv[0] + " (" + printableUtf8(s.stderrTail) +
      ") in three tries; nothing stored for this variant");
}

// What the machine, not the program, made of a run: "" when the run's end is the program's own.
// Killed at its timeout while it mostly waited for a CPU (or, runnable, had hardly had one):
// starved by the machine's load. Killed by SIGKILL while the kernel's out-of-memory killer
// killed a process: the machine's memory ran out.
std::string machineCause(const SandboxResult& s, const SandboxLimits& limits) {
  if (s.machineOutOfMemory) {
    return "killed by SIGKILL while the machine ran out of memory (the kernel's out-of-memory "
           "killer killed a process meanwhile)";
  }
  if (!starvedByLoad(s, limits.timeoutSeconds)) return "";
  char said[200];
  std::snprintf(said, sizeof said,
                "killed at its %.0f s timeout after %.1f s of CPU, %.1f s waiting for one%s",
                limits.timeoutSeconds, s.cpuSeconds, s.waitSeconds,
                s.runnable ? ", still waiting at the kill" : "");
  return std::string("starved by the machine's load (") + said + ")";
}

// A run whose end was the machine's doing (machineCause) would store the machine's state as the
// variant's (a cache poisoned by load or memory): run it again (a starved one with its timeout
// doubled), three times at most, then fail the evaluation rather than store it. (A busy loop
// gets starved too while the load lasts: it is stored once it has had its third.)
SandboxResult runAsItsOwn(const std::vector<std::string>& argv, const std::string& dir,
                          SandboxLimits limits, const std::string& what) {
  for (int attempt = 0;; ++attempt) {
    const SandboxResult s = runStarted(argv, dir, limits, what);
    const std::string cause = machineCause(s, limits);
    if (cause.empty()) return s;
    if (attempt == 3) {
      throw InfrastructureError(what + ": " + cause +
                                ", four times in a row; nothing stored for this variant");
    }
    std::fprintf(stderr, "kfgi: %s: %s, run again\n", what.c_str(), cause.c_str());
    if (s.machineOutOfMemory)
      std::this_thread::sleep_for(std::chrono::seconds(5));
    else
      limits.timeoutSeconds *= 2;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) fs::remove_all(e.path(), ec);
  }
}

Outcome outcomeOfRun(const SandboxResult& r, std::string& detail) {
  switch (r.end) {
    case SandboxResult::End::StartFailed:  // runStarted throws these and the next
    case SandboxResult::End::MonitorLost:
      detail = "could not start: " + r.stderrTail;
      return Outcome::BadExit;
    case SandboxResult::End::TimedOut:
      detail = "killed after " + std::to_string(static_cast<int>(r.wallSeconds)) + " s";
      if (r.usageKnown) {
        char cpu[64];
        std::snprintf(cpu, sizeof cpu, " (%.1f s of CPU)", r.cpuSeconds);
        detail += cpu;
      }
      return Outcome::Timeout;
    case SandboxResult::End::Signaled:
      detail = std::string("signal ") + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
      return Outcome::Crashed;
    case SandboxResult::End::Exited:
      if (r.exitCode != 0) {
        detail = "exit " + std::to_string(r.exitCode) + ": " + firstError(r.stderrTail);
        return Outcome::BadExit;
      }
      return Outcome::Ok;
  }
  return Outcome::BadExit;
}

}  // namespace detail

Evaluator::Evaluator(const TargetConfig& config, const Index& index, MutationDb& db)
    : config_(config), index_(index), db_(db) {
  if (!config.hasEvaluation())
    throw Error(config.path + ": no 'build' section: this config cannot evaluate variants");
  if (config.cases.empty()) throw Error(config.path + ": no test 'cases'");
  db.checkTarget(config.name, config.path);
  for (const auto& p : config.prebuilt) {
    if (!fs::exists(p))
      throw Error(config.path + ": prebuilt '" + p + "' is missing (build the project first)");
  }
  checkSourcesCurrent(config, index, db.path());
  referenceHash_ = applyPatch(Patch{}, index).hash;
  removeAbandonedWorkspaces();
}

void checkSourcesCurrent(const TargetConfig& config, const Index& index,
                         const std::string& dbPath) {
  for (const auto& f : index.files) {
    const fs::path onDisk = fs::path(config.root) / f.path;
    std::ifstream in(onDisk, std::ios::binary);
    if (!in) {
      throw Error(onDisk.string() + ": indexed file not found under the config's root " +
                  config.root + " (" + config.path + ": is 'root' right?)");
    }
    const std::string bytes(std::istreambuf_iterator<char>(in), {});
    if (bytes != f.content) {
      throw Error(f.path + ": differs on disk from its indexed copy in " + dbPath +
                  " (edited after kf-index?); a variant would be built from the old copy. Index "
                  "it again: kf-index --config " +
                  config.path + " --db " + dbPath);
    }
  }
}

std::vector<std::string> Evaluator::selectedCases(const std::vector<std::string>& names) const {
  std::vector<std::string> out;
  for (const TestCase* c : selectCases(names)) out.push_back(c->name);
  return out;
}

std::vector<const TestCase*> Evaluator::selectCases(const std::vector<std::string>& names) const {
  std::vector<const TestCase*> out;
  if (names.empty()) {  // every case but the full-length ones, which run only when named, the
                        // screen cases, which run before train cases, and the validation ones
    for (const auto& c : config_.cases) {
      if (c.role != CaseRole::Full && c.role != CaseRole::Screen && c.role != CaseRole::Validation)
        out.push_back(&c);
    }
    return out;
  }
  for (const auto& n : names) {
    const auto it = std::find_if(config_.cases.begin(), config_.cases.end(),
                                 [&](const TestCase& c) { return c.name == n; });
    if (it == config_.cases.end()) {
      std::string known;
      for (const auto& c : config_.cases) known += (known.empty() ? "" : ", ") + c.name;
      throw Error(config_.path + ": no case named '" + shownText(n) + "' (cases: " + known + ")");
    }
    if (std::find(out.begin(), out.end(), &*it) != out.end())
      throw Error("case '" + n + "' is named twice (each case runs once per variant)");
    out.push_back(&*it);
  }
  return out;
}

std::vector<const TestCase*> Evaluator::screenFor(const std::vector<const TestCase*>& cases) const {
  std::vector<const TestCase*> out;
  if (std::none_of(cases.begin(), cases.end(),
                   [](const TestCase* c) { return c->role == CaseRole::Train; }))
    return out;
  for (const auto& c : config_.cases) {
    if (c.role == CaseRole::Screen && std::find(cases.begin(), cases.end(), &c) == cases.end())
      out.push_back(&c);
  }
  return out;
}

std::vector<const TestCase*> Evaluator::withScreens(const std::vector<std::string>& names) const {
  const auto selected = selectCases(names);
  auto out = screenFor(selected);
  out.insert(out.end(), selected.begin(), selected.end());
  return out;
}

void Evaluator::prepare(const TestCase& c) const {
  if (c.input.empty() || fs::exists(c.input)) return;
  if (c.prepare.empty()) {
    throw Error(config_.path + ": case '" + c.name + "': its input " + c.input +
                " does not exist (and the case has no 'prepare' to make it)");
  }
  const std::string cmd = shellLine(c.prepare);
  if (std::system((cmd + " >/dev/null").c_str()) != 0 || !fs::exists(c.input)) {
    throw Error("case '" + c.name + "': preparing " + c.input + " failed: " + cmd);
  }
}

Evaluation Evaluator::evaluate(const Patch& patch, const std::vector<std::string>& caseNames) {
  return evaluateBatch({patch}, caseNames, 1).front();
}

// A variant of a batch as planned before anything is built: its code, what the cache holds.
struct Evaluator::Planned {
  Variant variant;
  std::optional<MutationDb::BuildRecord> build;
  std::vector<std::optional<MutationDb::CaseRecord>> stored;
  bool needsBuild = false;
  int firstWithHash = -1;  // an earlier patch of this batch with the same code
  double planSeconds = 0;  // applying the patch, cache look-ups
};

std::vector<Evaluator::Planned> Evaluator::planBatch(const std::vector<Patch>& patches,
                                                     const std::vector<const TestCase*>& cases) {
  std::vector<Planned> plans(patches.size());
  std::vector<std::string> hashes;
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const auto planStart = std::chrono::steady_clock::now();
    plans[k].variant = applyPatch(patches[k], index_);
    plans[k].planSeconds = seconds(planStart);
    hashes.push_back(plans[k].variant.hash);
  }
  const std::vector<int> first = firstWithSameHash(hashes);
  for (std::size_t k = 0; k < plans.size(); ++k) {
    Planned& p = plans[k];
    p.firstWithHash = first[k];
    if (p.firstWithHash >= 0) {
      p.planSeconds = 0;
      continue;
    }
    const auto lookStart = std::chrono::steady_clock::now();
    p.build = db_.findBuild(p.variant.hash + "@" + settingsFingerprint(""));
    bool allStored = p.build.has_value(), screenedOut = false;
    for (const TestCase* c : cases) {
      p.stored.push_back(db_.findCaseResult(resultKey(p.variant.hash, c->name), c->name));
      const auto& stored = p.stored.back();
      if (!screenedOut) allStored = allStored && stored.has_value();
      // A screen case it failed: the cases after it are never run.
      screenedOut =
          screenedOut || (c->role == CaseRole::Screen && stored && stored->outcome != Outcome::Ok);
    }
    p.needsBuild = !allStored && !(p.build && p.build->outcome != Outcome::Ok);
    p.planSeconds += seconds(lookStart);
  }
  return plans;
}

// Builds run ahead on `buildSlots` threads while the cases of earlier variants are timed on the
// caller's thread, one at a time, so that no two timed runs disturb each other. With a
// deterministic cost the runs need no quiet core: each thread also runs what it built.
class Evaluator::BuildAhead {
 public:
  BuildAhead(Evaluator& ev, std::vector<Planned>& plans, const std::vector<const TestCase*>& cases,
             int buildSlots)
      : ev_(ev), plans_(plans), cases_(cases), promises_(plans.size()), builds_(plans.size()) {
    for (std::size_t k = 0; k < plans.size(); ++k) {
      if (!plans[k].needsBuild) continue;
      queue_.push_back(k);
      builds_[k] = promises_[k].get_future();
    }
    runBeside_ = ev.counting();
    if (runBeside_) {
      for (const TestCase* c : cases) ev.prepare(*c);  // once, before threads could race to make it
    }
    for (int w = 0; w < std::max(1, buildSlots) + (runBeside_ ? 1 : 0); ++w)
      threads_.emplace_back([this] { work(); });
  }
  ~BuildAhead() { stopAndJoin(); }
  Built get(std::size_t k) { return builds_[k].get(); }
  // An evaluation failed: nothing more is built; waits for the builds under way.
  void stopAndJoin() {
    stop_ = true;
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
  }

 private:
  void work() {
    for (std::size_t q; !stop_ && (q = next_++) < queue_.size();) {
      const std::size_t k = queue_[q];
      try {
        Built b = ev_.build(plans_[k].variant, ev_.counting());
        for (std::size_t c = 0;
             runBeside_ && b.outcome == Outcome::Ok && c < cases_.size() && !stop_; ++c) {
          const auto& stored = plans_[k].stored[c];
          if (!stored) {
            b.ran[c] = ev_.runCase(b, *cases_[c],
                                   (fs::path(b.workspace) / ("case-" + cases_[c]->name)).string());
          }
          const Outcome o = stored ? stored->outcome : b.ran[c].outcome;
          if (cases_[c]->role == CaseRole::Screen && o != Outcome::Ok) break;  // screened out
        }
        promises_[k].set_value(std::move(b));
      } catch (...) {
        promises_[k].set_exception(std::current_exception());
      }
    }
  }

  Evaluator& ev_;
  std::vector<Planned>& plans_;
  const std::vector<const TestCase*>& cases_;
  std::vector<std::size_t> queue_;
  std::vector<std::promise<Built>> promises_;
  std::vector<std::future<Built>> builds_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  bool runBeside_ = false;
  std::vector<std::thread> threads_;
};

void Evaluator::finishPlanned(Planned& p, const Patch& patch, std::size_t k, BuildAhead& ahead,
                              const std::vector<const TestCase*>& cases,
                              const std::vector<std::string>& caseNames, Evaluation& e) {
  if (p.build && p.build->outcome != Outcome::Ok) {
    e.outcome = p.build->outcome;
    e.detail = p.build->detail;
    e.cached = true;
    ++cacheHits_;
    return;
  }
  Built b;
  if (p.needsBuild) {
    b = ahead.get(k);
    e.compileSeconds = b.compileSeconds;
    e.linkSeconds = b.linkSeconds;
    if (!p.build) {
      db_.storeBuild(e.hash + "@" + settingsFingerprint(""), printPatch(patch),
                     {b.outcome, b.detail, b.compileSeconds, b.linkSeconds});
    }
    if (b.outcome != Outcome::Ok) {
      e.outcome = b.outcome;
      e.detail = b.detail;
      return;
    }
  } else {
    e.cached = true;
    ++cacheHits_;
  }
  const auto afterBuild = std::chrono::steady_clock::now();
  double runTotal = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    CaseResult r;
    if (const auto& stored = p.stored[c]) {
      const auto& s = *stored;
      r = {s.caseName,   s.outcome, s.detail, s.sandbox, metricsFromJson(s.metricsJson),
           s.runSeconds, s.load,    true};
    } else {
      const auto ran = b.ran.find(c);
      r = ran != b.ran.end()
              ? ran->second
              : runCase(b, *cases[c],
                        (fs::path(b.workspace) / ("case-" + cases[c]->name)).string());
      runTotal += ran != b.ran.end() ? 0 : r.runSeconds;
      if (r.outcome != Outcome::Ok)
        failIfOutOfSpace("case " + r.caseName + " of " + e.hash, r.detail, b.workspace);
      r.metrics.lines.clear();  // kept for reference runs only
      db_.storeCaseResult(resultKey(e.hash, r.caseName),
                          {r.caseName, r.outcome, r.detail, metricsToJson(r.metrics), r.sandbox,
                           r.runSeconds, r.load});
    }
    const bool screen = cases[c]->role == CaseRole::Screen;
    if (e.outcome == Outcome::Ok && r.outcome != Outcome::Ok) {
      e.outcome = r.outcome;
      e.detail = r.caseName + ": " + r.detail;
      if (screen) e.detail.insert(0, "screen ");
    }
    (screen ? e.screen : e.cases).push_back(r);
    if (screen && r.outcome != Outcome::Ok) break;  // the cascade: the other cases are not run
  }
  b.dir.reset();
  // Everything but compiling, linking and the timed runs: planning, cache look-ups, preparing
  // inputs, storing, cleaning up.
  e.otherSeconds = p.planSeconds + std::max(0.0, seconds(afterBuild) - runTotal);
  if (config_.referenceEvery > 0 && runTotal > 0 &&
      ++runsSinceReference_ >= config_.referenceEvery) {
    runsSinceReference_ = 0;
    measureReference(caseNames, 1);
  }
}

std::vector<Evaluation> Evaluator::evaluateBatch(const std::vector<Patch>& patches,
                                                 const std::vector<std::string>& caseNames,
                                                 int buildSlots) {
  const auto cases = withScreens(caseNames);
  std::vector<Planned> plans = planBatch(patches, cases);
  BuildAhead ahead(*this, plans, cases, buildSlots);
  std::vector<Evaluation> out(patches.size());
  std::exception_ptr failure;
  for (std::size_t k = 0; k < plans.size() && !failure; ++k) {
    Evaluation& e = out[k];
    e.hash = plans[k].variant.hash;
    if (plans[k].firstWithHash >= 0) {
      e = out[static_cast<std::size_t>(plans[k].firstWithHash)];
      e.cached = true;
      e.compileSeconds = e.linkSeconds = e.otherSeconds = 0;
      for (auto& c : e.cases) c.cached = true;
      ++cacheHits_;
      continue;
    }
    try {
      finishPlanned(plans[k], patches[k], k, ahead, cases, caseNames, e);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  ahead.stopAndJoin();
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace kfgi
