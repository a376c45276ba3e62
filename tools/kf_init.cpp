// kf-init: a starter target config for a program, from its build's compile database and link
// command (see docs/targets.md).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/error.h"
#include "kfgi/starter.h"

namespace fs = std::filesystem;

namespace {

// NAME=INPUT, or NAME alone for a program that reads no input.
std::pair<std::string, std::string> caseOf(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos && !spec.empty()) return {spec, ""};
  if (eq == 0 || eq + 1 == spec.size()) {
    throw kfgi::Error("case '" + spec + "': expected NAME=INPUT (or NAME, without input)");
  }
  return {spec.substr(0, eq), spec.substr(eq + 1)};
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-init: write a starter target config for a program: the build's compile command of the files\n"
      "to mutate (compile_commands.json), the program's link with the rest prebuilt (ninja or CMake's\n"
      "link.txt), a run command and the cases. Then name kernels and pipelines in index.functions."};
  kfgi::StarterOptions o;
  std::string buildDir = "build", out;
  std::vector<std::string> train, test;
  bool force = false;
  o.run = "{binary} -i {input} --metrics {metrics} {args}";
  app.add_option("--name", o.name, "the target's name")->required();
  app.add_option("--file", o.files, "a file to mutate (repeat for several)")->required();
  app.add_option("--program", o.program, "the build target that links the program");
  app.add_option("-p", buildDir, "the build folder with compile_commands.json")
      ->capture_default_str();
  app.add_option("--link", o.link,
                 "the link command, run in the build folder (instead of --program)");
  app.add_option("--run", o.run, "how a case runs (placeholders {binary} {input} {metrics} {args})")
      ->capture_default_str();
  app.add_flag("--no-metrics", o.noMetrics,
               "the program writes no metrics JSON: metrics: none (the engine measures the cost)");
  app.add_option("--accuracy", o.accuracy,
                 "where the metrics JSON keeps the accuracy, a dotted path (lower is better)")
      ->capture_default_str();
  app.add_option("--check", o.check,
                 "compares a variant's output with the unmodified program's ({output} {expected})");
  app.add_option("--output", o.output,
                 "the file the program writes its result to, relative to the folder it runs in "
                 "(default: its standard output)");
  app.add_option("--case", train, "a training case, NAME=INPUT, or NAME for no input (repeat)")
      ->required();
  app.add_option("--test-case", test, "a held-out case, NAME=INPUT or NAME (repeat)");
  app.add_option("--out", out, "the config to write (default configs/NAME.yaml)");
  app.add_flag("--force", force, "replace an existing config");
  if (auto stop = kfgi::cli::parse(app, "kf-init", argc, argv)) return *stop;
  if (out.empty()) out = "configs/" + o.name + ".yaml";
  if (fs::exists(out) && !force) throw kfgi::Error(out + ": exists (--force replaces it)");
  o.root = fs::current_path().string();
  o.buildDir = fs::absolute(buildDir).string();
  o.configPath = out;
  for (const auto& c : train) o.trainCases.push_back(caseOf(c));
  for (const auto& c : test) o.testCases.push_back(caseOf(c));
  const std::string text = kfgi::starterConfig(o);
  // Written beside its place and loaded as every tool will load it before it takes that place.
  if (!fs::path(out).parent_path().empty()) fs::create_directories(fs::path(out).parent_path());
  const std::string tmp = out + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream f(tmp);
    f << text;
    if (!f.flush()) throw kfgi::Error(tmp + ": cannot write");
  }
  try {
    kfgi::loadTargetConfig(tmp);
  } catch (const std::exception& e) {
    fs::remove(tmp);
    throw kfgi::Error(std::string("the config as written does not load (check --run, --check "
                                  "and the cases); nothing written: ") +
                      e.what());
  }
  fs::rename(tmp, out);
  std::cerr << "kf-init: wrote " << out << " (" << o.files.size()
            << " file(s) to mutate); next: kf-index --config " << out << ", then kf-eval --config "
            << out << " --reference, then kf-search --novelty --config " << out << "\n";
  return 0;
} catch (const std::exception& e) {
  return kfgi::cli::fail("kf-init", e);
}
