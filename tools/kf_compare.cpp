// kf-compare: runs of different methods and seeds side by side: hypervolume of each front, best
// training and held-out gains, Mann-Whitney U between methods, a figure of the fronts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "common/cli.h"
#include "kfgi/compare.h"
#include "kfgi/config.h"
#include "kfgi/confirm.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/run_folder.h"
#include "kfgi/search.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {
struct Options {
  std::vector<std::string> runDirs;
  std::string outDir = "compare", point = "0,-10", dbPath, targetPath;
  bool heldOut = false;
  int timePairs = 0;
  double minGain = kMinGain;
};

void describe(CLI::App& app, Options& o) {
  app.add_option("RUN", o.runDirs, "kf-search run folders")->required();
  app.add_option("--out", o.outDir, "output folder")->capture_default_str();
  app.add_option(
         "--reference-point", o.point,
         "hypervolume reference point: cost gain,accuracy gain in % (the objectives' names in the CSVs)")
      ->capture_default_str();
  app.add_flag("--held-out", o.heldOut,
               "re-measure each front on the held-out cases (role test) and compare those gains");
  app.add_option(
      "--db", o.dbPath,
      "for a RUN folder without run.json (its history.json alone, e.g. committed from a\n"
      "finished campaign): the mutation database its --held-out re-measurement uses");
  app.add_option(
      "--target", o.targetPath,
      "for such a folder: its target config (default: the folder's target.yaml, for the\n"
      "objectives' names; --held-out needs the real one)");
  app.add_option("--time-pairs", o.timePairs,
                 "with --held-out: A/B-time each run's pick (its best training cost gain at no "
                 "training accuracy loss) on the held-out cases with this many interleaved pairs "
                 "(timings kept in OUT/timed.csv are reused)")
      ->check(CLI::Range(2, 10000));
  cli::addMinGain(app, o.minGain, "with --time-pairs: ");
}

// One run folder (run.json: its database) or a run's history alone (history.json), read and,
// with --held-out, re-measured on the held-out cases (and its pick timed).
// The target of the runs compared (the first run's), to refuse runs of another.
struct FirstTarget {
  std::string name, dir;
};

ComparedRun compared(const std::string& dir, const Options& o, CompareOptions& options,
                     TimingCache& timings, FirstTarget& first) {
  const bool history =
      !fs::exists(fs::path(dir) / "run.json") && fs::exists(fs::path(dir) / "history.json");
  if (history && o.heldOut && (o.dbPath.empty() || o.targetPath.empty()))
    throw Error(dir +
                ": a run's history without its run folder: --held-out needs --db and --target");
  const RunFolder r =
      history ? RunFolder{0,
                          o.dbPath,
                          o.targetPath.empty() ? (fs::path(dir) / "target.yaml").string()
                                               : o.targetPath,
                          {}}
              : readRunFolder(dir);
  const TargetConfig cfg = loadTargetConfig(r.targetConfig);
  if (first.dir.empty()) {
    first = {cfg.name, dir};
  } else if (cfg.name != first.name) {
    throw Error(dir + ": a run of target '" + cfg.name + "', but " + first.dir + " is of target '" +
                first.name + "': compare runs of one target");
  }
  options.costName = cfg.costObjective.name;  // (the runs compared are of one target)
  options.accuracyName = cfg.accuracyObjective.name;
  ComparedRun cr;
  cr.label = fs::path(dir).lexically_normal().filename().string();
  if (cr.label.empty())
    cr.label = fs::path(dir).lexically_normal().parent_path().filename().string();
  std::optional<MutationDb> opened;
  if (history) {
    cr.run = loadRunHistory((fs::path(dir) / "history.json").string());
  } else {
    opened.emplace(MutationDb::open(r.db, false));
    cr.run = loadRunData(*opened, r.runId);
  }
  if (!o.heldOut) return cr;
  if (!opened) opened.emplace(MutationDb::open(r.db, false));
  const std::vector<std::string> cases = casesWithRole(cfg, CaseRole::Test);
  if (cases.empty()) throw Error(cfg.path + ": no case has role test (needed by --held-out)");
  if (options.heldOutCases.empty()) options.heldOutCases = cases;
  const Index index = opened->loadIndex();
  Evaluator evaluator(cfg, index, *opened);
  cr.heldOut = heldOutFront(evaluator, cr.run, cases);
  cr.heldOutMeasured = true;
  if (o.timePairs > 0) {
    if (const HeldOutMember* pick = heldOutPick(cr))
      cr.timed = timings.time(pick->member, cases, o.timePairs, timeOnCases(evaluator));
  }
  return cr;
}
}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-compare: kf-search runs side by side (methods, seeds): hypervolume of each front, best gains on\n"
      "the training and held-out cases, Mann-Whitney U tests between methods; compare.md and fronts.png."};
  Options o;
  describe(app, o);
  if (auto stop = cli::parse(app, "kf-compare", argc, argv)) return *stop;
  if (o.timePairs > 0 && !o.heldOut)
    throw Error(
        "--time-pairs times the runs' picks on the held-out cases: give --held-out with it");
  CompareOptions options;
  options.out = o.outDir;
  double cost = 0, accuracy = 0;
  char extra = 0;
  if (std::sscanf(o.point.c_str(), "%lf,%lf%c", &cost, &accuracy, &extra) != 2 ||
      !std::isfinite(cost) || !std::isfinite(accuracy)) {
    throw Error("--reference-point '" + o.point +
                "': expected the cost and accuracy gains (two finite numbers, e.g. 0,-10)");
  }
  options.referencePoint = {cost, accuracy};
  options.minGain = o.minGain;
  TimingCache timings((fs::path(o.outDir) / "timed.csv").string());
  std::vector<ComparedRun> runs;
  FirstTarget first;
  for (const auto& dir : o.runDirs) runs.push_back(compared(dir, o, options, timings, first));
  std::cout << writeComparison(runs, options);
  std::cerr << "kf-compare: " << (fs::path(o.outDir) / "compare.md").string() << ", "
            << (fs::path(o.outDir) / "fronts.png").string() << "\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-compare", e);
}
