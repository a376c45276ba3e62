// Benchmark of the index's scope rules: how many single edits drawn with them compile.
//   kfgi-edit-sampler DB --compile "g++ -std=c++20 -fsyntax-only -Werror=return-type -I..."
//       [--samples 1000] [--seed 1] [--deletions | --sites]
// Draws delete / insert / replace (conditions and for-header slots replaced by their own
// kind) in equal proportions, splices the byte ranges, compiles each variant with the given
// command and reports the rate per edit type. --deletions instead tries every statement that
// the rules allow to delete, one at a time; --sites draws literal and operator edits (half each)
// as the search's Mutator does.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "kfgi/db.h"
#include "kfgi/patch.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {
bool compiles(const std::string& command, const std::string& source, const fs::path& dir, int n) {
  const fs::path file = dir / ("variant" + std::to_string(n) + ".cpp");
  std::ofstream(file) << source;
  const std::string cmd = command + " " + file.string() + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: kfgi-edit-sampler DB --compile CMD [--samples N] [--seed S] [--deletions]\n";
    return 2;
  }
  std::string command;
  int samples = 1000;
  unsigned seed = 1;
  bool deletions = false, sites = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--compile" && i + 1 < argc)
      command = argv[++i];
    else if (a == "--samples" && i + 1 < argc)
      samples = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--deletions")
      deletions = true;
    else if (a == "--sites")
      sites = true;
    else {
      std::cerr << "kfgi-edit-sampler: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (command.empty()) {
    std::cerr << "kfgi-edit-sampler: --compile CMD is required\n";
    return 2;
  }
  try {
    const Index index = MutationDb::open(argv[1], false).loadIndex();
    const EditRules rules(index);
    const fs::path dir = fs::temp_directory_path() / ("kfgi-sampler-" + std::to_string(getpid()));
    fs::create_directories(dir);
    auto splice = [&](const Statement& a, const std::string& with) {
      const std::string& src = index.findFile(a.fileId)->content;
      return src.substr(0, a.begin) + with + src.substr(a.end);
    };
    if (deletions) {
      int tried = 0, ok = 0;
      for (const auto& s : index.statements) {
        if (!rules.canDelete(s)) continue;
        ++tried;
        const bool good = compiles(command, splice(s, ""), dir, 0);
        ok += good;
        if (!good)
          std::printf("  does not compile without: line %d: %s\n", s.lineBegin,
                      s.text.substr(0, 60).c_str());
      }
      std::printf("deletions allowed by the rules: %d, compile: %d (%.1f %%)\n", tried, ok,
                  100.0 * ok / tried);
      fs::remove_all(dir);
      return 0;
    }
    if (sites) {
      MutationWeights w;
      w.remove = w.insert = w.replace = 0;
      w.literal = w.op = 1;
      const Mutator mutator(index, w);
      Rng rng(seed);
      std::map<std::string, std::pair<int, int>> rate;
      for (int n = 0; n < samples; ++n) {
        const Edit e = mutator.randomEdit(rng);
        const Variant v = applyPatch(Patch{{e}}, index);
        const bool good = compiles(command, v.files.begin()->second, dir, n % 4);
        auto& r = rate[editVerb(e.kind)];
        ++r.first;
        r.second += good;
        if (!good)
          std::printf("  does not compile: %s %s\n", editVerb(e.kind),
                      describeEdit(e, index).c_str());
      }
      int tried = 0, ok = 0;
      for (const auto& [name, r] : rate) {
        std::printf("%-18s %5d tried %5d compile  %5.1f %%\n", name.c_str(), r.first, r.second,
                    100.0 * r.second / r.first);
        tried += r.first;
        ok += r.second;
      }
      std::printf("site edits: %d, compile: %d (%.1f %%)\n", tried, ok, 100.0 * ok / tried);
      fs::remove_all(dir);
      return 0;
    }
    std::mt19937 rng(seed);
    std::map<std::string, std::pair<int, int>> rate;  // type -> (tried, compiled)
    std::uniform_int_distribution<std::size_t> pick(0, index.statements.size() - 1);
    for (int n = 0; n < samples; ++n) {
      const int type = n % 3;  // delete, insert, replace in equal proportions
      std::string name, source;
      for (int attempt = 0; attempt < 10000 && source.empty(); ++attempt) {
        const Statement& a = index.statements[pick(rng)];
        if (type == 0) {
          if (!rules.canDelete(a)) continue;
          name = "delete";
          source = splice(a, "");
        } else {
          const Statement& b = index.statements[pick(rng)];
          if (type == 1 && rules.canInsertBefore(a, b)) {
            name = "insert";
            source = splice(a, b.text + "\n" + a.text);
          } else if (type == 2 && rules.canReplace(a, b)) {
            name = a.slot == Slot::Stmt ? "replace" : "replace-" + toString(a.slot);
            source = splice(a, b.text);
          }
        }
      }
      if (source.empty()) continue;
      auto& r = rate[name];
      ++r.first;
      r.second += compiles(command, source, dir, n % 4);
    }
    int tried = 0, ok = 0;
    for (const auto& [name, r] : rate) {
      std::printf("%-18s %5d tried %5d compile  %5.1f %%\n", name.c_str(), r.first, r.second,
                  100.0 * r.second / r.first);
      tried += r.first;
      ok += r.second;
    }
    std::printf("%-18s %5d tried %5d compile  %5.1f %%\n", "all", tried, ok, 100.0 * ok / tried);
    fs::remove_all(dir);
  } catch (const std::exception& e) {
    std::cerr << "kfgi-edit-sampler: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
