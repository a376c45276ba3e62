// kf-patch: look at, check, apply and make patches (lists of statement edits).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/patch.h"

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
    std::cerr << "kf-patch: edit " << k + 1 << (p.edits[k].line ? " (line " + std::to_string(p.edits[k].line) + ")" : "")
              << " skipped: " << why << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kf-patch: show, check, diff, apply and draw patches of statement edits against a mutation database."};
  app.require_subcommand(1);
  std::string dbPath, configPath, patchPath, outDir;
  bool force = false;
  int edits = 1;
  std::uint64_t seed = 1;
  app.add_option("--db", dbPath, "mutation database (default: mutation-db/<target>.sqlite of the config)");
  app.add_option("--config", configPath, "target config (default: configs/kfusion.yaml when present)");
  auto* show = app.add_subcommand("show", "each edit with its statements' texts and locations");
  auto* diff = app.add_subcommand("diff", "the unified diff of the patch on stdout (git apply / patch -p1)");
  auto* apply = app.add_subcommand("apply", "write the variant's sources to --out DIR");
  auto* check = app.add_subcommand("check", "report unknown or stale ids and wrong slot kinds");
  auto* random = app.add_subcommand("random", "print a random valid patch");
  for (auto* sub : {show, diff, apply, check}) sub->add_option("PATCH", patchPath, "patch file, or - for stdin")->required();
  apply->add_option("--out", outDir, "output folder")->required();
  apply->add_flag("--force", force, "write into a non-empty folder");
  random->add_option("--edits", edits, "number of edits")->check(CLI::PositiveNumber)->capture_default_str();
  random->add_option("--seed", seed, "random seed")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kf-patch: " << e.what() << " (see kf-patch --help)\n";
    return 2;
  }
  try {
    if (dbPath.empty()) {
      if (configPath.empty() && fs::exists("configs/kfusion.yaml")) configPath = "configs/kfusion.yaml";
      if (configPath.empty()) throw Error("no --db given and no configs/kfusion.yaml here");
      const TargetConfig cfg = loadTargetConfig(configPath);
      dbPath = (fs::path(cfg.root) / "mutation-db" / (cfg.name + ".sqlite")).string();
    }
    const MutationDb db = MutationDb::open(dbPath, false);
    const Index index = db.loadIndex();
    if (*random) {
      const Mutator mutator(index);
      Rng rng(seed);
      Patch p;
      for (int i = 0; i < edits; ++i) p = mutator.mutate(p, rng);
      std::cout << printPatch(p, &index);
      return 0;
    }
    const Patch p = loadCheckedPatch(patchPath, index, db);
    if (*check) {
      std::cout << patchPath << ": ok, " << p.edits.size() << " edit(s) against " << dbPath << "\n";
      return 0;
    }
    if (*show) {
      for (std::size_t k = 0; k < p.edits.size(); ++k) {
        const Edit& e = p.edits[k];
        const Statement& t = *index.findStatement(e.target);
        const char* verb = e.kind == Edit::Kind::Delete ? "delete" : e.kind == Edit::Kind::Insert ? "insert before" : "replace";
        std::cout << k + 1 << ". " << verb << " " << e.target << "  " << location(index, t) << "\n" << indented(t.text) << "\n";
        if (!e.ingredient.empty()) {
          const Statement& i = *index.findStatement(e.ingredient);
          std::cout << "   " << (e.kind == Edit::Kind::Insert ? "the statement" : "with") << " " << e.ingredient << "  "
                    << location(index, i) << "\n" << indented(i.text) << "\n";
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
    std::cerr << "kf-patch: " << v.applied.size() << " edit(s) applied, " << v.skipped.size() << " skipped; variant "
              << v.hash << " in " << outDir << "\n";
  } catch (const std::exception& e) {
    std::cerr << "kf-patch: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
