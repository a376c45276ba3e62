// kf-patch: look at, check, apply and make patches (lists of statement edits).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/patch.h"
#include "kfgi/results.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {

std::string location(const Index& index, const Statement& s) {
  const SourceFile* f = index.findFile(s.fileId);
  const Function* fn = index.findFunction(s.functionId);
  std::string where = (f ? f->path : "?") + ":" + std::to_string(s.lineBegin);
  if (s.lineEnd != s.lineBegin) where += "-" + std::to_string(s.lineEnd);
  where += " [" + s.slot + " " + s.kind;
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

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error(path + ": write failed");
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void printConfirmation(const Confirmation& c) {
  std::printf(
      "A/B confirmation of variant %s: %d interleaved pairs per case; median gain %%, %.0f %% bootstrap "
      "interval, Wilcoxon signed-rank p\n",
      c.hash.c_str(), c.pairs, 100 * c.level);
  std::printf("%-10s %-16s %9s %21s %10s\n", "case", "measure", "median", "interval", "p");
  for (const auto& e : c.estimates) {
    std::printf("%-10s %-16s %+8.2f%% [%+8.2f%%, %+8.2f%%] %10.3g\n", e.caseName.c_str(),
                e.measure.c_str(), e.median, e.interval.lo, e.interval.hi, e.p);
  }
}

std::string scoredText(const Scored& s, const TargetConfig& cfg) {
  if (!s.ok) return s.outcome;
  return cfg.costObjective.name + " " + fmt("%+.2f", s.gains.ext) + " %, " +
         cfg.accuracyObjective.name + " " + fmt("%+.2f", s.gains.ate) + " %";
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-patch: show, check, diff, apply and draw patches of statement edits against a mutation database."};
  app.require_subcommand(1);
  app.fallthrough();  // --db and --config after the subcommand too: kf-patch random --db X
  std::string dbPath, configPath, patchPath, outDir;
  bool force = false;
  int edits = 1;
  std::uint64_t seed = 1;
  app.add_option("--db", dbPath,
                 "mutation database (default: mutation-db/<target>.sqlite of the config)");
  app.add_option("--config", configPath,
                 "target config (default: configs/kfusion.yaml when present)");
  auto* show = app.add_subcommand("show", "each edit with its statements' texts and locations");
  auto* diff =
      app.add_subcommand("diff", "the unified diff of the patch on stdout (git apply / patch -p1)");
  auto* apply = app.add_subcommand("apply", "write the variant's sources to --out DIR");
  auto* check = app.add_subcommand("check", "report unknown or stale ids and wrong slot kinds");
  auto* random = app.add_subcommand("random", "print a random valid patch");
  auto* confirmCmd =
      app.add_subcommand("confirm",
                         "interleaved A/B runs against the reference: median gain, bootstrap "
                         "interval and Wilcoxon p per pipeline and in total");
  auto* minimiseCmd =
      app.add_subcommand("minimise",
                         "delta debugging down to the smallest sub-patch whose gains stay "
                         "within the confirmed interval; writes it and its diff");
  auto* ablateCmd =
      app.add_subcommand("ablate", "each edit's contribution: the patch without it, and it alone");
  int pairs = 10;
  std::vector<std::string> cases;
  std::string outPrefix;
  double minExt = std::nan(""), minAte = std::nan("");
  for (auto* sub : {show, diff, apply, check, confirmCmd, minimiseCmd, ablateCmd}) {
    sub->add_option("PATCH", patchPath, "patch file, or - for stdin")->required();
  }
  for (auto* sub : {confirmCmd, minimiseCmd, ablateCmd}) {
    sub->add_option("--case", cases,
                    "case to measure on (repeatable; default: the training cases)");
  }
  for (auto* sub : {confirmCmd, minimiseCmd}) {
    sub->add_option("--pairs", pairs, "A/B pairs per case")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
  }
  minimiseCmd->add_option(
      "--out", outPrefix,
      "write OUT.patch and OUT.diff (default: PATCH without .patch, plus .min)");
  minimiseCmd->add_option(
      "--min-ext", minExt,
      "keep sub-patches with mean cost gain (kfusion: EXT) >= this (default: the confirmed lower bound)");
  minimiseCmd->add_option(
      "--min-ate", minAte,
      "keep sub-patches with mean accuracy gain (kfusion: ATE) >= this (default: the confirmed lower bound)");
  apply->add_option("--out", outDir, "output folder")->required();
  apply->add_flag("--force", force, "write into a non-empty folder");
  random->add_option("--edits", edits, "number of edits")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  random->add_option("--seed", seed, "random seed")->capture_default_str();
  std::vector<std::string> pipelines;
  random->add_option("--pipeline", pipelines,
                     "draw only in the functions of this pipeline (repeatable; default: all)");
  if (auto stop = cli::parse(app, "kf-patch", argc, argv)) return *stop;
  const bool measures = *confirmCmd || *minimiseCmd || *ablateCmd;
  if (measures && configPath.empty()) {
    if (!fs::exists("configs/kfusion.yaml"))
      throw Error("confirm, minimise and ablate need --config (the target config)");
    configPath = "configs/kfusion.yaml";
  }
  if (dbPath.empty()) {
    if (configPath.empty() && fs::exists("configs/kfusion.yaml"))
      configPath = "configs/kfusion.yaml";
    if (configPath.empty()) throw Error("no --db given and no configs/kfusion.yaml here");
    const TargetConfig cfg = loadTargetConfig(configPath);
    dbPath = cli::defaultDatabase(cfg);
  }
  const MutationDb db = MutationDb::open(dbPath, false);
  const Index index = db.loadIndex();
  if (*random) {
    MutationWeights weights;
    if (!pipelines.empty()) {
      std::set<std::string> known;
      for (const auto& f : index.functions) known.insert(f.pipeline);
      for (const auto& p : pipelines) {
        if (!known.count(p)) {
          std::cerr << "kf-patch: --pipeline " << p << ": no function of " << dbPath
                    << " is in that pipeline\n";
          return 1;
        }
      }
      for (const auto& p : known)
        weights.pipeline[p] = std::count(pipelines.begin(), pipelines.end(), p) ? 1 : 0;
    }
    const Mutator mutator(index, weights);
    Rng rng(seed);
    const Patch p = mutator.randomPatch(static_cast<std::size_t>(edits), rng);
    std::cout << printPatch(p, &index);
    return 0;
  }
  const Patch p = loadCheckedPatch(patchPath, index, db);
  if (measures) {
    const TargetConfig cfg = loadTargetConfig(configPath);
    MutationDb wdb = MutationDb::open(dbPath, false);
    Evaluator ev(cfg, index, wdb);
    if (cases.empty()) cases = casesWithRole(cfg, "train");
    ev.ensureReference(cases);
    if (*confirmCmd) {
      printConfirmation(confirm(ev, p, cases, pairs));
      return 0;
    }
    if (*minimiseCmd) {
      if (std::isnan(minExt) || std::isnan(minAte)) {
        const Confirmation c = confirm(ev, p, cases, pairs);
        printConfirmation(c);
        if (std::isnan(minExt)) minExt = c.find("mean", "total").interval.lo;
        if (std::isnan(minAte)) minAte = c.find("mean", "accuracy").interval.lo;
      }
      std::printf(
          "minimise: keeping sub-patches with mean %s gain >= %.2f %% and mean %s gain >= %.2f %%\n",
          ev.config().costObjective.name.c_str(), minExt,
          ev.config().accuracyObjective.name.c_str(), minAte);
      const Minimisation m = minimise(ev, p, cases, minExt, minAte);
      if (outPrefix.empty()) {
        outPrefix = patchPath;
        if (outPrefix.size() > 6 && outPrefix.substr(outPrefix.size() - 6) == ".patch")
          outPrefix.resize(outPrefix.size() - 6);
        outPrefix += ".min";
      }
      writeFile(outPrefix + ".patch", printPatch(m.minimal, &index));
      writeFile(outPrefix + ".diff", unifiedDiff(index, applyPatch(m.minimal, index)));
      std::printf("minimise: %zu of %zu edit(s) kept after %d tests: %s (whole patch: %s)\n",
                  m.minimal.edits.size(), p.edits.size(), m.tests,
                  scoredText(m.result, ev.config()).c_str(),
                  scoredText(m.full, ev.config()).c_str());
      std::printf("minimise: %s.patch, %s.diff\n", outPrefix.c_str(), outPrefix.c_str());
      return 0;
    }
    const Ablation a = ablate(ev, p, cases);
    std::printf("ablation of %zu edit(s) on %zu case(s); whole patch: %s\n", p.edits.size(),
                cases.size(), scoredText(a.full, ev.config()).c_str());
    std::printf("%4s %5s %10s %10s  %-28s %-28s %s\n", "rank", "edit",
                (ev.config().costObjective.name + " effect").c_str(),
                (ev.config().accuracyObjective.name + " effect").c_str(), "without it", "it alone",
                "statement");
    int rank = 0;
    for (const auto& e : a.edits) {
      std::printf("%4d %5d %+9.2f%% %+9.2f%%  %-28s %-28s %s %s %s\n", ++rank, e.index + 1,
                  e.extEffect, e.ateEffect, scoredText(e.without, ev.config()).c_str(),
                  scoredText(e.alone, ev.config()).c_str(), editVerb(e.edit.kind),
                  e.edit.target.c_str(),
                  isSiteEdit(e.edit.kind) || !index.findStatement(e.edit.target)
                      ? describeEdit(e.edit, index).c_str()
                      : location(index, *index.findStatement(e.edit.target)).c_str());
    }
    return 0;
  }
  if (*check) {
    std::cout << patchPath << ": ok, " << p.edits.size() << " edit(s) against " << dbPath << "\n";
    return 0;
  }
  if (*show) {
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
    return 0;
  }
  const Variant v = applyPatch(p, index);
  reportSkipped(v, p);
  if (*diff) {
    std::cout << unifiedDiff(index, v);
    return 0;
  }
  // apply
  if (fs::exists(outDir) && !fs::is_empty(outDir) && !force) {
    throw Error(outDir + ": folder exists and is not empty (use --force to write into it)");
  }
  for (const auto& [path, text] : v.files) {
    const fs::path file = fs::path(outDir) / path;
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw Error(file.string() + ": write failed");
  }
  std::cerr << "kf-patch: " << v.applied.size() << " edit(s) applied, " << v.skipped.size()
            << " skipped; variant " << v.hash << " in " << outDir << "\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-patch", e);
}
