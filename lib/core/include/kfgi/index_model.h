// The statement index of a target, as kf-index builds it and the mutation database stores it,
// and the scope rules that say which edits may be made. No SQLite, no Clang here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace kfgi {

struct SourceFile {
  int id = 0;
  std::string path;  // relative to the project root
  std::string hash;  // contentHash(content)
  std::string content;
};

struct Function {
  int id = 0;
  int fileId = 0;
  std::string name, kernel, pipeline, returnType;
  unsigned bodyBegin = 0, bodyEnd = 0;
};

struct NameRef {
  std::string name, type, declKey;
  bool isLocal = false;
  bool operator==(const NameRef&) const = default;
};

// Where a statement stands in its parent: a statement of a block, or one of the parts of an if,
// for, while or do that only an expression or declaration of the same slot may replace. Stored
// and shown by its word (stmt, cond, for_init, for_cond, for_inc), which is also part of the
// statement's id.
enum class Slot { Stmt, Cond, ForInit, ForCond, ForInc };
const std::string& toString(Slot slot);
std::optional<Slot> slotNamed(std::string_view word);

struct Statement {
  std::string id;
  int fileId = 0, functionId = 0;
  std::string kind;  // expr decl return break continue if for while do switch compound null other
  Slot slot = Slot::Stmt;
  unsigned begin = 0, end = 0;
  int lineBegin = 0, colBegin = 0, lineEnd = 0, colEnd = 0;
  std::string text;
  std::string parentId;
  unsigned scopeBegin = 0;
  int nesting = 0, loopDepth = 0;
  bool inSwitch = false, needsLoop = false, hasReturn = false;
  std::vector<NameRef> uses, declares;
};

struct Declaration {
  int functionId = 0;
  std::string statementId;  // empty for parameters
  std::string name, type, declKey;
  unsigned scopeBegin = 0, visibleFrom = 0, visibleTo = 0;
};

// An expression-level mutation point inside an indexed statement:
//   literal:  a numeric literal (type int, unsigned, long, float, double, ...), its text as
//             written ("0.8f", "32766"); an edit puts another literal of the same type there;
//   operator: a built-in binary operator, its spelling ("<="), type the class it may be swapped
//             within ("relational": < <= > >=; see operatorClass in lib/patch).
struct Site {
  std::string id;  // "l..." or "o..." + 12 hex digits, stable like statement ids
  int fileId = 0, functionId = 0;
  std::string statementId;  // the innermost indexed statement or slot holding it
  std::string kind;         // literal | operator
  std::string type;         // literal: its type; operator: its class
  unsigned begin = 0, end = 0;
  int line = 0, col = 0;
  std::string text;
};

// Something the indexer saw but could not index, and why.
struct Skipped {
  std::string file;
  int line = 0;
  std::string reason;
};

struct Index {
  std::string target;
  std::vector<Skipped> skipped;
  std::vector<SourceFile> files;
  std::vector<Function> functions;
  std::vector<Statement> statements;  // sorted by (file, begin)
  std::vector<Declaration> declarations;
  std::vector<Site> sites;  // sorted by (file, begin)

  const Statement* findStatement(const std::string& id) const;
  const Site* findSite(const std::string& id) const;
  const Function* findFunction(int id) const;
  const SourceFile* findFile(int id) const;
  const SourceFile* findFile(const std::string& path) const;
  void buildLookup();  // call after filling or changing the vectors

 private:
  std::unordered_map<std::string, std::size_t> byId_, siteById_;
  std::unordered_map<int, std::size_t> functionById_, fileById_;
};

// FNV-1a 64-bit of the bytes, as 16 hex digits: the content hash of files and variants.
std::string contentHash(const std::string& bytes);

}  // namespace kfgi
