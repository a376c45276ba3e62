// kf-eval: build and run one patch's variant on the target's test cases (or measure the
// reference), and print its metrics and gains as JSON.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/executor.h"
#include "kfgi/patch.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace kfgi;

namespace {
json gainsJson(const Evaluator& ev, const Evaluation& e) {
  json out = json::array();
  for (const auto& c : e.cases) {
    if (c.outcome != Outcome::Ok) continue;
    out.push_back(
        json::parse(caseGainsToJson(gains(ev.reference(c.caseName), c.metrics, c.caseName,
                                          ev.config().accuracyObjective.higherIsBetter))));
  }
  return out;
}
// The reference's metrics of the cases measureReference measured.
void printReference(const Evaluator& ev, const std::vector<std::string>& cases) {
  json out = json::object();
  for (const auto& name : ev.selectedCases(cases))
    out[name] = json::parse(metricsToJson(ev.reference(name)));
  std::cout << json{{"reference", out}}.dump(2) << "\n";
}
}  // namespace

int main(int argc, char** argv) try {
  // The executors' protocol (lib/eval/executor.h): kf-eval --worker ARGS.
  if (argc > 1 && std::string(argv[1]) == "--worker") {
    workerEndsWithParent();
    runWorker(workerJobFromArgs({argv + 2, argv + argc}), std::cout);
    return 0;
  }
  CLI::App app{
      "kf-eval: evaluate one patch (build the mutated files, link, run the test cases in a sandbox),\n"
      "or measure the unmodified reference; prints metrics and gains as JSON."};
  std::string configPath, dbPath, executor = "local", sshLoginFile;
  std::vector<std::string> patchPaths;
  std::vector<std::string> cases;
  bool reference = false, keep = false;
  int repeats = 0, jobs = 0;
  app.add_option("--config", configPath, "target config")->required();
  app.add_option("--db", dbPath, "mutation database (default: mutation-db/<target>.sqlite)");
  app.add_option("--patch", patchPaths, "patch file to evaluate (repeatable: a batch)");
  app.add_flag("--reference", reference,
               "measure the unmodified target (evaluation.reference_repeats times)");
  app.add_option("--repeats", repeats, "reference runs per case (default: the config's)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--case", cases, "only this case (repeatable)");
  app.add_option("--executor", executor, "local or parallel (GNU Parallel)")
      ->check(CLI::IsMember({"local", "parallel"}));
  app.add_option("--jobs", jobs, "concurrent jobs (default: cores)")->check(CLI::Range(1, 4096));
  app.add_option("--sshloginfile", sshLoginFile,
                 "GNU Parallel's --sshloginfile, for many machines");
  app.add_flag("--keep", keep, "keep the variant's workspace");
  const auto validate = [&] {
    if (reference == !patchPaths.empty())
      throw CLI::ValidationError("--patch/--reference", "give one or the other");
  };
  if (auto stop = cli::parse(app, "kf-eval", argc, argv, validate)) return *stop;
  const TargetConfig cfg = loadTargetConfig(configPath);
  if (dbPath.empty()) dbPath = cli::defaultDatabase(cfg);
  MutationDb db = MutationDb::open(dbPath, false);
  const Index index = db.loadIndex();
  Evaluator ev(cfg, index, db);
  ev.keepWorkspaces(keep);
  if (reference) {
    ev.measureReference(cases, repeats > 0 ? repeats : cfg.referenceRepeats);
    printReference(ev, cases);
    return 0;
  }
  // A bad patch is refused here, naming its file, before any worker starts.
  for (const auto& path : patchPaths) (void)loadCheckedPatch(path, index, db);
  // The reference the gains are taken against, measured once if the database has none.
  ev.ensureReference(cases);
  // The same per-variant command for both executors. Locally one job evaluates the whole
  // batch (builds overlap, timed runs do not); GNU Parallel gets one job per patch, so that
  // many machines (--sshloginfile) can share them.
  auto exec = makeExecutor(executor, executor == "local" ? 1 : jobs, sshLoginFile);
  const WorkerCommand command{
      fs::canonical("/proc/self/exe").string(), configPath, dbPath, cases, jobs, keep};
  const std::vector<Evaluation> results =
      evaluateWithWorkers(*exec, command, patchPaths, executor != "local");
  json all = json::array();
  for (std::size_t k = 0; k < results.size(); ++k) {
    all.push_back({{"patch", patchPaths[k]},
                   {"evaluation", json::parse(evaluationToJson(results[k]))},
                   {"gains", gainsJson(ev, results[k])}});
  }
  // One shape for one patch and for a batch: "evaluations" always holds every patch's result;
  // with one patch, its "evaluation" and "gains" are also at the top, as before the batch.
  json out{{"executor", exec->name()}, {"evaluations", all}};
  if (results.size() == 1) {
    out["evaluation"] = all[0]["evaluation"];
    out["gains"] = all[0]["gains"];
  }
  std::cout << out.dump(2) << "\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-eval", e);
}
