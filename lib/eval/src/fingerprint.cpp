// What a stored result is the result of: the build and case settings, the prebuilt files and
// the headers the units include, hashed into the cache's keys (so that it can never be stale).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eval_internal.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/memory.h"
#include "kfgi/sandbox.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

namespace {
// A file's content hash, or of every regular file under a folder (by relative path, sorted);
// "missing" when there is nothing.
std::string contentFingerprint(const std::string& path) {
  auto fileHash = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw Error(p.string() + ": cannot read it to fingerprint the settings");
    return contentHash(bytes.str());
  };
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return fileHash(path);
  if (!fs::is_directory(path, ec)) return "missing";
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(path)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), path));
  }
  std::sort(files.begin(), files.end());
  std::string all;
  for (const auto& f : files)
    all += f.generic_string() + '\0' + fileHash(fs::path(path) / f) + '\n';
  return contentHash(all);
}
}  // namespace

namespace {
// The files a make rule (the compiler's -M output) names after its target's colon.
std::vector<std::string> ruleDependencies(const std::string& rule) {
  std::vector<std::string> out;
  std::string cur;
  bool afterColon = false;
  for (std::size_t i = 0; i < rule.size(); ++i) {
    char ch = rule[i];
    if (ch == '\\' && i + 1 < rule.size()) {
      const char next = rule[i + 1];
      if (next == '\n' || next == '\r') {  // a continued line
        ch = ' ';
        ++i;
        if (next == '\r' && i + 1 < rule.size() && rule[i + 1] == '\n') ++i;
      } else if (next == ' ' || next == '#') {  // an escaped space or hash in a name
        cur += next;
        ++i;
        continue;
      }
    }
    if (!afterColon) {
      afterColon = ch == ':' &&
                   (i + 1 == rule.size() || std::isspace(static_cast<unsigned char>(rule[i + 1])));
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(ch))) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
}  // namespace

const Evaluator::Dependencies& Evaluator::dependencies() const {
  if (dependencies_) return *dependencies_;
  const fs::path root = fs::path(config_.root).lexically_normal();
  std::set<std::string> indexed, seen;
  for (const auto& f : index_.files) indexed.insert((root / f.path).lexically_normal().string());
  const auto ws = newWorkspace("deps");
  const SandboxLimits limits = buildLimits();
  Dependencies d;
  int k = 0;
  for (const auto& f : index_.files) {
    if (isHeader(f.path)) continue;
    const std::string depFile = ws->path + "/unit" + std::to_string(k++) + ".d";
    auto argv = commandLine(
        config_.compile, {{"source", (root / f.path).string()}, {"object", ws->path + "/unit.o"}});
    argv[0] = absoluteProgram(argv[0]);
    argv.insert(argv.end(), {"-M", "-MF", depFile});
    const SandboxResult r =
        runStarted(argv, ws->path, limits, "listing what " + f.path + " includes");
    std::ifstream in(depFile, std::ios::binary);
    if (r.end != SandboxResult::End::Exited || r.exitCode != 0 || !in) {
      failIfOutOfSpace("listing what " + f.path + " includes", firstError(r.stderrTail), ws->path);
      throw Error(config_.path + ": " + f.path +
                  " does not compile as it is (its compile command with -M, which lists the files "
                  "it includes for the cache's key): " +
                  firstError(r.stderrTail));
    }
    const std::string rule(std::istreambuf_iterator<char>(in), {});
    for (const auto& dep : ruleDependencies(rule)) {
      fs::path p = fs::path(dep).is_absolute() ? fs::path(dep) : fs::path(ws->path) / dep;
      p = p.lexically_normal();
      if (indexed.count(p.string()) || !seen.insert(p.string()).second) continue;
      d.files.emplace_back(p.string(), contentFingerprint(p.string()));
      const fs::path rel = p.lexically_relative(root);
      if (!rel.empty() && *rel.begin() != ".." && isHeader(rel.string()))
        d.ownHeaders.push_back(rel.generic_string());
    }
  }
  std::sort(d.files.begin(), d.files.end());
  dependencies_ = std::move(d);
  return *dependencies_;
}

namespace {
// What decides a counted cost, for the fingerprint (`list` writes a named list of arguments).
template <typename List>
std::string countedSettings(const TargetConfig& config, const List& list) {
  std::string text;
  text += list("gcov", config.gcov);
  // Counters cleared before each run: results counted before (a reference measured N times
  // in one folder added its runs up) are not answered from the cache.
  text += "counters: per run\n";
  text += list("counted flags", countedBuildFlags());
  // (Only when set, so that the keys of configs without them stay what they were.)
  if (config.instructionWeights.given()) {
    std::ostringstream w;
    w << std::setprecision(17) << "instruction weights: memory " << config.instructionWeights.memory
      << " divide " << config.instructionWeights.divide << '\n';
    text += w.str();
  }
  if (config.memory.simulate != TargetConfig::Memory::Simulate::None) {
    // ("/2": a call that comes back into the mutated files charged only its share outside.)
    std::ostringstream w;
    w << std::setprecision(17)
      << (config.memory.everyRun() ? "memory: every run/2" : "memory: calibrated/2")
      << ", misses d1 " << config.memory.d1Miss << " ll " << config.memory.llMiss << '\n';
    text += w.str() + list("simulated by", callgrindArgs(config.memory, "callgrind.out"));
    if (config.memory.calibrated()) text += list("calibrated with", config.memory.calibrationArgs);
  }
  for (const auto& [name, role] : config.functions)
    text += "function:" + name + "=" + role.pipeline + '\n';
  return text;
}
}  // namespace

std::string Evaluator::settingsFingerprint(const std::string& caseName) const {
  const TestCase* c = caseName.empty() ? nullptr : selectCases({caseName}).front();
  std::lock_guard<std::mutex> lock(fingerprintMutex_);
  auto portable = [&](std::string s) {  // the checkout's own paths as placeholders
    const std::pair<std::string, std::string> places[] = {{config_.buildDir, "{build}"},
                                                          {config_.root, "{root}"}};
    for (const auto& [path, token] : places) {
      if (path.empty()) continue;
      for (std::size_t p; (p = s.find(path)) != std::string::npos;)
        s.replace(p, path.size(), token);
    }
    return s;
  };
  auto list = [&](const std::string& name, const std::vector<std::string>& v) {
    std::string out = name + ":";
    for (const auto& a : v) out += portable(a) + '\x1f';
    return out + '\n';
  };
  if (buildFingerprint_.empty()) {
    std::string text =
        list("compile", config_.compile) + list("link", config_.link) + list("run", config_.run);
    for (const auto& p : config_.prebuilt)
      text += "prebuilt:" + portable(p) + "=" + contentFingerprint(p) + '\n';
    if (!config_.compile.empty()) text += list("safety", safetyFlags(config_.compile[0]));
    // How a variant is built: every file written first, headers only included, the variant's
    // copies ahead of the originals on the include path (overlayFlags). Bump when that changes.
    text += "build scheme: 2\n";
    text += "cost:" + config_.cost + '\n';
    if (counting()) text += countedSettings(config_, list);
    const MetricsContract& m = config_.metrics;
    text += list("metrics", {m.accuracy, m.pipelines});
    // (Only when set, so that the keys of configs without them stay what they were.)
    if (!m.fromProgram) text += "metrics: none\n";
    if (m.fromProgram && config_.accuracyFromCheck()) text += "accuracy: check\n";
    if (config_.valid.given()) {
      text += "valid:" + config_.valid.metric() + (config_.valid.atLeast ? ">=" : "<=") +
              std::to_string(config_.valid.bound) + '\n';
    }
    // (The reference's own output is checked too since "check/2": its accuracy is the checker's.)
    if (!config_.check.empty()) {
      text += list("check/2", config_.check);
      if (!config_.output.empty()) text += "output:" + config_.output + '\n';
      // A checker that is a file of the project (a script) counts by its content, as a prebuilt.
      if (fs::is_regular_file(config_.check[0]))
        text += "check program:" + contentFingerprint(config_.check[0]) + '\n';
    }
    // Every file the units include that is not indexed (an indexed one is in the variant's hash).
    for (const auto& [path, hash] : dependencies().files)
      text += "includes:" + portable(path) + "=" + hash + '\n';
    std::ostringstream l;
    l << "limits:" << config_.limits.addressSpaceMb << ' ' << config_.limits.cpuSeconds << ' '
      << config_.limits.fileSizeMb << ' ' << config_.limits.outputKb << ' '
      << config_.limits.processes << '\n';
    buildFingerprint_ = contentHash(text + l.str());
  }
  if (!c) return buildFingerprint_;
  auto it = caseFingerprint_.find(c->name);
  if (it == caseFingerprint_.end()) {
    prepare(*c);
    const std::string text =
        buildFingerprint_ + '\n' + list("args", c->args) + "input:" + contentFingerprint(c->input);
    it = caseFingerprint_.emplace(c->name, contentHash(text)).first;
  }
  return it->second;
}

std::string Evaluator::resultKey(const std::string& hash, const std::string& caseName) const {
  return hash + (counting() ? "+counts" : "") + "@" + settingsFingerprint(caseName);
}
std::string Evaluator::referenceKey(const std::string& caseName) const {
  return caseName + (counting() ? "+counts" : "") + "#" + referenceHash_ + "@" +
         settingsFingerprint(caseName);
}

}  // namespace kfgi
