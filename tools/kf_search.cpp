// kf-search: GISMOE with Novelty Search (--novelty), NSGA-II (--objective), random search
// (--random), local search (--local), a sweep (--sweep) or MAP-Elites (--map-elites) over patches
// of the target; resumable; writes a run folder. --confirm RUN A/B-times its front.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/confirm.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/executor.h"
#include "kfgi/report.h"
#include "kfgi/run_folder.h"
#include "kfgi/search.h"
#include "kfgi/text_file.h"
#include "kfgi/validation.h"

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

// What the log adds for a generation: variants the screen cases rejected, the A/B timing of
// members entering the front.
std::string generationNote(const GenerationSummary& g) {
  std::string note;
  if (g.screenedOut) note = "  screened out " + std::to_string(g.screenedOut);
  if (g.shared)
    note += "  " + std::to_string(g.shared) + " answered by results stored before the run";
  if (!g.timed) return note;
  return note + "  front: " + std::to_string(g.timed) + " timed, " + std::to_string(g.racedOut) +
         " raced out";
}

// The command line.
struct Options {
  bool novelty = false, objective = false, random = false, local = false, sweep = false,
       mapElites = false, heldOutOnly = false, acceptConfigChange = false;
  std::string configPath = "configs/search.yaml", dbPath, runDir, resumeDir, timeLimit,
              executor = "local", sshLoginFile, confirmDir, fromPath, resumeTarget;
  int jobs = 0, pairs = 10, firstPairs = 3;
  double minGain = kMinGain;  // confirmation: the smallest time gain (%) confirmed
  std::uint64_t seed = 0;
  int generations = 0, population = 0, buildSlots = 0, racePairs = 0;
  long budget = 0;
};

void describe(CLI::App& app, Options& o) {
  auto* methods = app.add_option_group("method");
  methods->add_flag("--novelty", o.novelty, "GISMOE with Novelty Search");
  methods->add_flag("--objective", o.objective, "NSGA-II");
  methods->add_flag("--random", o.random, "random search");
  methods->add_flag("--local", o.local,
                    "first-improvement local search over single edits (MAGPIE's default)");
  methods->add_flag("--sweep", o.sweep,
                    "every literal site at fixed scales, hottest first, then the good ones "
                    "combined greedily (the parameter-tuning baseline)");
  methods->add_flag("--map-elites", o.mapElites,
                    "MAP-Elites over the behaviour descriptor (an elite per cell)");
  app.add_option("--config", o.configPath, "search config")->capture_default_str();
  app.add_option("--db", o.dbPath, "mutation database (default: the target's)");
  app.add_option("--seed", o.seed, "random seed (default: the config's)");
  app.add_option("--run", o.runDir, "run folder (default: runs/<method>-<time>)");
  app.add_option("--resume", o.resumeDir, "continue the run in this folder");
  app.add_option("--from", o.fromPath,
                 "start from this patch (a confirmed, minimised member, say): it is applied first "
                 "to every member, gains are taken against its variant, the front's patches hold "
                 "its edits and the new ones");
  app.add_option("--target", o.resumeTarget,
                 "--resume: the run's target config where this checkout keeps it (a run folder "
                 "carried from a checkout elsewhere); it must hold the run's copy, target.yaml, "
                 "and run.json is rewritten to name it");
  app.add_flag("--accept-config-change", o.acceptConfigChange,
               "--resume: go on although the target config changed since the run started");
  app.add_option("--confirm", o.confirmDir,
                 "A/B-time the front of the run in this folder (no search): confirmed.csv; an "
                 "alias of kf-patch confirm RUN (one implementation, confirmRunFolder)");
  app.add_option("--pairs", o.pairs,
                 "confirmation: interleaved A/B pairs per member (given with a search: confirm its "
                 "front when it ends)")
      ->check(CLI::Range(2, 10000));
  app.add_flag("--held-out-only", o.heldOutOnly,
               "confirmation: time the held-out cases alone (half the time)");
  cli::addMinGain(app, o.minGain, "confirmation: ");
  app.add_option("--first-pairs", o.firstPairs,
                 "confirmation: pairs every member gets before the race drops those "
                 "slower beyond doubt")
      ->check(CLI::Range(2, 10000));
  app.add_option("--generations", o.generations, "generations")->check(CLI::Range(1, 10000000));
  app.add_option("--population", o.population, "population size")->check(CLI::Range(2, 100000));
  app.add_option(
         "--budget", o.budget,
         "start no generation once this many evaluations are done (variants new to the run, "
         "computed or answered by results stored before the run; repeats within the run excluded; "
         "the last generation runs whole, so a run may pass it by up to a population)")
      ->check(CLI::Range(1L, 1000000000000L));
  app.add_option(
      "--time-limit", o.timeLimit,
      "start no generation after this long, e.g. 8h, 30m, 90s (the last one runs whole)");
  app.add_option("--race-pairs", o.racePairs,
                 "A/B-time members entering the front with this many pairs on the "
                 "training cases as they enter; those slower beyond noise leave it (0: none)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--build-slots", o.buildSlots,
                 "cores that build ahead while one core times the runs")
      ->check(CLI::Range(1, 1024));
  app.add_option(
         "--executor", o.executor,
         "local: this process builds ahead and times the runs one at a time; parallel: GNU Parallel runs "
         "one kf-eval worker per variant (--jobs at once, on the machines of --sshloginfile)")
      ->check(CLI::IsMember({"local", "parallel"}));
  app.add_option("--jobs", o.jobs, "parallel: workers at once on each machine (default: its cores)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--sshloginfile", o.sshLoginFile,
                 "parallel: GNU Parallel's --sshloginfile (the database and the "
                 "target's paths must be the same on every machine)");
}

// --resume DIR goes on with the settings the run started with: an option that would set one of
// them is refused, naming the setting and the value the run keeps (RUN/settings.json).
void refuseNewRunOptions(const CLI::App& app, const std::string& runDir) {
  static const std::pair<const char*, const char*> kept[] = {{"--novelty", "method"},
                                                             {"--objective", "method"},
                                                             {"--random", "method"},
                                                             {"--local", "method"},
                                                             {"--sweep", "method"},
                                                             {"--map-elites", "method"},
                                                             {"--seed", "seed"},
                                                             {"--generations", "generations"},
                                                             {"--population", "population"},
                                                             {"--budget", "budget"},
                                                             {"--time-limit", "time_limit_s"},
                                                             {"--build-slots", "build_slots"},
                                                             {"--race-pairs", "race_pairs"},
                                                             {"--config", ""}};
  for (const auto& [option, setting] : kept) {
    if (!app.count(option)) continue;
    std::string value;
    try {
      std::ifstream in(fs::path(runDir) / "settings.json");
      const auto j = nlohmann::json::parse(in);
      if (*setting && j.contains(setting)) value = " " + j[setting].dump();
    } catch (const std::exception&) {
      value = " (settings.json unreadable)";
    }
    throw CLI::ValidationError(
        option, std::string("--resume goes on with the settings the run started with: ") +
                    (*setting ? "it keeps " + std::string(setting) + value
                              : std::string("the search config is not read again")) +
                    " (" + (fs::path(runDir) / "settings.json").string() +
                    "); start a new run, or --from one of its members, to change it");
  }
}

void validate(const CLI::App& app, Options& o) {
  const int methods = o.novelty + o.objective + o.random + o.local + o.sweep + o.mapElites;
  if (!o.confirmDir.empty() && (methods > 0 || !o.resumeDir.empty())) {
    throw CLI::ValidationError("--confirm",
                               "confirms a run: give it alone, without a method or --resume");
  }
  if (!o.resumeTarget.empty() && o.resumeDir.empty())
    throw CLI::ValidationError("--target",
                               "names a resumed run's target config: give --resume DIR");
  if (!o.fromPath.empty() && !o.resumeDir.empty())
    throw CLI::ValidationError("--from", "starts a new run: a resumed run keeps its own base");
  if (!o.resumeDir.empty()) refuseNewRunOptions(app, o.resumeDir);
  if (o.firstPairs > o.pairs) {
    if (app.count("--first-pairs"))
      throw CLI::ValidationError("--first-pairs", "must not exceed --pairs");
    o.firstPairs = o.pairs;  // (the default, 3, above a --pairs of 2)
  }
  if (o.confirmDir.empty() && o.resumeDir.empty() && methods != 1) {
    throw CLI::ValidationError("method",
                               "give exactly one of --novelty, --objective, --random, --local, "
                               "--sweep, --map-elites (or --resume DIR)");
  }
}

// A new run's settings: the search config's, then what the command line overrides.
SearchSettings newRunSettings(const CLI::App& app, const Options& o, const SearchConfig& sc) {
  SearchSettings settings = sc.settings;
  settings.method = o.novelty     ? "novelty"
                    : o.objective ? "objective"
                    : o.local     ? "local"
                    : o.sweep     ? "sweep"
                    : o.mapElites ? "map-elites"
                                  : "random";
  if (!sc.method.empty() && sc.method != settings.method)
    throw Error(o.configPath + ": names method '" + sc.method + "', but --" + settings.method +
                " was given (give the one it names, or drop 'method' from it)");
  if (app.count("--seed")) settings.seed = o.seed;
  if (app.count("--generations")) settings.generations = o.generations;
  if (app.count("--population")) settings.population = o.population;
  if (app.count("--budget")) settings.budget = o.budget;
  if (!o.timeLimit.empty()) settings.timeLimitSeconds = parseDuration(o.timeLimit);
  if (app.count("--build-slots")) settings.buildSlots = o.buildSlots;
  if (app.count("--race-pairs")) settings.racePairs = o.racePairs;
  return settings;
}

// --executor parallel: each batch goes to GNU Parallel, one kf-eval worker per distinct variant.
void evaluateOnWorkers(Search& search, const Options& o, const std::string& targetPath,
                       const Index& index, std::unique_ptr<Executor>& exec) {
  exec = makeExecutor("parallel", o.jobs, o.sshLoginFile);
  const std::string kfEval = (fs::canonical("/proc/self/exe").parent_path() / "kf-eval").string();
  if (!fs::exists(kfEval))
    throw Error(kfEval + ": kf-eval not found beside kf-search (the parallel executor runs it)");
  Executor& ex = *exec;
  search.setBatchEvaluation(
      [&ex, &o, &index, kfEval, targetPath](const std::vector<Patch>& patches,
                                            const std::vector<std::string>& cases) {
        const WorkerCommand worker{kfEval, targetPath, o.dbPath, cases, 0, false};
        return evaluatePatchesWithWorkers(ex, worker, patches, index,
                                          (fs::path(o.runDir) / "batch").string());
      });
}

// A new run: everything that can refuse it before anything of it exists (its settings, the
// folder, the reference, built and timed now if the database has none), then its row and its
// folder, or neither.
int createRun(Search& search, MutationDb& db, Evaluator& evaluator, Options& o,
              const SearchSettings& settings, const std::string& targetPath) {
  const TargetConfig& cfg = evaluator.config();
  checkSettings(settings, cfg, o.configPath);
  evaluator.ensureReference(settings.trainCases.empty() ? casesWithRole(cfg, CaseRole::Train)
                                                        : settings.trainCases);
  if (o.runDir.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    o.runDir = (fs::path(cfg.root) / "runs" / (settings.method + "-" + stamp)).string();
  }
  if (fs::exists(o.runDir) && !fs::is_empty(o.runDir))
    throw Error(o.runDir + ": run folder exists and is not empty");
  const bool made = !fs::exists(o.runDir);
  fs::create_directories(o.runDir);
  int runId = 0;
  try {
    lockRunFolder(o.runDir);
    // run.json first: from here on the run can be resumed, whenever it is killed.
    runId = search.create(settings, fs::absolute(o.runDir).string());
    writeRunFolder(o.runDir,
                   {runId, fs::absolute(o.dbPath).string(), fs::absolute(targetPath).string(), {}});
    writeRunSettings(o.runDir, search.settings(), targetPath);
  } catch (...) {
    // Nothing half-made is left: not the folder, not the run's row.
    if (runId) db.deleteRun(runId);
    std::error_code ec;
    if (made) fs::remove_all(o.runDir, ec);
    throw;
  }
  return runId;
}

// Whether run `runId` of db is the run of this very folder (then its history need not be read).
bool holdsRunOfFolder(const MutationDb& db, int runId, const std::string& dir) {
  try {
    return db.loadRun(runId).folder == fs::absolute(dir).string();
  } catch (const Error&) {
    return false;  // not in this database: its history says which run it is
  }
}

// The run a --resume goes on with: run.json's, when this database holds it (and it is the run
// of the folder's history.json, where there is one); else the folder's history.json carried into
// this database as a new run (a run folder committed from another checkout, whose database is
// gone), and run.json rewritten to name it.
// (run.json is rewritten by commitResume, once the resume is accepted: `folder` says how.)
int resumedRunId(MutationDb& db, const Options& o, RunFolder& folder) {
  const int runId = folder.runId;
  const std::string history = (fs::path(o.runDir) / "history.json").string();
  if (holdsRunOfFolder(db, runId, o.runDir) || !fs::exists(history)) return runId;
  const HistoryRun run = runOfHistory(db, runId, history, fs::absolute(o.runDir).string());
  if (!run.imported) return runId;
  char note[512];
  std::snprintf(note, sizeof note,
                "run %d of %s is not in %s: carried over from history.json as its run %d", runId,
                folder.db.c_str(), o.dbPath.c_str(), run.id);
  folder.runId = run.id;
  folder.db = fs::absolute(o.dbPath).string();
  folder.notes.emplace_back(note);
  return run.id;
}

// SIGINT or SIGTERM (Ctrl-C, a scheduler's stop): a word on where the run stands before the
// default action ends the process (the sandboxes' variants die with it, as before).
char interruptedNote[1024];
void sayInterrupted(int sig) {
  const ssize_t ignored = write(2, interruptedNote, std::strlen(interruptedNote));
  (void)ignored;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
void noteInterruptions(const std::string& runDir) {
  std::snprintf(interruptedNote, sizeof interruptedNote,
                "\nkf-search: interrupted: every finished generation is stored; kf-search "
                "--resume %s goes on from there\n",
                runDir.c_str());
  for (const int sig : {SIGINT, SIGTERM}) {
    // (A signal the process was started ignoring, as a script's background job ignores SIGINT,
    // stays ignored.)
    if (std::signal(sig, sayInterrupted) == SIG_IGN) std::signal(sig, SIG_IGN);
  }
}

// Runs the search, one line per generation in log.txt and on stderr, the front written as it goes.
void runAndLog(Search& search, const TargetConfig& cfg, const Index& index,
               const std::string& runDir, const MutationDb& db, int runId) {
  std::ofstream log(fs::path(runDir) / "log.txt", std::ios::app);
  const bool terminal = isatty(2);
  int generationsThisProcess = 0;
  search.run([&](const GenerationSummary& g) {
    ++generationsThisProcess;
    double eta = g.seconds / generationsThisProcess * (g.generations - g.generation - 1);
    // (A time limit starts no generation after it: the run ends by then, give or take one.)
    if (search.settings().timeLimitSeconds > 0)
      eta = std::min(eta, std::max(0.0, search.settings().timeLimitSeconds - g.runSeconds));
    char line[256];
    std::snprintf(
        line, sizeof line,
        "generation %d/%d  evaluations %ld  cache hits %ld  valid %ld  compile rate %.1f %%  best %s %+.1f %%  "
        "best %s %+.1f %%%s  ETA %.0f s",
        g.generation + 1, g.generations, g.evaluations, g.cacheHits, g.valid, 100 * g.compileRate,
        cfg.costObjective.name.c_str(), g.bestCost, cfg.accuracyObjective.name.c_str(),
        g.bestAccuracy, generationNote(g).c_str(), eta);
    log << line << "\n" << std::flush;
    if (terminal)
      std::fprintf(stderr, "\r%s", line);
    else
      std::fprintf(stderr, "%s\n", line);
    writeFront(runDir, search, index);
    writeRunHistory(db, runId, (fs::path(runDir) / "history.json").string());
  });
  if (terminal) std::fprintf(stderr, "\n");
  writeFront(runDir, search, index);
}

// Where a run starts from: a resumed run's folder (read, locked, nothing written: a resume
// writes nothing into its folder until the run it goes on with is loaded, commitResume, so a
// refused one leaves every byte as it was), or a new run's search config and settings.
struct Start {
  std::string targetPath, placedAt;
  int runId = 0;
  SearchSettings settings;
  RunFolder before, after;
  ResumedConfig rc;
};
Start startOf(const CLI::App& app, Options& o) {
  Start st;
  if (!o.resumeDir.empty()) {
    st.before = st.after = readRunFolder(o.resumeDir);
    st.runId = st.before.runId;
    if (o.dbPath.empty()) o.dbPath = st.before.db;
    o.runDir = o.resumeDir;
    lockRunFolder(o.runDir);
    if (!o.resumeTarget.empty())
      retargetRunFolder(o.runDir, st.after, o.resumeTarget, o.acceptConfigChange);
    st.rc = resumedTargetConfig(o.runDir, st.after, o.acceptConfigChange);
    st.targetPath = st.rc.path;
    st.placedAt = st.rc.placedAt;
  } else {
    const SearchConfig sc = loadSearchConfig(o.configPath);
    st.settings = newRunSettings(app, o, sc);
    st.targetPath = sc.targetConfig;
  }
  return st;
}

// --from PATCH: a stage's base keeps the program's contract, valid on every validation case.
std::string checkedBase(const std::string& path, const Index& index, const MutationDb& db,
                        Evaluator& evaluator) {
  const Patch base = loadCheckedPatch(path, index, db);
  const Validation v = validateOnCases(evaluator, base);
  if (!v.ok()) throw Error(path + ": refused as a base: " + v.refusal(evaluator.config()));
  return printPatch(base);
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-search: search for better variants of the target. --novelty: GISMOE with Novelty Search\n"
      "(the seed's algorithm); --objective: NSGA-II on the two objectives' gains; --random: random\n"
      "patches of growing length; --local: first-improvement local search; --sweep: every literal\n"
      "site (and the kinds sweep_kinds names); --map-elites: an elite per behaviour cell. Everything\n"
      "is stored as it happens; --resume DIR continues a killed run."};
  Options o;
  describe(app, o);
  if (auto stop = cli::parse(app, "kf-search", argc, argv, [&] { validate(app, o); })) return *stop;
  if (!o.confirmDir.empty()) {
    std::cout << confirmRunFolder(o.confirmDir, o.dbPath, o.firstPairs, o.pairs, !o.heldOutOnly,
                                  o.minGain);
    return 0;
  }
  Start st = startOf(app, o);
  std::string &targetPath = st.targetPath, &placedAt = st.placedAt;
  int runId = st.runId;
  SearchSettings& settings = st.settings;
  const TargetConfig cfg = loadTargetConfig(targetPath, placedAt);
  if (o.dbPath.empty()) o.dbPath = cli::defaultDatabase(cfg);
  MutationDb db = MutationDb::open(o.dbPath, false);
  const Index index = db.loadIndex();
  Evaluator evaluator(cfg, index, db);
  if (!o.fromPath.empty()) settings.base = checkedBase(o.fromPath, index, db, evaluator);
  Search search(cfg, index, db, evaluator);
  search.setFrontTimer(timeOnCases(evaluator));
  std::unique_ptr<Executor> exec;
  if (o.executor == "parallel") {
    if (!placedAt.empty())
      throw Error(placedAt +
                  " is gone and the parallel executor's workers read it: restore it from " +
                  targetPath);
    evaluateOnWorkers(search, o, targetPath, index, exec);
  }
  if (!runId) {
    runId = createRun(search, db, evaluator, o, settings, targetPath);
  } else {
    runId = resumedRunId(db, o, st.after);
  }
  search.resume(runId);
  if (!o.resumeDir.empty()) {
    commitResume(o.runDir, st.before, st.after, st.rc);
    std::fprintf(stderr,
                 "kf-search: resuming run %d in %s: %d of %d generations done, %ld evaluations, "
                 "%.0f s of search so far\n",
                 runId, o.runDir.c_str(), search.completedGenerations(),
                 search.settings().generations, search.evaluations(), search.runSeconds());
  }
  noteInterruptions(o.runDir);
  repairRunSettings(o.runDir, search.settings());
  runAndLog(search, cfg, index, o.runDir, db, runId);
  std::fprintf(stderr, "kf-search: run %d, %d generations; Pareto front (%zu members) in %s\n",
               runId, search.completedGenerations(), search.paretoMembers().size(),
               (fs::path(o.runDir) / "pareto.csv").c_str());
  if (app.count("--pairs"))
    std::cout << confirmRunFolder(o.runDir, o.dbPath, o.firstPairs, o.pairs, !o.heldOutOnly,
                                  o.minGain);
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-search", e);
}
