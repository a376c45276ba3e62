// kf-compare: runs of different methods and seeds side by side: hypervolume of each front, best
// training and held-out gains, Mann-Whitney U between methods, a figure of the fronts.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/report.h"
#include "kfgi/run_folder.h"
#include "kfgi/search.h"

namespace fs = std::filesystem;
using namespace kfgi;

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-compare: kf-search runs side by side (methods, seeds): hypervolume of each front, best gains on\n"
      "the training and held-out cases, Mann-Whitney U tests between methods; compare.md and fronts.png."};
  std::vector<std::string> runDirs;
  std::string outDir = "compare", point = "0,-10";
  bool heldOut = false;
  app.add_option("RUN", runDirs, "kf-search run folders")->required();
  app.add_option("--out", outDir, "output folder")->capture_default_str();
  app.add_option(
         "--reference-point", point,
         "hypervolume reference point: cost gain,accuracy gain in % (the objectives' names in the CSVs)")
      ->capture_default_str();
  app.add_flag("--held-out", heldOut,
               "re-measure each front on the held-out cases (role test) and compare those gains");
  std::string dbPath, targetPath;
  app.add_option(
      "--db", dbPath,
      "for a RUN folder without run.json (its history.json alone, e.g. committed from a\n"
      "finished campaign): the mutation database its --held-out re-measurement uses");
  app.add_option(
      "--target", targetPath,
      "for such a folder: its target config (default: the folder's target.yaml, for the\n"
      "objectives' names; --held-out needs the real one)");
  if (auto stop = cli::parse(app, "kf-compare", argc, argv)) return *stop;
  CompareOptions options;
  options.out = outDir;
  double cost = 0, accuracy = 0;
  char extra = 0;
  if (std::sscanf(point.c_str(), "%lf,%lf%c", &cost, &accuracy, &extra) != 2) {
    throw Error("--reference-point '" + point +
                "': expected the cost and accuracy gains (two numbers, e.g. 0,-10)");
  }
  options.referencePoint = {cost, accuracy};
  std::vector<ComparedRun> runs;
  for (const auto& dir : runDirs) {
    // A run folder (run.json: its database), or a run's history alone (history.json).
    const bool history =
        !fs::exists(fs::path(dir) / "run.json") && fs::exists(fs::path(dir) / "history.json");
    if (history && heldOut && (dbPath.empty() || targetPath.empty()))
      throw Error(dir +
                  ": a run's history without its run folder: --held-out needs --db and --target");
    const RunFolder r =
        history
            ? RunFolder{0, dbPath,
                        targetPath.empty() ? (fs::path(dir) / "target.yaml").string() : targetPath}
            : readRunFolder(dir);
    const TargetConfig cfg = loadTargetConfig(r.targetConfig);
    options.costName = cfg.costObjective.name;  // (the runs compared are of one target)
    options.accuracyName = cfg.accuracyObjective.name;
    ComparedRun cr;
    std::optional<MutationDb> opened;
    if (history) {
      cr.run = loadRunHistory((fs::path(dir) / "history.json").string());
    } else {
      opened.emplace(MutationDb::open(r.db, false));
      cr.run = loadRunData(*opened, r.runId);
    }
    if (heldOut && !opened) opened.emplace(MutationDb::open(r.db, false));
    if (heldOut) {
      const std::vector<std::string> cases = casesWithRole(cfg, CaseRole::Test);
      if (cases.empty()) throw Error(cfg.path + ": no case has role test (needed by --held-out)");
      if (options.heldOutCases.empty()) options.heldOutCases = cases;
      const Index index = opened->loadIndex();
      Evaluator evaluator(cfg, index, *opened);
      cr.bestHeldOutExt = bestHeldOutExt(evaluator, cr.run, cases, options.referencePoint.accuracy);
    }
    runs.push_back(std::move(cr));
  }
  std::cout << writeComparison(runs, options);
  std::cerr << "kf-compare: " << (fs::path(outDir) / "compare.md").string() << ", "
            << (fs::path(outDir) / "fronts.png").string() << "\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-compare", e);
}
