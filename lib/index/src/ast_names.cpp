// How the index names what Clang shows it: statement kinds, types (template parameters by their
// template), declarations, and the jumps that escape a statement.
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
#include "kfgi/indexer.h"

namespace fs = std::filesystem;
using namespace clang;

namespace kfgi::detail {

std::string kindOf(const Stmt* s) {
  if (isa<Expr>(s)) return "expr";
  if (isa<DeclStmt>(s)) return "decl";
  if (isa<ReturnStmt>(s)) return "return";
  if (isa<BreakStmt>(s)) return "break";
  if (isa<ContinueStmt>(s)) return "continue";
  if (isa<IfStmt>(s)) return "if";
  if (isa<ForStmt>(s)) return "for";
  if (isa<WhileStmt>(s)) return "while";
  if (isa<DoStmt>(s)) return "do";
  if (isa<SwitchStmt>(s)) return "switch";
  if (isa<CompoundStmt>(s)) return "compound";
  if (isa<CXXForRangeStmt>(s)) return "range_for";
  if (isa<CXXTryStmt>(s)) return "try";
  if (isa<GotoStmt>(s)) return "goto";
  if (isa<NullStmt>(s)) return "null";
  return "other";
}

// Does the statement's source range stop before its terminating ';'? (Declarations and null
// statements include it; expression statements, return, break, continue, do and brace-less
// bodies ending in one of those do not.)
bool endsBeforeSemicolon(const Stmt* s) {
  if (!s) return false;
  if (isa<Expr>(s) || isa<ReturnStmt>(s) || isa<BreakStmt>(s) || isa<ContinueStmt>(s) ||
      isa<DoStmt>(s) || isa<GotoStmt>(s)) {
    return true;
  }
  if (const auto* i = dyn_cast<IfStmt>(s))
    return endsBeforeSemicolon(i->getElse() ? i->getElse() : i->getThen());
  if (const auto* f = dyn_cast<ForStmt>(s)) return endsBeforeSemicolon(f->getBody());
  if (const auto* w = dyn_cast<WhileStmt>(s)) return endsBeforeSemicolon(w->getBody());
  if (const auto* sw = dyn_cast<SwitchStmt>(s)) return endsBeforeSemicolon(sw->getBody());
  return false;
}

// The template parameter lists around `owner` (itself included), by depth: [0] the outermost.
std::vector<std::pair<std::string, const TemplateParameterList*>> templateLists(const Decl* owner) {
  std::vector<std::pair<std::string, const TemplateParameterList*>> lists;
  const auto* c = dyn_cast<DeclContext>(owner);
  for (c = c ? c : owner->getDeclContext(); c; c = c->getParent()) {
    if (const auto* fd = dyn_cast<FunctionDecl>(c)) {
      if (const auto* ft = fd->getDescribedFunctionTemplate())
        lists.emplace_back(fd->getQualifiedNameAsString(), ft->getTemplateParameters());
    } else if (const auto* ps = dyn_cast<ClassTemplatePartialSpecializationDecl>(c)) {
      lists.emplace_back(ps->getQualifiedNameAsString(), ps->getTemplateParameters());
    } else if (const auto* rd = dyn_cast<CXXRecordDecl>(c)) {
      if (const auto* ct = rd->getDescribedClassTemplate())
        lists.emplace_back(rd->getQualifiedNameAsString(), ct->getTemplateParameters());
    }
  }
  std::reverse(lists.begin(), lists.end());
  return lists;
}

// Canonical type spelling, with the folder dropped from "(lambda at /abs/dir/file.cpp:3:4)" so
// that the index does not depend on where the checkout lives. With `owner` (the declaration whose
// type it is), a template's type parameter, which Clang spells by position alone
// ("type-parameter-0-0", the same in every template), is named by its template and its name
// ("ns::Tree::Distance"): a type of one template then never matches another template's.
std::string typeName(QualType t, const Decl* owner) {
  std::string s = t.getCanonicalType().getAsString();
  const std::string marker = "(lambda at ";
  for (std::size_t p = s.find(marker); p != std::string::npos; p = s.find(marker, p + 1)) {
    const std::size_t start = p + marker.size();
    const std::size_t close = s.find(')', start);
    const std::size_t slash = s.rfind('/', close);
    if (slash != std::string::npos && slash >= start) s.erase(start, slash + 1 - start);
  }
  const std::string parameter = "type-parameter-";
  if (!owner || s.find(parameter) == std::string::npos) return s;
  const auto lists = templateLists(owner);
  std::string out;
  std::size_t from = 0;
  for (std::size_t p = s.find(parameter); p != std::string::npos; p = s.find(parameter, from)) {
    unsigned depth = 0, index = 0;
    int used = 0;
    out.append(s, from, p - from);
    from = p + parameter.size();
    if (std::sscanf(s.c_str() + from, "%u-%u%n", &depth, &index, &used) == 2 &&
        depth < lists.size() && index < lists[depth].second->size() &&
        !lists[depth].second->getParam(index)->getName().empty()) {
      out.append(lists[depth].first)
          .append("::")
          .append(lists[depth].second->getParam(index)->getName().str());
      from += static_cast<std::size_t>(used);
    } else {
      out.append(parameter);
    }
  }
  return out.append(s, from, std::string::npos);
}

std::string collapseSpace(const std::string& t) {
  std::string out;
  bool space = false;
  for (char c : t) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

// "file.cpp:offset" of a declaration: the same declaration gives the same key in every run.
std::string declKey(const SourceManager& sm, const Decl* d) {
  const SourceLocation loc = sm.getSpellingLoc(d->getLocation());
  const auto name = sm.getFilename(loc);
  return std::string(name.empty() ? "<builtin>" : fs::path(std::string(name)).filename().string()) +
         ":" + std::to_string(sm.getFileOffset(loc));
}

// break/continue in `s` that are not inside a loop (or, for break, a switch) within `s`.
void escapingJumps(const Stmt* s, bool inLoop, bool inSwitch, bool& needs) {
  if (!s || needs) return;
  if (isa<LambdaExpr>(s)) return;
  if (isa<ContinueStmt>(s) && !inLoop) needs = true;
  if (isa<BreakStmt>(s) && !inLoop && !inSwitch) needs = true;
  const bool loop =
      isa<ForStmt>(s) || isa<WhileStmt>(s) || isa<DoStmt>(s) || isa<CXXForRangeStmt>(s);
  for (const Stmt* c : s->children())
    escapingJumps(c, inLoop || loop, inSwitch || isa<SwitchStmt>(s), needs);
}

std::string relativeTo(const std::string& root, const std::string& path) {
  const std::string abs = fs::weakly_canonical(path).string();
  std::string rel = fs::path(abs).lexically_relative(root).string();
  return rel.empty() || rel.rfind("..", 0) == 0 ? abs : rel;
}

}  // namespace kfgi::detail
