// kf-index: index the statements of a target into its mutation database (clang-tidy's shape:
// kf-index PATH... [-p BUILD_DIR] [-- EXTRA FLAGS]).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/indexer.h"

namespace fs = std::filesystem;

namespace {

void printStats(const kfgi::Index& index) {
  std::map<std::string, int> byKind, byKernel, byPipeline;
  std::map<int, const kfgi::Function*> fns;
  for (const auto& f : index.functions) fns[f.id] = &f;
  for (const auto& s : index.statements) {
    byKind[s.slot == kfgi::Slot::Stmt ? s.kind : kfgi::toString(s.slot)]++;
    const kfgi::Function* f = fns[s.functionId];
    byKernel[f && !f->kernel.empty() ? f->kernel : "(none)"]++;
    byPipeline[f && !f->pipeline.empty() ? f->pipeline : "(none)"]++;
  }
  std::printf("statements: %zu in %zu functions of %zu files\n", index.statements.size(),
              index.functions.size(), index.files.size());
  auto table = [](const char* title, const std::map<std::string, int>& m) {
    std::printf("\nper %s:\n", title);
    for (const auto& [k, n] : m) std::printf("  %-24s %6d\n", k.c_str(), n);
  };
  table("kind", byKind);
  table("kernel", byKernel);
  table("pipeline", byPipeline);
  std::map<std::string, int> bySite;
  for (const auto& x : index.sites) bySite[x.kind + " " + x.type]++;
  std::printf("\nsites: %zu literals and operators\n", index.sites.size());
  for (const auto& [k, n] : bySite) std::printf("  %-24s %6d\n", k.c_str(), n);
  std::map<std::string, int> skipped;
  for (const auto& k : index.skipped) skipped[k.reason]++;
  std::printf("\nskipped: %zu\n", index.skipped.size());
  for (const auto& [reason, n] : skipped) std::printf("  %-44s %6d\n", reason.c_str(), n);
}

nlohmann::ordered_json dump(const kfgi::Index& index) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["target"] = index.target;
  j["files"] = ordered_json::array();
  for (const auto& f : index.files)
    j["files"].push_back({{"id", f.id}, {"path", f.path}, {"hash", f.hash}});
  j["functions"] = ordered_json::array();
  for (const auto& f : index.functions) {
    j["functions"].push_back({{"id", f.id},
                              {"file", f.fileId},
                              {"name", f.name},
                              {"kernel", f.kernel},
                              {"pipeline", f.pipeline},
                              {"return_type", f.returnType}});
  }
  auto names = [](const std::vector<kfgi::NameRef>& v) {
    ordered_json a = ordered_json::array();
    for (const auto& n : v)
      a.push_back({{"name", n.name}, {"type", n.type}, {"decl", n.declKey}, {"local", n.isLocal}});
    return a;
  };
  j["skipped"] = ordered_json::array();
  for (const auto& k : index.skipped)
    j["skipped"].push_back({{"file", k.file}, {"line", k.line}, {"reason", k.reason}});
  j["statements"] = ordered_json::array();
  for (const auto& s : index.statements) {
    j["statements"].push_back({{"id", s.id},
                               {"function", s.functionId},
                               {"kind", s.kind},
                               {"slot", kfgi::toString(s.slot)},
                               {"range", {s.begin, s.end}},
                               {"lines", {s.lineBegin, s.colBegin, s.lineEnd, s.colEnd}},
                               {"text", s.text},
                               {"parent", s.parentId},
                               {"nesting", s.nesting},
                               {"loop_depth", s.loopDepth},
                               {"declares", names(s.declares)},
                               {"uses", names(s.uses)}});
  }
  j["sites"] = ordered_json::array();
  for (const auto& x : index.sites) {
    j["sites"].push_back({{"id", x.id},
                          {"statement", x.statementId},
                          {"kind", x.kind},
                          {"type", x.type},
                          {"range", {x.begin, x.end}},
                          {"at", {x.line, x.col}},
                          {"text", x.text}});
  }
  return j;
}

// What to index and how: the paths, the flags after --, the config's target and functions,
// and the compile database's folder.
kfgi::IndexOptions indexOptions(const kfgi::TargetConfig& cfg,
                                const std::vector<std::string>& paths,
                                const std::vector<std::string>& extra, const std::string& buildDir,
                                bool keepGoing, int jobs) {
  kfgi::IndexOptions o;
  o.paths = paths;
  o.extraArgs = extra;
  o.projectRoot = cfg.root;
  o.targetName = cfg.name;
  o.functions = cfg.functions;
  o.keepGoing = keepGoing;
  o.jobs = jobs;
  if (buildDir.empty()) {
    // The config's build_dir, else ROOT/build; without compile_commands.json the files are
    // parsed with the flags after -- alone, which the user should know.
    const fs::path def =
        cfg.buildDir.empty() ? fs::path(cfg.root) / "build" : fs::path(cfg.buildDir);
    if (fs::exists(def / "compile_commands.json")) {
      o.buildDir = def.string();
    } else {
      std::cerr
          << "kf-index: no compile_commands.json in " << def.string()
          << ": parsing with -std=c++20 and the flags after -- only (-p BUILD names a build folder)\n";
    }
  } else {
    o.buildDir = buildDir;
  }
  return o;
}

// Indexes and replaces the database's index with the new one; says what it skipped and did.
kfgi::IndexReport indexInto(const kfgi::IndexOptions& o, const std::string& dbPath) {
  const auto t0 = std::chrono::steady_clock::now();
  const kfgi::IndexReport report = kfgi::indexSources(o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // One line per reason here; every place is in --stats' counts and in --dump.
  std::map<std::string, int> skippedByReason;
  for (const auto& s : report.index.skipped) skippedByReason[s.reason]++;
  for (const auto& [reason, n] : skippedByReason)
    std::cerr << "kf-index: skipped " << n << " x " << reason << "\n";
  fs::create_directories(fs::absolute(dbPath).parent_path());
  kfgi::MutationDb db = kfgi::MutationDb::open(dbPath);
  db.replaceIndex(report.index);
  std::fprintf(stderr, "kf-index: %d file(s), %zu functions, %zu statements in %.2f s -> %s\n",
               report.filesIndexed, report.index.functions.size(), report.index.statements.size(),
               seconds, dbPath.c_str());
  return report;
}

}  // namespace

int main(int argc, char** argv) try {
  // Everything after `--` goes to the compiler, as with clang-tidy.
  std::vector<std::string> extra;
  int ownArgc = argc;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--") {
      extra.assign(argv + i + 1, argv + argc);
      ownArgc = i;
      break;
    }
  }
  CLI::App app{
      "kf-index: index every statement of a target's function bodies into its mutation database\n"
      "(SQLite) with Clang: byte ranges, kinds, kernel and pipeline, scope and types of names.\n"
      "PATHs are files or folders (a folder means the files of the compile database under it);\n"
      "with none, the config's files. Flags come from compile_commands.json; `-- FLAGS` adds more."};
  std::vector<std::string> paths;
  std::string buildDir, dbPath, configPath;
  bool stats = false, dumpJson = false, keepGoing = false;
  int jobs = 0;
  app.add_option("PATH", paths, "files or folders to index");
  app.add_option("-p", buildDir,
                 "folder with compile_commands.json (default: build/ of the project)");
  app.add_option("--db", dbPath, "mutation database (default: mutation-db/<target>.sqlite)");
  app.add_option("--config", configPath,
                 "target config (the files it indexes, the database it names)");
  app.add_option("-j,--jobs", jobs, "files parsed at once (default: one per core)")
      ->check(CLI::Range(1, 256));
  app.add_flag("--keep-going", keepGoing,
               "skip files that do not parse (reported) instead of failing");
  app.add_flag("--stats", stats, "print counts per kind, kernel and pipeline");
  app.add_flag("--dump", dumpJson, "print the index as JSON (alone: of the existing database)");
  if (auto stop = kfgi::cli::parse(app, "kf-index", ownArgc, argv)) return *stop;
  kfgi::TargetConfig cfg;
  const bool configGiven = !configPath.empty();
  if (!configPath.empty()) {
    cfg = kfgi::loadTargetConfig(configPath);
  } else {
    cfg.name = "target";
    cfg.root = fs::current_path().string();
  }
  if (dbPath.empty()) dbPath = kfgi::cli::defaultDatabase(cfg);
  // `kf-index --stats` / `--dump` alone read the database; with PATHs or --config they index
  // first.
  const bool onlyRead = paths.empty() && !configGiven && (stats || dumpJson);
  if (!onlyRead) {
    const bool wholeConfig = paths.empty();
    if (paths.empty()) {
      if (cfg.files.empty()) throw kfgi::Error("no PATH given and no config with index.files");
      for (const auto& f : cfg.files) paths.push_back((fs::path(cfg.root) / f).string());
    }
    kfgi::IndexOptions o = indexOptions(cfg, paths, extra, buildDir, keepGoing, jobs);
    o.allFunctionsDefined = wholeConfig && configGiven;
    // An existing database: this config's target, and sound before anything is written into it.
    if (fs::exists(dbPath) && fs::file_size(dbPath) > 0) {
      const kfgi::MutationDb existing = kfgi::MutationDb::open(dbPath, false);
      existing.checkIntegrity();
      if (!configPath.empty()) existing.checkTarget(cfg.name, configPath);
    }
    const kfgi::IndexReport report = indexInto(o, dbPath);
    if (stats) printStats(report.index);
    if (dumpJson) std::cout << dump(report.index).dump(1) << "\n";
    return 0;
  }
  kfgi::MutationDb db = kfgi::MutationDb::open(dbPath, false);
  const kfgi::Index index = db.loadIndex();
  if (stats) printStats(index);
  if (dumpJson) std::cout << dump(index).dump(1) << "\n";
  return 0;
} catch (const std::exception& e) {
  return kfgi::cli::fail("kf-index", e);
}
