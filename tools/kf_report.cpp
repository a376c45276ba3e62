// kf-report: a self-contained report of a kf-search run (report.md and gnuplot figures), with
// every Pareto member re-measured on the held-out cases.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/report.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace kfgi;

int main(int argc, char** argv) {
  CLI::App app{"kf-report: a report folder for a kf-search run: report.md with PNG figures (gnuplot) of the Pareto\n"
               "front, convergence, gains per case and time per pipeline of chosen members; every member is\n"
               "re-measured on the held-out cases (stored in the mutation database)."};
  std::string runDir, outDir;
  std::vector<std::string> cases;
  std::vector<int> members;
  bool noHeldOut = false;
  app.add_option("RUN", runDir, "kf-search run folder")->required();
  app.add_option("--out", outDir, "report folder (default: RUN/report)");
  app.add_option("--case", cases, "show members on this case (repeatable; default: every case of the target config, "
                                  "e.g. add full-length sequences there with role test)");
  app.add_option("--member", members, "front member to show in detail (repeatable; default: best EXT and best ATE)");
  app.add_flag("--no-held-out", noHeldOut, "only the training cases (nothing new is run)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kf-report: " << e.what() << " (see kf-report --help)\n";
    return 2;
  }
  try {
    std::ifstream in(fs::path(runDir) / "run.json");
    if (!in) throw Error(runDir + ": not a kf-search run folder (no run.json)");
    json r;
    in >> r;
    const TargetConfig cfg = loadTargetConfig(r.at("target_config").get<std::string>());
    MutationDb db = MutationDb::open(r.at("db").get<std::string>(), false);
    const Index index = db.loadIndex();
    Evaluator evaluator(cfg, index, db);
    const RunData run = loadRunData(db, r.at("run_id").get<int>());
    if (noHeldOut && cases.empty()) cases = run.settings.trainCases;
    ReportOptions options;
    options.out = outDir.empty() ? (fs::path(runDir) / "report").string() : outDir;
    options.cases = cases;
    options.chosen = members;
    const auto files = writeReport(run, evaluator, options);
    for (const auto& f : files) {
      if (!fs::exists(f) || fs::file_size(f) == 0) throw Error(f + ": empty after writing");
    }
    std::cerr << "kf-report: run " << run.record.id << " (" << run.record.method << ", " << run.generations.size()
              << " generations, front of " << run.front.size() << "): " << files.back() << " and " << files.size() - 1
              << " figure(s)\n";
  } catch (const std::exception& e) {
    std::cerr << "kf-report: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
