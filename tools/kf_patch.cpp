// kf-patch: look at, check, apply and make patches (lists of statement edits).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/confirm.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/patch.h"
#include "kfgi/text_file.h"
#include "kfgi/validation.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {

std::string location(const Index& index, const Statement& s) {
  const SourceFile* f = index.findFile(s.fileId);
  const Function* fn = index.findFunction(s.functionId);
  std::string where = (f ? f->path : "?") + ":" + std::to_string(s.lineBegin);
  if (s.lineEnd != s.lineBegin) where += "-" + std::to_string(s.lineEnd);
  where += " [" + toString(s.slot) + " " + s.kind;
  if (fn && !fn->kernel.empty()) where += ", " + fn->kernel + "/" + fn->pipeline;
  return where + "]";
}

std::string indented(const std::string& text) {
  std::string out = "      ";
  for (char c : text) {
    out += c;
    if (c == '\n') out += "      ";
  }
  return out;
}

void reportSkipped(const Variant& v, const Patch& p) {
  for (const auto& [k, why] : v.skipped) {
    std::cerr << "kf-patch: edit " << k + 1
              << (p.edits[k].line ? " (line " + std::to_string(p.edits[k].line) + ")" : "")
              << " skipped: " << why << "\n";
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// `measured`: the pairs run, when c is the estimate of their first c.pairs alone. The time
// measures (computation, total) get confirm's verdict at the smallest gain claimed, `minGain`.
void printConfirmation(const Confirmation& c, double minGain, int measured = 0) {
  const std::string first = measured > c.pairs
                                ? " (the first " + std::to_string(c.pairs) + " of the " +
                                      std::to_string(measured) + " measured)"
                                : "";
  std::printf(
      "A/B confirmation of variant %s: %d interleaved pairs per case%s; median gain %%, %.0f %% "
      "bootstrap interval, Wilcoxon signed-rank p; a time gain is confirmed when its interval "
      "lies above %+.2f %% (--min-gain)\n",
      c.hash.c_str(), c.pairs, first.c_str(), 100 * c.level, minGain);
  std::printf("%-10s %-16s %9s %21s %10s  %s\n", "case", "measure", "median", "interval", "p",
              "verdict");
  for (const auto& e : c.estimates) {
    const bool time = e.measure == "computation" || e.measure == "total";
    std::printf("%-10s %-16s %+8.2f%% [%+8.2f%%, %+8.2f%%] %10.3g  %s\n", e.caseName.c_str(),
                e.measure.c_str(), e.median, e.interval.lo, e.interval.hi, e.p,
                time ? toString(timeVerdict(e, minGain)) : "-");
  }
}

// The same as JSON (kf-patch confirm --json): what bench/ scripts read instead of the table.
nlohmann::json confirmationJson(const Confirmation& c, double minGain, int measured) {
  nlohmann::json estimates = nlohmann::json::array();
  for (const auto& e : c.estimates) {
    const bool time = e.measure == "computation" || e.measure == "total";
    estimates.push_back({{"case", e.caseName},
                         {"measure", e.measure},
                         {"median", e.median},
                         {"lo", e.interval.lo},
                         {"hi", e.interval.hi},
                         {"p", e.p},
                         {"verdict", time ? nlohmann::json(toString(timeVerdict(e, minGain)))
                                          : nlohmann::json(nullptr)}});
  }
  return {{"variant", c.hash}, {"pairs", c.pairs},    {"measured", std::max(measured, c.pairs)},
          {"level", c.level},  {"min_gain", minGain}, {"estimates", estimates}};
}

std::string scoredText(const Scored& s, const TargetConfig& cfg) {
  if (!s.ok) return toString(s.outcome);
  return cfg.costObjective.name + " " + fmt("%+.2f", s.gains.cost) + " %, " +
         cfg.accuracyObjective.name + " " + fmt("%+.2f", s.gains.accuracy) + " %";
}

// The command line: the options of every subcommand, and the subcommands themselves.
struct Options {
  std::string dbPath, configPath, patchPath, outDir, outPrefix, againstPath;
  bool force = false, sites = false, heldOutOnly = false, json = false;
  int edits = 1, pairs = 10, firstPairs = 3;
  std::uint64_t seed = 1;
  std::vector<std::string> cases, pipelines;
  std::vector<std::string> costPipelines;  // minimise, ablate: the cost is these pipelines'
  std::vector<int> alsoPairs;              // confirm: the estimates of these first pairs too
  double minCost = std::nan(""), minAccuracy = std::nan(""), keepShare = 0;
  double minGain = kMinGain;  // confirm: the smallest time gain (%) it claims
};
struct Commands {
  CLI::App *show, *diff, *apply, *check, *random, *confirm, *minimise, *ablate, *sanitize,
      *validate;
  bool measures() const { return *confirm || *minimise || *ablate || *sanitize || *validate; }
};

// The subcommands, each with its line of help.
Commands subcommands(CLI::App& app) {
  Commands c{};
  c.show = app.add_subcommand("show", "each edit with its statements' texts and locations");
  c.diff =
      app.add_subcommand("diff", "the unified diff of the patch on stdout (git apply / patch -p1)");
  c.apply = app.add_subcommand("apply", "write the variant's sources to --out DIR");
  c.check = app.add_subcommand("check", "report unknown or stale ids and wrong slot kinds");
  c.random = app.add_subcommand("random", "print a random valid patch");
  c.confirm =
      app.add_subcommand("confirm",
                         "interleaved A/B runs against the reference: median gain, bootstrap "
                         "interval and Wilcoxon p per pipeline and in total; of a patch, or of "
                         "the front of a kf-search run folder (confirmed.csv; kf-search "
                         "--confirm RUN is the same)");
  c.minimise = app.add_subcommand("minimise",
                                  "delta debugging down to the smallest sub-patch whose gains stay "
                                  "within the confirmed interval; writes it and its diff");
  c.ablate =
      app.add_subcommand("ablate", "each edit's contribution: the patch without it, and it alone");
  c.sanitize = app.add_subcommand(
      "sanitize",
      "build the variant with AddressSanitizer and UBSan and run it on each case (default: the "
      "test cases): exit 1 on a memory error or undefined behaviour, naming it");
  c.validate = app.add_subcommand(
      "validate",
      "the validation rule on each case of role validation (default) or --case: the run valid "
      "and its accuracy not worse than the reference's beyond validation.accuracy_tolerance; exit "
      "1 naming the case and what failed");
  return c;
}

// minimise's own options: where it writes, and what a sub-patch must keep.
void describeMinimise(CLI::App& minimise, Options& o) {
  minimise.add_option("--out", o.outPrefix,
                      "write OUT.patch and OUT.diff (default: PATCH without .patch, plus .min)");
  minimise
      .add_option(
          "--min-cost", o.minCost,
          "keep sub-patches with mean cost gain >= this (default: the confirmed lower bound)")
      ->check(cli::finiteNumber());
  minimise
      .add_option(
          "--min-accuracy", o.minAccuracy,
          "keep sub-patches with mean accuracy gain >= this (default: the confirmed lower bound)")
      ->check(cli::finiteNumber());
  minimise
      .add_option("--keep-share", o.keepShare,
                  "keep sub-patches with at least this share of the whole patch's own cost gain "
                  "(its accuracy gain, or 0 when higher, the accuracy bound unless given)")
      ->check(cli::finiteNumber())
      ->check(CLI::Range(0.01, 1.0))
      ->excludes("--min-cost");
}

Commands describe(CLI::App& app, Options& o) {
  app.require_subcommand(1);
  app.fallthrough();  // --db and --config after the subcommand too: kf-patch random --db X
  app.add_option("--db", o.dbPath,
                 "mutation database (default: mutation-db/<target>.sqlite of the config)");
  app.add_option("--config", o.configPath,
                 "target config (confirm, minimise, ablate, sanitize and validate need one)");
  const Commands c = subcommands(app);
  for (auto* sub : {c.show, c.diff, c.apply, c.check, c.confirm, c.minimise, c.ablate, c.sanitize,
                    c.validate}) {
    sub->add_option("PATCH", o.patchPath,
                    sub == c.confirm ? "patch file, - for stdin, or a kf-search run folder"
                                     : "patch file, or - for stdin")
        ->required();
  }
  for (auto* sub : {c.confirm, c.minimise, c.ablate}) {
    sub->add_option("--case", o.cases,
                    "case to measure on (repeatable; default: the training cases)");
  }
  for (auto* sub : {c.minimise, c.ablate}) {
    sub->add_option("--cost-pipeline", o.costPipelines,
                    "count the cost gain over these pipelines only (repeatable; a search's "
                    "cost_pipelines, e.g. kfusion's computation; default: the whole cost)")
        ->allow_extra_args(false);  // one name each: PATCH after it is not a pipeline
  }
  c.sanitize->add_option("--case", o.cases, "case to run (repeatable; default: the test cases)");
  c.validate->add_option("--case", o.cases,
                         "case to judge on (repeatable; default: the validation cases)");
  for (auto* sub : {c.confirm, c.minimise}) {
    sub->add_option("--pairs", o.pairs, "A/B pairs per case")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
  }
  describeMinimise(*c.minimise, o);
  c.confirm
      ->add_option("--first-pairs", o.firstPairs,
                   "of a run folder: pairs every member gets before the race drops those slower "
                   "beyond doubt")
      ->check(CLI::Range(2, 10000))
      ->capture_default_str();
  cli::addMinGain(*c.confirm, o.minGain);
  c.confirm->add_flag("--json", o.json,
                      "of a patch: the estimates and verdicts as one JSON array (the full "
                      "confirmation, then each --also-pairs) instead of the table");
  c.confirm->add_flag("--held-out-only", o.heldOutOnly,
                      "of a run folder: time the held-out cases alone (half the time)");
  c.confirm
      ->add_option("--also-pairs", o.alsoPairs,
                   "also the estimates of the first K pairs alone, from the same runs (what "
                   "a K-pair confirmation would have said; repeatable, 2 <= K < --pairs)")
      ->check(CLI::Range(2, 10000));
  c.confirm->add_option("--against", o.againstPath,
                        "time against this patch's variant (a staged search's base: what PATCH "
                        "adds to it) instead of the unmodified program");
  c.apply->add_option("--out", o.outDir, "output folder")->required();
  c.apply->add_flag("--force", o.force, "write into a non-empty folder");
  c.random->add_option("--edits", o.edits, "number of edits")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  c.random->add_option("--seed", o.seed, "random seed")->capture_default_str();
  c.random->add_flag("--sites", o.sites,
                     "also literal and operator edits (weighted as statement edits)");
  c.random->add_option("--pipeline", o.pipelines,
                       "draw only in the functions of this pipeline (repeatable; default: all)");
  return c;
}

// kf-patch random: a patch drawn as the search draws them (in the pipelines asked for).
void drawRandom(const Index& index, const Options& o) {
  MutationWeights weights;
  if (o.sites) weights.literal = weights.op = 1;
  if (!o.pipelines.empty()) {
    std::set<std::string> known;
    for (const auto& f : index.functions) known.insert(f.pipeline);
    for (const auto& p : o.pipelines) {
      if (!known.count(p))
        throw Error("--pipeline " + p + ": no function of " + o.dbPath + " is in that pipeline");
    }
    for (const auto& p : known)
      weights.pipeline[p] = std::count(o.pipelines.begin(), o.pipelines.end(), p) ? 1 : 0;
  }
  const Mutator mutator(index, weights);
  Rng rng(o.seed);
  std::cout << printPatch(mutator.randomPatch(static_cast<std::size_t>(o.edits), rng), &index);
}

// kf-patch show: each edit with the texts and places of its statements.
void showEdits(const Patch& p, const Index& index) {
  for (std::size_t k = 0; k < p.edits.size(); ++k) {
    const Edit& e = p.edits[k];
    if (isSiteEdit(e.kind)) {
      std::cout << k + 1 << ". " << editVerb(e.kind) << " " << e.target << "  "
                << describeEdit(e, index) << "\n";
      continue;
    }
    const Statement& t = *index.findStatement(e.target);
    const char* verb = e.kind == Edit::Kind::Delete   ? "delete"
                       : e.kind == Edit::Kind::Insert ? "insert before"
                                                      : "replace";
    std::cout << k + 1 << ". " << verb << " " << e.target << "  " << location(index, t) << "\n"
              << indented(t.text) << "\n";
    if (!e.ingredient.empty()) {
      const Statement& i = *index.findStatement(e.ingredient);
      std::cout << "   " << (e.kind == Edit::Kind::Insert ? "the statement" : "with") << " "
                << e.ingredient << "  " << location(index, i) << "\n"
                << indented(i.text) << "\n";
    }
  }
}

// kf-patch minimise: the smallest sub-patch that keeps the gains, written as OUT.patch/OUT.diff.
void minimiseCommand(Evaluator& ev, const Patch& p, Options& o) {
  if (p.edits.empty()) throw Error(o.patchPath + ": no edits: nothing to minimise");
  if (o.keepShare > 0) {  // thresholds from the whole patch's own (counted) gains
    const Scored full = score(ev, {p}, o.cases, o.costPipelines).front();
    if (!full.ok)
      throw Error(o.patchPath +
                  ": the whole patch does not evaluate ok: " + toString(full.outcome));
    o.minCost = o.keepShare * full.gains.cost;
    if (std::isnan(o.minAccuracy)) o.minAccuracy = std::min(0.0, full.gains.accuracy);
  }
  if (std::isnan(o.minCost) || std::isnan(o.minAccuracy)) {
    const Confirmation c = confirm(ev, p, o.cases, o.pairs);
    printConfirmation(c, o.minGain);
    if (std::isnan(o.minCost)) o.minCost = c.find("mean", "total").interval.lo;
    if (std::isnan(o.minAccuracy)) o.minAccuracy = c.find("mean", "accuracy").interval.lo;
  }
  std::printf(
      "minimise: keeping sub-patches with mean %s gain >= %.2f %% and mean %s gain >= %.2f %%\n",
      ev.config().costObjective.name.c_str(), o.minCost, ev.config().accuracyObjective.name.c_str(),
      o.minAccuracy);
  const Minimisation m = minimise(ev, p, o.cases, o.minCost, o.minAccuracy, o.costPipelines);
  std::string prefix = o.outPrefix;
  if (prefix.empty()) {
    prefix = o.patchPath;
    if (prefix.size() > 6 && prefix.substr(prefix.size() - 6) == ".patch")
      prefix.resize(prefix.size() - 6);
    prefix += ".min";
  }
  const Index& index = ev.index();
  writeTextFile(prefix + ".patch", printPatch(m.minimal, &index));
  writeTextFile(prefix + ".diff", unifiedDiff(index, applyPatch(m.minimal, index)));
  std::printf("minimise: %zu of %zu edit(s) kept after %d tests: %s (whole patch: %s)\n",
              m.minimal.edits.size(), p.edits.size(), m.tests,
              scoredText(m.result, ev.config()).c_str(), scoredText(m.full, ev.config()).c_str());
  std::printf("minimise: %s.patch, %s.diff\n", prefix.c_str(), prefix.c_str());
}

// kf-patch ablate: each edit's effect, the patch without it and it alone, ranked.
void ablateCommand(Evaluator& ev, const Patch& p, const Options& o) {
  const Index& index = ev.index();
  const Ablation a = ablate(ev, p, o.cases, o.costPipelines);
  std::string over;
  for (const auto& q : o.costPipelines) over += (over.empty() ? " (cost: " : ", ") + q;
  if (!over.empty()) over += ")";
  std::printf("ablation of %zu edit(s) on %zu case(s)%s; whole patch: %s\n", p.edits.size(),
              o.cases.size(), over.c_str(), scoredText(a.full, ev.config()).c_str());
  std::printf("%4s %5s %10s %10s  %-28s %-28s %s\n", "rank", "edit",
              (ev.config().costObjective.name + " effect").c_str(),
              (ev.config().accuracyObjective.name + " effect").c_str(), "without it", "it alone",
              "statement");
  int rank = 0;
  for (const auto& e : a.edits) {
    std::printf("%4d %5d %+9.2f%% %+9.2f%%  %-28s %-28s %s %s %s\n", ++rank, e.index + 1,
                e.costEffect, e.accuracyEffect, scoredText(e.without, ev.config()).c_str(),
                scoredText(e.alone, ev.config()).c_str(), editVerb(e.edit.kind),
                e.edit.target.c_str(),
                isSiteEdit(e.edit.kind) || !index.findStatement(e.edit.target)
                    ? describeEdit(e.edit, index).c_str()
                    : location(index, *index.findStatement(e.edit.target)).c_str());
  }
}

// kf-patch sanitize: each case clean, or the sanitizer's report; false when any is not clean.
bool sanitizeCommand(Evaluator& ev, const Patch& p, const Options& o) {
  const std::vector<SanitizedRun> runs = ev.sanitize(p, o.cases);
  std::size_t clean = 0;
  for (const auto& r : runs) {
    clean += r.clean;
    std::printf("%s: %s\n", r.caseName.c_str(),
                r.clean      ? "clean"
                : r.reported ? "sanitizer report"
                             : "not run to its end");
    if (!r.clean) std::printf("%s%s", r.detail.c_str(), r.detail.ends_with("\n") ? "" : "\n");
  }
  std::printf("sanitize: variant %s, %zu of %zu case(s) clean (AddressSanitizer, UBSan)\n",
              applyPatch(p, ev.index()).hash.c_str(), clean, runs.size());
  return clean == runs.size();
}

// kf-patch validate: each validation case's verdict; false (and the refusal on stderr) when one
// refuses the patch.
bool validateCommand(Evaluator& ev, const Patch& p, const Options& o) {
  const Validation v = validateOnCases(ev, p, o.cases);
  if (v.cases.empty())
    throw Error(ev.config().path + ": no case has role validation (give --case NAME)");
  for (const auto& c : v.cases) {
    std::printf("%-24s %s\n", c.caseName.c_str(),
                c.ok ? fmt("ok, accuracy %+.2f %%", c.accuracyGain).c_str()
                     : ("refused: " + c.why).c_str());
  }
  std::printf("validate: variant %s, %zu of %zu case(s) valid\n",
              applyPatch(p, ev.index()).hash.c_str(),
              static_cast<std::size_t>(std::count_if(v.cases.begin(), v.cases.end(),
                                                     [](const auto& c) { return c.ok; })),
              v.cases.size());
  if (!v.ok())
    std::fprintf(stderr, "kf-patch: %s: %s\n", o.patchPath.c_str(), v.refusal(ev.config()).c_str());
  return v.ok();
}

// minimise and ablate judge each sub-patch by one evaluation: a cost that does not repeat (a
// timer's) would make them keep or drop edits by noise. They count instead (cost: counts), and
// say so; a cost that repeats exactly (counts, or a target counting its own work) is kept.
TargetConfig judgedConfig(const TargetConfig& cfg, const Index& index, MutationDb& db,
                          const std::vector<std::string>& cases) {
  Evaluator ev(cfg, index, db);
  ev.ensureReference(cases);
  if (std::all_of(cases.begin(), cases.end(), [&](const auto& k) { return ev.costRepeats(k); }))
    return cfg;
  TargetConfig counted = cfg;
  counted.cost = "counts";
  std::fprintf(
      stderr,
      "kf-patch: %s's cost (%s) is not known to repeat (its reference runs differ, or there "
      "is one): each sub-patch is judged on counted costs (cost: counts), which repeat "
      "exactly\n",
      cfg.path.c_str(), cfg.cost.c_str());
  return counted;
}

// confirm, minimise, ablate and sanitize: they build the patch and run it.
bool measure(const Commands& c, Options& o, const Index& index, const Patch& p) {
  TargetConfig cfg = loadTargetConfig(o.configPath);
  MutationDb wdb = MutationDb::open(o.dbPath, false);
  if (*c.validate) {
    Evaluator ev(cfg, index, wdb);
    return validateCommand(ev, p, o);
  }
  if (o.cases.empty() && !*c.sanitize) o.cases = casesWithRole(cfg, CaseRole::Train);
  if (*c.minimise || *c.ablate) cfg = judgedConfig(cfg, index, wdb, o.cases);
  Evaluator ev(cfg, index, wdb);
  if (*c.sanitize) {
    return sanitizeCommand(ev, p, o);  // (its cases: --case, else the config's test cases)
  }
  ev.ensureReference(o.cases);
  for (const auto& k : o.cases)
    checkCostPipelines(o.costPipelines, ev.reference(k), "--cost-pipeline");
  if (*c.confirm) {
    Patch against;
    if (!o.againstPath.empty()) {
      against = loadCheckedPatch(o.againstPath, index, wdb);
      std::fprintf(o.json ? stderr : stdout,
                   "against %s (variant %s), not the unmodified program\n", o.againstPath.c_str(),
                   applyPatch(against, index).hash.c_str());
    }
    nlohmann::json all = nlohmann::json::array();
    for (const Confirmation& k :
         confirmWithPrefixes(ev, p, o.cases, o.pairs, o.alsoPairs, 0.95, 1, against)) {
      if (o.json)
        all.push_back(confirmationJson(k, o.minGain, o.pairs));
      else
        printConfirmation(k, o.minGain, o.pairs);
    }
    if (o.json) std::cout << all.dump(2) << "\n";
  } else if (*c.minimise)
    minimiseCommand(ev, p, o);
  else
    ablateCommand(ev, p, o);
  return true;
}

// kf-patch apply: the variant's sources under --out.
void writeVariant(const Variant& v, const Options& o) {
  if (fs::exists(o.outDir) && !fs::is_empty(o.outDir) && !o.force) {
    throw Error(o.outDir + ": folder exists and is not empty (use --force to write into it)");
  }
  for (const auto& [path, text] : v.files) {
    const fs::path file = fs::path(o.outDir) / path;
    fs::create_directories(file.parent_path());
    writeTextFile(file.string(), text);
  }
  std::cerr << "kf-patch: " << v.applied.size() << " edit(s) applied, " << v.skipped.size()
            << " skipped; variant " << v.hash << " in " << o.outDir << "\n";
}

// The config and database the subcommand works on: --db, else the config's (confirm, minimise
// and ablate need a config).
void findTarget(const Commands& c, Options& o) {
  if (c.measures() && o.configPath.empty())
    throw Error(
        "confirm, minimise, ablate, sanitize and validate need --config (the target config)");
  if (o.dbPath.empty()) {
    if (o.configPath.empty())
      throw Error(
          "give --db (the mutation database) or --config (the target config, whose "
          "database is mutation-db/<target>.sqlite)");
    o.dbPath = cli::defaultDatabase(loadTargetConfig(o.configPath));
  }
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-patch: show, check, diff, apply and draw patches of statement edits against a mutation database."};
  Options o;
  const Commands c = describe(app, o);
  if (auto stop = cli::parse(app, "kf-patch", argc, argv)) return *stop;
  // The front of a run folder: the run knows its config and database (--db overrides it).
  if (*c.confirm && fs::is_directory(o.patchPath)) {
    if (o.json)
      throw Error(o.patchPath +
                  ": --json is for a patch; a run folder's confirmation is RUN/confirmed.csv");
    for (const char* option : {"--also-pairs", "--against", "--case", "--cost-pipeline"}) {
      const CLI::Option* given = c.confirm->get_option_no_throw(option);
      if (given && given->count() > 0)
        throw Error(
            o.patchPath + ": " + option +
            " is for a patch; a run folder is confirmed on its training and held-out "
            "cases against the unmodified program (confirm RUN/pareto/NNN.patch to use it)");
    }
    std::cout << confirmRunFolder(o.patchPath, o.dbPath, std::min(o.firstPairs, o.pairs), o.pairs,
                                  !o.heldOutOnly, o.minGain);
    return 0;
  }
  findTarget(c, o);
  const MutationDb db = MutationDb::open(o.dbPath, false);
  // A config and a database of two targets: refused whatever the subcommand, before a patch of
  // one is read against (or drawn from) the other.
  if (!o.configPath.empty()) db.checkTarget(loadTargetConfig(o.configPath).name, o.configPath);
  const Index index = db.loadIndex();
  if (*c.random) {
    drawRandom(index, o);
    return 0;
  }
  const Patch p = loadCheckedPatch(o.patchPath, index, db);
  if (c.measures()) {
    if (!measure(c, o, index, p)) return 1;
  } else if (*c.check) {
    std::cout << o.patchPath << ": ok, " << p.edits.size() << " edit(s) against " << o.dbPath
              << "\n";
  } else if (*c.show) {
    showEdits(p, index);
  } else {
    // The variant is the database's copy with the edits: with the target's config at hand, a
    // source edited since kf-index is refused rather than silently replaced by the old copy.
    if (!o.configPath.empty()) {
      const TargetConfig cfg = loadTargetConfig(o.configPath);
      db.checkTarget(cfg.name, cfg.path);
      checkSourcesCurrent(cfg, index, o.dbPath);
    }
    const Variant v = applyPatch(p, index);
    reportSkipped(v, p);
    if (*c.diff)
      std::cout << unifiedDiff(index, v);
    else
      writeVariant(v, o);
  }
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-patch", e);
}
