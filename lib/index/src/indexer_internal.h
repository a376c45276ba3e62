// What the indexer's translation units (indexer.cpp: the Clang driver; file_indexer.cpp: one
// main file; ast_names.cpp: names of kinds, types and declarations) share.
#pragma once

#include <clang/AST/ASTContext.h>
#include <clang/AST/Decl.h>
#include <clang/AST/DeclTemplate.h>
#include <clang/AST/Stmt.h>
#include <clang/Basic/SourceManager.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kfgi/indexer.h"

namespace kfgi::detail {

// The reason a function defined in a header (not one of the given files) is skipped with.
inline const char* const kHeaderFunction =
    "function in a header (only the given files are indexed)";

struct Shared {
  const IndexOptions* options;
  Index* index;
  std::vector<Skipped>* skipped;
  std::set<std::string>* seenFiles;
  int* nextFunctionId;
  std::set<std::string>* reportedHeaderFunctions;  // "file:line", reported once over all files
};

// The kind word of a statement (its slot's rules depend on it).
std::string kindOf(const clang::Stmt* s);
// Does the statement's source range stop before its terminating ';'?
bool endsBeforeSemicolon(const clang::Stmt* s);
// The template parameter lists around `owner` (itself included), by depth: [0] the outermost.
std::vector<std::pair<std::string, const clang::TemplateParameterList*>> templateLists(
    const clang::Decl* owner);
// A type's canonical spelling; with `owner`, a template's type parameter named by its template.
std::string typeName(clang::QualType t, const clang::Decl* owner = nullptr);
std::string collapseSpace(const std::string& t);
// "file.cpp:offset" of a declaration.
std::string declKey(const clang::SourceManager& sm, const clang::Decl* d);
// Sets `needs` when `s` holds a break or continue that escapes it.
void escapingJumps(const clang::Stmt* s, bool inLoop, bool inSwitch, bool& needs);
// A path relative to the project root (absolute when outside it).
std::string relativeTo(const std::string& root, const std::string& path);
// Indexes the main file of a parsed translation unit (file `fileId`, `rel` under the root).
void indexMainFile(clang::ASTContext& ctx, Shared& shared, int fileId, const std::string& rel);

}  // namespace kfgi::detail
