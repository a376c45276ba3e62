#include "kfgi/indexer.h"

#include <clang/AST/ASTConsumer.h>
#include <clang/AST/ASTContext.h>
#include <clang/AST/RecursiveASTVisitor.h>
#include <clang/Basic/SourceManager.h>
#include <clang/Frontend/CompilerInstance.h>
#include <clang/Frontend/FrontendAction.h>
#include <clang/Frontend/TextDiagnosticPrinter.h>
#include <clang/Lex/Lexer.h>
#include <clang/Lex/PPCallbacks.h>
#include <clang/Lex/Preprocessor.h>
#include <clang/Tooling/CompilationDatabase.h>
#include <clang/Tooling/Tooling.h>
#include <llvm/Support/VirtualFileSystem.h>
#include <llvm/Support/raw_ostream.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "indexer_internal.h"
#include "kfgi/error.h"

namespace fs = std::filesystem;
using namespace clang;

namespace kfgi {

using namespace detail;

namespace {

// Lines of the main file where an inactive #if/#ifdef branch begins: its code is invisible.
class InactiveBranches : public PPCallbacks {
 public:
  InactiveBranches(const SourceManager& sm, std::vector<int>& lines) : sm_(sm), lines_(lines) {}
  void SourceRangeSkipped(SourceRange range, SourceLocation) override {
    if (sm_.isInMainFile(range.getBegin()))
      lines_.push_back(static_cast<int>(sm_.getSpellingLineNumber(range.getBegin())));
  }

 private:
  const SourceManager& sm_;
  std::vector<int>& lines_;
};

class Consumer : public ASTConsumer {
 public:
  Consumer(Shared& shared, const SourceManager& sm) : shared_(shared), sm_(sm) {}
  std::vector<int> inactiveLines;
  // The bodies of functions in system headers (the standard library, installed libraries) are
  // never indexed nor reported: skipping them saves most of a file's parse.
  bool shouldSkipFunctionBody(Decl* d) override {
    return sm_.isInSystemHeader(sm_.getExpansionLoc(d->getLocation()));
  }
  void HandleTranslationUnit(ASTContext& ctx) override {
    const SourceManager& sm = ctx.getSourceManager();
    const auto entry = sm.getFileEntryRefForID(sm.getMainFileID());
    if (!entry) return;
    const std::string rel = relativeTo(shared_.options->projectRoot, std::string(entry->getName()));
    if (!shared_.seenFiles->insert(rel).second) return;
    if (ctx.getDiagnostics().hasErrorOccurred()) {
      shared_.skipped->push_back({rel, 0, "does not compile; not indexed"});
      return;
    }
    SourceFile f;
    f.id = static_cast<int>(shared_.index->files.size()) + 1;
    f.path = rel;
    f.content = sm.getBufferData(sm.getMainFileID()).str();
    f.hash = contentHash(f.content);
    shared_.index->files.push_back(f);
    for (int line : inactiveLines)
      shared_.skipped->push_back({rel, line, "inactive preprocessor branch"});
    indexMainFile(ctx, shared_, f.id, rel);
  }

 private:
  Shared& shared_;
  const SourceManager& sm_;
};

class Action : public ASTFrontendAction {
 public:
  explicit Action(Shared& shared) : shared_(shared) {}
  std::unique_ptr<ASTConsumer> CreateASTConsumer(CompilerInstance& ci, StringRef) override {
    auto consumer = std::make_unique<Consumer>(shared_, ci.getSourceManager());
    ci.getFrontendOpts().SkipFunctionBodies = true;  // asks Consumer::shouldSkipFunctionBody
    ci.getPreprocessor().addPPCallbacks(
        std::make_unique<InactiveBranches>(ci.getSourceManager(), consumer->inactiveLines));
    return consumer;
  }

 private:
  Shared& shared_;
};

class Factory : public tooling::FrontendActionFactory {
 public:
  explicit Factory(Shared& shared) : shared_(shared) {}
  std::unique_ptr<FrontendAction> create() override { return std::make_unique<Action>(shared_); }

 private:
  Shared& shared_;
};

// A file built by several targets (the kernels of a library and of a program, say) has several
// commands; the index is made from the first (a second parse would only be discarded).
class FirstCommandOnly : public tooling::CompilationDatabase {
 public:
  explicit FirstCommandOnly(const tooling::CompilationDatabase& base) : base_(base) {}
  std::vector<tooling::CompileCommand> getCompileCommands(StringRef file) const override {
    std::vector<tooling::CompileCommand> commands = base_.getCompileCommands(file);
    if (commands.size() > 1) commands.resize(1);
    return commands;
  }
  std::vector<std::string> getAllFiles() const override { return base_.getAllFiles(); }

 private:
  const tooling::CompilationDatabase& base_;
};

// One file's index, numbered from 1, and Clang's messages about it.
struct Part {
  Index index;
  std::set<std::string> seen, headerFunctions;
  int nextFunctionId = 1;
  std::string diagnostics;
};

// Parses one file with a ClangTool of its own: its own view of the file system (with its own
// working directory, where the default one changes the process's), so that several files can be
// parsed at once, one per thread; Clang's messages are kept to be printed in file order.
Part parseFile(const tooling::CompilationDatabase& cdb, const std::string& file,
               const IndexOptions& o) {
  Part part;
  const FirstCommandOnly first(cdb);
  tooling::ClangTool tool(first, {file}, std::make_shared<PCHContainerOperations>(),
                          llvm::IntrusiveRefCntPtr<llvm::vfs::FileSystem>(
                              llvm::vfs::createPhysicalFileSystem().release()));
  tool.appendArgumentsAdjuster([](const tooling::CommandLineArguments& args, StringRef) {
    tooling::CommandLineArguments out;
    for (const auto& a : args) {
      // g++-only flags clang rejects.
      if (a.rfind("-fconcepts-diagnostics-depth", 0) == 0 || a == "-fno-fat-lto-objects") continue;
      out.push_back(a);
    }
    return out;
  });
  // -w: the target's warnings are not ours to report; errors still print.
  std::vector<std::string> extra = {"-resource-dir=" KFGI_CLANG_RESOURCE_DIR,
                                    "-Wno-unknown-warning-option", "-w"};
  if (!o.buildDir.empty()) extra.insert(extra.end(), o.extraArgs.begin(), o.extraArgs.end());
  tool.appendArgumentsAdjuster(
      tooling::getInsertArgumentAdjuster(extra, tooling::ArgumentInsertPosition::END));
  llvm::raw_string_ostream messages(part.diagnostics);
  TextDiagnosticPrinter printer(messages, new DiagnosticOptions());
  tool.setDiagnosticConsumer(&printer);
  Shared shared{&o,         &part.index,          &part.index.skipped,
                &part.seen, &part.nextFunctionId, &part.headerFunctions};
  Factory factory(shared);
  tool.run(&factory);
  messages.flush();
  return part;
}

// Appends one file's index to the whole, numbering its file and functions after those already
// there, and reporting a header's function once over all files: the result is the one a single
// ClangTool over all files in this order gives.
void append(Index& into, Part& part, std::set<std::string>& seen,
            std::set<std::string>& headerFunctions) {
  const int fileBase = static_cast<int>(into.files.size());
  const int functionBase = static_cast<int>(into.functions.size());
  seen.insert(part.seen.begin(), part.seen.end());
  for (auto& k : part.index.skipped) {
    if (k.reason == kHeaderFunction &&
        !headerFunctions.insert(k.file + ":" + std::to_string(k.line)).second)
      continue;
    into.skipped.push_back(std::move(k));
  }
  for (auto& f : part.index.files) {
    f.id += fileBase;
    into.files.push_back(std::move(f));
  }
  for (auto& f : part.index.functions) {
    f.id += functionBase;
    f.fileId += fileBase;
    into.functions.push_back(std::move(f));
  }
  for (auto& d : part.index.declarations) {
    d.functionId += functionBase;
    into.declarations.push_back(std::move(d));
  }
  auto moveInFile = [&](auto& from, auto& to) {  // statements and sites: in a file and a function
    for (auto& x : from) {
      x.fileId += fileBase;
      x.functionId += functionBase;
      to.push_back(std::move(x));
    }
  };
  moveInFile(part.index.statements, into.statements);
  moveInFile(part.index.sites, into.sites);
}

// The compile database: the build folder's, or the flags after -- alone.
std::unique_ptr<tooling::CompilationDatabase> compileDatabase(const IndexOptions& o) {
  std::unique_ptr<tooling::CompilationDatabase> cdb;
  std::string err;
  if (!o.buildDir.empty()) {
    cdb = tooling::CompilationDatabase::loadFromDirectory(o.buildDir, err);
    if (!cdb) throw Error(o.buildDir + ": no compile_commands.json (" + err + ")");
    // A header has no command of its own: it gets the one of the closest translation unit
    // (as clangd does), parsed as a C++ header.
    cdb = tooling::inferMissingCompileCommands(std::move(cdb));
  } else {
    std::vector<std::string> args = {"-std=c++20"};
    args.insert(args.end(), o.extraArgs.begin(), o.extraArgs.end());
    cdb = std::make_unique<tooling::FixedCompilationDatabase>(".", args);
  }
  return cdb;
}

// The files to index, sorted and once each.
std::vector<std::string> filesToIndex(const IndexOptions& o,
                                      const tooling::CompilationDatabase& cdb) {
  // Folders mean the files of the compile database under them.
  std::vector<std::string> files;
  for (const auto& p : o.paths) {
    if (fs::is_directory(p)) {
      const std::string dir = fs::weakly_canonical(p).string() + "/";
      for (const auto& f : cdb.getAllFiles()) {
        if (fs::weakly_canonical(f).string().rfind(dir, 0) == 0)
          files.push_back(fs::weakly_canonical(f).string());
      }
    } else if (fs::exists(p)) {
      files.push_back(fs::weakly_canonical(p).string());
    } else {
      throw Error(p + ": no such file or folder");
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  if (files.empty())
    throw Error("nothing to index (no source files under the given paths in the compile database)");

  return files;
}

// Parses every file; the first failure, in file order, is thrown.
std::vector<Part> parseAll(const tooling::CompilationDatabase& cdb,
                           const std::vector<std::string>& files, const IndexOptions& o) {
  // One file per job, `jobs` at once (default: one per core), appended in file order.
  std::vector<Part> parts(files.size());
  std::vector<std::exception_ptr> failures(files.size());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::min<std::size_t>(o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : cores, files.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < files.size();) {
      try {
        parts[i] = parseFile(cdb, files[i], o);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  for (const auto& f : failures) {
    if (f) std::rethrow_exception(f);
  }
  return parts;
}

// Makes ids unique: the second item with an id gets "-1" appended, the third "-2".
template <class T>
void numberRepeatedIds(std::vector<T>& items) {
  std::map<std::string, int> seen;
  for (auto& x : items) {
    const int n = seen[x.id]++;
    if (n > 0) x.id.append("-").append(std::to_string(n));
  }
}

// Statements in file order with unique ids; each site under the statement that holds it.
void numberAndPlace(Index& index) {
  std::sort(index.statements.begin(), index.statements.end(),
            [](const Statement& a, const Statement& b) {
              if (a.fileId != b.fileId) return a.fileId < b.fileId;
              if (a.begin != b.begin) return a.begin < b.begin;
              return a.end > b.end;
            });
  // Ids must be unique; a clash (same text, same function, same occurrence) cannot happen,
  // but two functions with one qualified name (overloads) could: number them.
  numberRepeatedIds(index.statements);
  // Each site belongs to the innermost statement or slot of its function that holds it; a site
  // in none (a default argument, say) cannot be edited.
  std::map<int, std::vector<const Statement*>> byFunction;
  for (const auto& s : index.statements) byFunction[s.functionId].push_back(&s);
  auto& sites = index.sites;
  for (auto& x : sites) {
    const Statement* holder = nullptr;
    for (const Statement* st : byFunction[x.functionId]) {
      if (st->begin <= x.begin && x.end <= st->end &&
          (!holder || st->end - st->begin < holder->end - holder->begin)) {
        holder = st;
      }
    }
    x.statementId = holder ? holder->id : "";
  }
  std::erase_if(sites, [](const Site& x) { return x.statementId.empty(); });
  std::sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) {
    return a.fileId != b.fileId ? a.fileId < b.fileId : a.begin < b.begin;
  });
  numberRepeatedIds(sites);
}

}  // namespace

namespace {

// Every function the config names in index.functions is one the files define (as roleOf matches
// names): a misspelt name would leave its kernel's cost in pipeline "other", silently.
void checkFunctionsNamed(const IndexOptions& o, const Index& index) {
  std::string unmatched;
  for (const auto& [name, role] : o.functions) {
    const std::map<std::string, FunctionRole> one{{name, {"\x01", "\x01"}}};
    const bool found =
        std::any_of(index.functions.begin(), index.functions.end(),
                    [&](const Function& f) { return roleOf(one, f.name).kernel == "\x01"; });
    if (!found) unmatched += (unmatched.empty() ? "" : ", ") + name;
  }
  if (!unmatched.empty()) {
    std::string defined;
    int shown = 0;
    for (const auto& f : index.functions) {
      if (shown++ == 12) {
        defined += ", ...";
        break;
      }
      defined += (defined.empty() ? "" : ", ") + f.name;
    }
    throw Error("index.functions names " + unmatched +
                ", which no indexed file defines (misspelt? functions found: " + defined +
                "); nothing indexed");
  }
}

}  // namespace

IndexReport indexSources(const IndexOptions& o) {
  IndexReport report;
  report.index.target = o.targetName;
  const std::unique_ptr<tooling::CompilationDatabase> cdb = compileDatabase(o);
  const std::vector<std::string> files = filesToIndex(o, *cdb);
  std::vector<Part> parts = parseAll(*cdb, files, o);
  std::set<std::string> seen, headerFunctions;
  for (std::size_t i = 0; i < files.size(); ++i) {
    llvm::errs() << parts[i].diagnostics;
    append(report.index, parts[i], seen, headerFunctions);
  }
  for (const auto& f : files) {
    const std::string rel = fs::path(f).lexically_relative(o.projectRoot).string();
    if (!seen.count(rel) && !seen.count(f))
      report.index.skipped.push_back({rel, 0, "could not be parsed; not indexed"});
  }
  std::string broken;
  for (const auto& s : report.index.skipped) {
    if (s.line == 0) broken += (broken.empty() ? "" : ", ") + s.file;
  }
  if (!broken.empty() && !o.keepGoing) {
    throw Error(
        broken +
        ": does not compile (Clang's errors above); nothing indexed (--keep-going skips such files)");
  }
  // A header that is itself among the indexed files is not "only included".
  std::set<std::string> indexed;
  for (const auto& f : report.index.files) indexed.insert(f.path);
  std::erase_if(report.index.skipped, [&](const Skipped& s) {
    return s.reason == kHeaderFunction && indexed.count(s.file);
  });
  report.filesIndexed = static_cast<int>(report.index.files.size());
  if (report.index.files.empty()) throw Error("no file could be indexed (Clang's errors above)");
  if (o.allFunctionsDefined) checkFunctionsNamed(o, report.index);
  numberAndPlace(report.index);
  report.index.buildLookup();
  return report;
}

}  // namespace kfgi
