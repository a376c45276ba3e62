// What the evaluator's translation units (eval.cpp, workspace.cpp, run_case.cpp, counted.cpp,
// fingerprint.cpp, reference.cpp, metrics_json.cpp) share and its public header does not show:
// helpers of eval.cpp, and the definition of a variant's workspace.
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "kfgi/eval.h"
#include "kfgi/sandbox.h"

namespace kfgi::detail {

// Expands placeholders; an argument that is exactly "{args}" or "{objects}" becomes a list.
std::vector<std::string> commandLine(
    const std::vector<std::string>& pattern, const std::map<std::string, std::string>& vars,
    const std::map<std::string, std::vector<std::string>>& lists = {});
// A program named without a folder, looked up as a shell would.
std::string absoluteProgram(const std::string& program);
// The first error of a compiler's or linker's output.
std::string firstError(const std::string& text);
// A checker's refusal or crash as a message shows it (checkerMessage in eval.cpp).
std::string checkerMessage(const std::string& text);
// The limits of a build step.
SandboxLimits buildLimits();
// An InfrastructureError naming `what` when `message` or the disk says there is no space.
void failIfOutOfSpace(const std::string& what, const std::string& message, const std::string& dir);
// The include flags that put the variant's copies (under `copies`) ahead of the originals.
std::vector<std::string> overlayFlags(const std::vector<std::string>& argv,
                                      const std::filesystem::path& root,
                                      const std::filesystem::path& copies,
                                      const std::vector<std::string>& paths);
// The value at a dotted path of a JSON object, or null.
const nlohmann::json* at(const nlohmann::json& j, const std::string& dotted);
// Runs a command in the sandbox, retrying a start that failed for want of resources.
SandboxResult runStarted(const std::vector<std::string>& argv, const std::string& dir,
                         const SandboxLimits& limits, const std::string& what);

double seconds(std::chrono::steady_clock::time_point since);
double loadAverage();
// Throws an InfrastructureError when a build step was killed from outside (not its own doing).
void failIfKilled(const std::string& what, const SandboxResult& r);
// Runs a variant's program as a user of its own, again when its end was the machine's doing.
SandboxResult runAsItsOwn(const std::vector<std::string>& argv, const std::string& dir,
                          SandboxLimits limits, const std::string& what);
// The outcome of a case's run (and its detail) from how the sandbox saw it end.
Outcome outcomeOfRun(const SandboxResult& r, std::string& detail);

}  // namespace kfgi::detail

namespace kfgi {

// A variant's folder under the work folder, removed with its last user unless kept.
struct Evaluator::Workspace {
  std::string path;
  bool keep = false;
  ~Workspace() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(path, ec);
  }
};

}  // namespace kfgi
