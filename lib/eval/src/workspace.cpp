// A variant's workspace and its build: the files written, each unit compiled (counted or
// sanitized when asked), the line weights of counted objects, the link.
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
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

namespace {
// A zombie (killed, not yet reaped) counts as gone.
bool processRuns(pid_t pid) {
  if (kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const std::size_t close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'Z';
}
}  // namespace

// Workspaces are named HASH-PID-N: one whose evaluator process is gone was left by a killed run.
void Evaluator::removeAbandonedWorkspaces() const {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(config_.workdir, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t a = name.find('-'), b = a == std::string::npos ? a : name.find('-', a + 1);
    if (b == std::string::npos || !e.is_directory(ec)) continue;
    const std::string pid = name.substr(a + 1, b - a - 1);
    if (pid.empty() || pid.size() > 9 || !std::all_of(pid.begin(), pid.end(), ::isdigit)) continue;
    if (!processRuns(static_cast<pid_t>(std::stol(pid)))) fs::remove_all(e.path(), ec);
  }
}

std::shared_ptr<Evaluator::Workspace> Evaluator::newWorkspace(const std::string& hash) const {
  const fs::path dir = fs::path(config_.workdir) / (hash + "-" + std::to_string(getpid()) + "-" +
                                                    std::to_string(counter_.fetch_add(1)));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto ws = std::make_shared<Workspace>();
  ws->path = dir.string();
  ws->keep = keep_;
  // As root, variants run as users of their own, who must reach their workspace through the
  // workdir. Without root they run as this user: the workdir's mode is not ours to change.
  if (geteuid() == 0) {
    fs::permissions(config_.workdir, fs::perms::owner_all | fs::perms::group_read |
                                         fs::perms::group_exec | fs::perms::others_read |
                                         fs::perms::others_exec);
  }
  return ws;
}

std::vector<std::string> countedBuildFlags() {
  return {"--coverage", "-fprofile-update=single", "-g", "-gdwarf-4"};
}

namespace {
// What each line of the mutated files costs: the instructions emitted for it, from the objects'
// line tables (objdump -l).
LineWeights lineWeightsOf(const std::vector<std::string>& objects, const std::string& workspace,
                          const std::vector<std::string>& mutated, const SandboxLimits& limits,
                          const TargetConfig::InstructionWeights& weights) {
  LineWeights all;
  SandboxLimits dump = limits;
  dump.keepOutputBytes = 512u << 20;
  for (const auto& object : objects) {
    const SandboxResult r = runStarted(
        {absoluteProgram("objdump"), "-d", "-l", "--inlines", "--no-show-raw-insn", object},
        workspace, dump, "objdump");
    if (r.end != SandboxResult::End::Exited || r.exitCode != 0) {
      throw Error("objdump of " + object + " failed: " + firstError(r.stderrTail));
    }
    const LineWeights w = lineWeights(r.stdoutTail, mutated, weights);
    for (const auto& [file, lines] : w.weight) {
      for (const auto& [line, n] : lines) all.weight[file][line] += n;
    }
    for (const auto& [file, lines] : w.function) {
      for (const auto& [line, f] : lines) all.function[file][line] = f;
    }
    for (const auto& [file, lines] : w.calls) {
      for (const auto& [line, callees] : lines)
        all.calls[file][line].insert(callees.begin(), callees.end());
    }
  }
  return all;
}
}  // namespace

// Every file of the variant is written before anything compiles, and the target's own unindexed
// headers beside them: a translation unit sees the variant's headers, never the originals.
std::vector<std::string> Evaluator::writeSources(const Variant& v, Built& b) const {
  const fs::path ws(b.workspace);
  std::vector<std::string> paths, own;
  {
    // (Outside the write's try: a compile command that cannot list the includes is the config's
    // fault, named as such, not the machine's.)
    std::lock_guard<std::mutex> lock(fingerprintMutex_);
    own = dependencies().ownHeaders;
  }
  try {
    for (const auto& [path, text] : v.files) {
      const fs::path src = ws / "src" / path;
      fs::create_directories(src.parent_path());
      writeTextFile(src, text);
      paths.push_back(path);
      if (b.counted)
        b.mutated.push_back(path);  // a header's lines are counted in the units that include it
    }
    for (const auto& h : own) {
      if (v.files.count(h)) continue;
      fs::create_directories((ws / "src" / h).parent_path());
      fs::copy_file(fs::path(config_.root) / h, ws / "src" / h,
                    fs::copy_options::overwrite_existing);
    }
  } catch (const std::exception& e) {
    throw InfrastructureError("writing the variant " + v.hash + " into " + b.workspace + ": " +
                              e.what() + "; nothing stored for this variant");
  }
  return paths;
}

namespace {
const std::vector<std::string>& sanitizerCompileFlags() {
  static const std::vector<std::string> flags{"-g", "-fno-omit-frame-pointer",
                                              "-fsanitize=address,undefined",
                                              "-fno-sanitize-recover=undefined"};
  return flags;
}
}  // namespace

Evaluator::Built Evaluator::build(const Variant& v, bool counted, bool sanitized) {
  Built b;
  b.counted = counted;
  b.sanitized = sanitized;
  b.dir = newWorkspace(v.hash);
  b.workspace = b.dir->path;
  const fs::path ws(b.workspace);
  std::vector<std::string> objects;
  const SandboxLimits limits = buildLimits();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> paths = writeSources(v, b);
  int k = 0;
  for (const auto& path : paths) {
    if (isHeader(path)) continue;
    const fs::path src = ws / "src" / path;
    const std::string object = (ws / ("variant" + std::to_string(k++) + ".o")).string();
    auto argv = commandLine(config_.compile, {{"source", src.string()}, {"object", object}});
    const std::vector<std::string> safety = safetyFlags(argv[0]);
    const std::vector<std::string> overlay = overlayFlags(argv, config_.root, ws / "src", paths);
    argv.insert(argv.begin() + 1, overlay.begin(), overlay.end());
    argv.insert(argv.begin() + 1, safety.begin(), safety.end());
    argv[0] = absoluteProgram(argv[0]);
    if (counted) {
      const std::vector<std::string> flags = countedBuildFlags();
      argv.insert(argv.end(), flags.begin(), flags.end());
      b.notes.push_back(object.substr(0, object.size() - 2) + ".gcno");
    }
    if (sanitized)
      argv.insert(argv.end(), sanitizerCompileFlags().begin(), sanitizerCompileFlags().end());
    const SandboxResult r = runStarted(argv, b.workspace, limits, "compile");
    failIfKilled("compile of " + path + ": the compiler was", r);
    if (r.end != SandboxResult::End::Exited || r.exitCode != 0) {
      failIfOutOfSpace("compile of " + path, firstError(r.stderrTail), b.workspace);
      b.outcome = Outcome::BuildFailed;
      b.detail =
          r.end == SandboxResult::End::TimedOut ? "compiler timed out" : firstError(r.stderrTail);
      b.compileSeconds = seconds(t0);
      return b;
    }
    objects.push_back(object);
  }
  if (objects.empty())
    throw Error(config_.path +
                ": index.files holds headers only; nothing to compile (list a .cpp)");
  if (counted)
    b.weights = lineWeightsOf(objects, b.workspace, b.mutated, limits, config_.instructionWeights);
  b.compileSeconds = seconds(t0);
  const auto t1 = std::chrono::steady_clock::now();
  b.binary = (ws / "target").string();
  auto argv = commandLine(config_.link, {{"binary", b.binary}},
                          {{"object", objects}, {"objects", objects}});
  argv[0] = absoluteProgram(argv[0]);
  if (counted) argv.push_back("--coverage");
  if (sanitized) argv.push_back("-fsanitize=address,undefined");
  const SandboxResult r = runStarted(argv, b.workspace, limits, "link");
  b.linkSeconds = seconds(t1);
  failIfKilled("link: the linker was", r);
  if (r.end != SandboxResult::End::Exited || r.exitCode != 0 || !fs::exists(b.binary)) {
    failIfOutOfSpace("link", firstError(r.stderrTail), b.workspace);
    b.outcome = Outcome::BuildFailed;
    b.detail = "link: " + firstError(r.stderrTail);
    return b;
  }
  b.outcome = Outcome::Ok;
  return b;
}

}  // namespace kfgi
