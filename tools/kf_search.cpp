// kf-search: GISMOE with Novelty Search (--novelty), NSGA-II (--objective) or random search
// (--random) over patches of the target; resumable; writes a run folder. --confirm RUN A/B-times
// its front.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/executor.h"
#include "kfgi/results.h"
#include "kfgi/run_folder.h"
#include "kfgi/search.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {

double parseDuration(const std::string& text) {
  if (text.empty()) return 0;
  std::size_t used = 0;
  const Error notPositive("--time-limit '" + text + "': use a positive number with s, m or h");
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw notPositive;  // not a number at all
  }
  if (!(v > 0) || !std::isfinite(v)) throw notPositive;
  const std::string unit = text.substr(used);
  if (unit.empty() || unit == "s") return v;
  if (unit == "m") return v * 60;
  if (unit == "h") return v * 3600;
  throw Error("--time-limit '" + text + "': use a number with s, m or h");
}

// What the log says of a generation's A/B timing of members entering the front.
std::string raceNote(const GenerationSummary& g) {
  if (!g.timed) return "";
  return "  front: " + std::to_string(g.timed) + " timed, " + std::to_string(g.racedOut) +
         " raced out";
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-search: search for better variants of the target. --novelty: GISMOE with Novelty Search\n"
      "(the seed's algorithm); --objective: NSGA-II on the two objectives' gains (kfusion: EXT, ATE); --random: random patches\n"
      "of growing length. Everything is stored as it happens; --resume DIR continues a killed run."};
  bool novelty = false, objective = false, random = false;
  std::string configPath = "configs/search.yaml", dbPath, runDir, resumeDir, timeLimit,
              executor = "local", sshLoginFile;
  int jobs = 0;
  std::uint64_t seed = 0;
  int generations = 0, population = 0, buildSlots = 0, racePairs = 0;
  long budget = 0;
  auto* methods = app.add_option_group("method");
  methods->add_flag("--novelty", novelty, "GISMOE with Novelty Search");
  methods->add_flag("--objective", objective, "NSGA-II");
  methods->add_flag("--random", random, "random search");
  app.add_option("--config", configPath, "search config")->capture_default_str();
  app.add_option("--db", dbPath, "mutation database (default: the target's)");
  app.add_option("--seed", seed, "random seed (default: the config's)");
  app.add_option("--run", runDir, "run folder (default: runs/<method>-<time>)");
  app.add_option("--resume", resumeDir, "continue the run in this folder");
  std::string confirmDir;
  int pairs = 10, firstPairs = 3;
  bool heldOutOnly = false;
  app.add_option("--confirm", confirmDir,
                 "A/B-time the front of the run in this folder (no search): confirmed.csv");
  app.add_option("--pairs", pairs,
                 "confirmation: interleaved A/B pairs per member (given with a search: confirm its "
                 "front when it ends)")
      ->check(CLI::Range(2, 10000));
  app.add_flag("--held-out-only", heldOutOnly,
               "confirmation: time the held-out cases alone (half the time)");
  app.add_option("--first-pairs", firstPairs,
                 "confirmation: pairs every member gets before the race drops those "
                 "slower beyond doubt")
      ->check(CLI::Range(2, 10000));
  app.add_option("--generations", generations, "generations")->check(CLI::Range(1, 10000000));
  app.add_option("--population", population, "population size")->check(CLI::Range(2, 100000));
  app.add_option("--budget", budget, "stop after this many evaluations (cache hits excluded)")
      ->check(CLI::Range(1L, 1000000000000L));
  app.add_option("--time-limit", timeLimit, "stop after this long, e.g. 8h, 30m, 90s");
  app.add_option("--race-pairs", racePairs,
                 "A/B-time members entering the front with this many pairs on the "
                 "training cases as they enter; those slower beyond noise leave it (0: none)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--build-slots", buildSlots,
                 "cores that build ahead while one core times the runs")
      ->check(CLI::Range(1, 1024));
  app.add_option(
         "--executor", executor,
         "local: this process builds ahead and times the runs one at a time; parallel: GNU Parallel runs "
         "one kf-eval worker per variant (--jobs at once, on the machines of --sshloginfile)")
      ->check(CLI::IsMember({"local", "parallel"}));
  app.add_option("--jobs", jobs, "parallel: workers at once on each machine (default: its cores)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--sshloginfile", sshLoginFile,
                 "parallel: GNU Parallel's --sshloginfile (the database and the "
                 "target's paths must be the same on every machine)");
  const auto validate = [&] {
    if (!confirmDir.empty() && (novelty || objective || random || !resumeDir.empty())) {
      throw CLI::ValidationError("--confirm",
                                 "confirms a run: give it alone, without a method or --resume");
    }
    if (firstPairs > pairs) throw CLI::ValidationError("--first-pairs", "must not exceed --pairs");
    if (confirmDir.empty() && resumeDir.empty() && novelty + objective + random != 1) {
      throw CLI::ValidationError(
          "method", "give exactly one of --novelty, --objective, --random (or --resume DIR)");
    }
  };
  if (auto stop = cli::parse(app, "kf-search", argc, argv, validate)) return *stop;
  if (!confirmDir.empty()) {
    std::cout << confirmRunFolder(confirmDir, dbPath, firstPairs, pairs, !heldOutOnly);
    return 0;
  }
  std::string targetPath;
  int runId = 0;
  SearchSettings settings;
  if (!resumeDir.empty()) {
    const RunFolder r = readRunFolder(resumeDir);
    runId = r.runId;
    targetPath = r.targetConfig;
    if (dbPath.empty()) dbPath = r.db;
    runDir = resumeDir;
    lockRunFolder(runDir);
  } else {
    const SearchConfig sc = loadSearchConfig(configPath);
    settings = sc.settings;
    targetPath = sc.targetConfig;
    settings.method = novelty ? "novelty" : objective ? "objective" : "random";
    if (app.count("--seed")) settings.seed = seed;
    if (app.count("--generations")) settings.generations = generations;
    if (app.count("--population")) settings.population = population;
    if (app.count("--budget")) settings.budget = budget;
    if (!timeLimit.empty()) settings.timeLimitSeconds = parseDuration(timeLimit);
    if (app.count("--build-slots")) settings.buildSlots = buildSlots;
    if (app.count("--race-pairs")) settings.racePairs = racePairs;
  }
  const TargetConfig cfg = loadTargetConfig(targetPath);
  if (dbPath.empty()) dbPath = cli::defaultDatabase(cfg);
  MutationDb db = MutationDb::open(dbPath, false);
  const Index index = db.loadIndex();
  Evaluator evaluator(cfg, index, db);
  Search search(cfg, index, db, evaluator);
  search.setFrontTimer(timeOnCases(evaluator));
  std::unique_ptr<Executor> exec;
  if (executor == "parallel") {
    exec = makeExecutor("parallel", jobs, sshLoginFile);
    const std::string kfEval = (fs::canonical("/proc/self/exe").parent_path() / "kf-eval").string();
    if (!fs::exists(kfEval))
      throw Error(kfEval + ": kf-eval not found beside kf-search (the parallel executor runs it)");
    search.setBatchEvaluation(
        [&, kfEval](const std::vector<Patch>& patches, const std::vector<std::string>& cases) {
          const WorkerCommand worker{kfEval, targetPath, dbPath, cases, 0, false};
          return evaluatePatchesWithWorkers(*exec, worker, patches, index,
                                            (fs::path(runDir) / "batch").string());
        });
  }
  if (runId) {
    search.resume(runId);
  } else {
    // Everything that can refuse the run before anything of it exists: its settings, the
    // folder, the reference (built and timed now if the database has none).
    checkSettings(settings, cfg, configPath);
    evaluator.ensureReference(settings.trainCases.empty() ? casesWithRole(cfg, "train")
                                                          : settings.trainCases);
    if (runDir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      runDir = (fs::path(cfg.root) / "runs" / (settings.method + "-" + stamp)).string();
    }
    if (fs::exists(runDir) && !fs::is_empty(runDir))
      throw Error(runDir + ": run folder exists and is not empty");
    const bool made = !fs::exists(runDir);
    fs::create_directories(runDir);
    try {
      lockRunFolder(runDir);
      // run.json first: from here on the run can be resumed, whenever it is killed.
      runId = search.create(settings, fs::absolute(runDir).string());
      writeRunFolder(runDir,
                     {runId, fs::absolute(dbPath).string(), fs::absolute(targetPath).string()});
    } catch (...) {
      // Nothing half-made is left: not the folder, not the run's row.
      if (runId) db.deleteRun(runId);
      std::error_code ec;
      if (made) fs::remove_all(runDir, ec);
      throw;
    }
    writeRunSettings(runDir, search.settings(), targetPath);
    search.resume(runId);
  }
  std::ofstream log(fs::path(runDir) / "log.txt", std::ios::app);
  const bool terminal = isatty(2);
  int generationsThisProcess = 0;
  search.run([&](const GenerationSummary& g) {
    ++generationsThisProcess;
    const double eta = g.seconds / generationsThisProcess * (g.generations - g.generation - 1);
    char line[256];
    std::snprintf(
        line, sizeof line,
        "generation %d/%d  evaluations %ld  cache hits %ld  valid %ld  compile rate %.1f %%  best %s %+.1f %%  "
        "best %s %+.1f %%%s  ETA %.0f s",
        g.generation + 1, g.generations, g.evaluations, g.cacheHits, g.valid, 100 * g.compileRate,
        cfg.costObjective.name.c_str(), g.bestExt, cfg.accuracyObjective.name.c_str(), g.bestAte,
        raceNote(g).c_str(), eta);
    log << line << "\n" << std::flush;
    if (terminal)
      std::fprintf(stderr, "\r%s", line);
    else
      std::fprintf(stderr, "%s\n", line);
    writeFront(runDir, search, index);
  });
  if (terminal) std::fprintf(stderr, "\n");
  writeFront(runDir, search, index);
  std::fprintf(stderr, "kf-search: run %d, %d generations; Pareto front (%zu members) in %s\n",
               runId, search.completedGenerations(), search.paretoMembers().size(),
               (fs::path(runDir) / "pareto.csv").c_str());
  if (app.count("--pairs"))
    std::cout << confirmRunFolder(runDir, dbPath, firstPairs, pairs, !heldOutOnly);
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-search", e);
}
