// kf-report: a self-contained report of a kf-search run (report.md and gnuplot figures), with
// every Pareto member re-measured on the held-out cases.
#include <filesystem>
#include <iostream>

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
      "kf-report: a report folder for a kf-search run: report.md with PNG figures (gnuplot) of the Pareto\n"
      "front, convergence, gains per case and time per pipeline of chosen members; every member is\n"
      "re-measured on the held-out cases (stored in the mutation database)."};
  std::string runDir, outDir, dbPath;
  std::vector<std::string> cases;
  std::vector<int> members;
  bool noHeldOut = false, full = false;
  app.add_option("RUN", runDir, "kf-search run folder")->required();
  app.add_option("--out", outDir, "report folder (default: RUN/report)");
  app.add_option("--db", dbPath, "mutation database (default: the run's, as run.json names it)");
  app.add_option("--case", cases,
                 "show members on this case (repeatable; default: every train and test case of the "
                 "target config)");
  app.add_option(
      "--member", members,
      "front member to show in detail (repeatable; default: the best on each objective)");
  app.add_flag("--no-held-out", noHeldOut, "only the training cases (nothing new is run)");
  app.add_flag("--full", full, "also the full-length cases (role full in the target config)");
  if (auto stop = cli::parse(app, "kf-report", argc, argv)) return *stop;
  const RunFolder r = readRunFolder(runDir);
  const TargetConfig cfg = loadTargetConfig(r.targetConfig);
  MutationDb db = MutationDb::open(dbPath.empty() ? r.db : dbPath, false);
  const Index index = db.loadIndex();
  Evaluator evaluator(cfg, index, db);
  const RunData run = loadRunData(db, r.runId);
  if (noHeldOut && cases.empty()) cases = run.settings.trainCases;
  ReportOptions options;
  options.out = outDir.empty() ? (fs::path(runDir) / "report").string() : outDir;
  options.cases = cases;
  options.chosen = members;
  options.full = full;
  const auto files = writeReport(run, evaluator, options);
  for (const auto& f : files) {
    if (!fs::exists(f) || fs::file_size(f) == 0) throw Error(f + ": empty after writing");
  }
  std::cerr << "kf-report: run " << run.record.id << " (" << run.record.method << ", "
            << run.generations.size() << " generations, front of " << run.front.size()
            << "): " << files.back() << " and " << files.size() - 1 << " figure(s)\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-report", e);
}
