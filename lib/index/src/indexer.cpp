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

#include "kfgi/error.h"

namespace fs = std::filesystem;
using namespace clang;

namespace kfgi {

namespace {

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
std::string typeName(QualType t, const Decl* owner = nullptr) {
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

// Collects the facts of one statement: names used from outside it, this, break/continue that
// escape it, returns.
class FactsVisitor : public RecursiveASTVisitor<FactsVisitor> {
 public:
  // `thisType`: the enclosing method's (null outside one), for the members a template reaches
  // by names it cannot resolve yet; `function`: the function the statement is in.
  FactsVisitor(const SourceManager& sm, unsigned begin, unsigned end, FileID file,
               QualType thisType, const Decl* function)
      : sm_(sm), begin_(begin), end_(end), file_(file), thisType_(thisType), function_(function) {}
  // A lambda's body is its own world, but what it captures (implicitly too) it uses.
  bool TraverseLambdaExpr(LambdaExpr* e) {
    for (const LambdaCapture& c : e->captures()) {
      if (c.capturesVariable()) {
        use(c.getCapturedVar());
      } else if (c.capturesThis()) {
        for (const DeclContext* dc = e->getLambdaClass()->getDeclContext(); dc;
             dc = dc->getParent()) {
          if (const auto* m = dyn_cast<CXXMethodDecl>(dc); m && m->isInstance()) {
            useThis(m->getThisType());
            break;
          }
        }
      }
    }
    return true;
  }
  bool VisitDeclRefExpr(DeclRefExpr* e) {
    use(e->getDecl());
    return true;
  }
  void use(const ValueDecl* d) {
    if (!isa<VarDecl>(d) && !isa<FunctionDecl>(d) && !isa<EnumConstantDecl>(d) &&
        !isa<BindingDecl>(d))
      return;
    const SourceLocation loc = sm_.getSpellingLoc(d->getLocation());
    const bool inside = sm_.getFileID(loc) == file_ && sm_.getFileOffset(loc) >= begin_ &&
                        sm_.getFileOffset(loc) < end_;
    if (inside) return;
    NameRef r;
    r.name = d->getNameAsString();
    r.type = typeName(d->getType(), d);
    r.declKey = declKey(sm_, d);
    const auto* v = dyn_cast<VarDecl>(d);
    r.isLocal = (v && v->isLocalVarDeclOrParm()) || isa<BindingDecl>(d);
    if (std::find(uses.begin(), uses.end(), r) == uses.end()) uses.push_back(r);
  }
  bool VisitCXXThisExpr(CXXThisExpr* e) {
    useThis(e->getType());
    return true;
  }
  void useThis(QualType type) {
    NameRef r{"this", typeName(type, function_), "this", true};
    if (std::find(uses.begin(), uses.end(), r) == uses.end()) uses.push_back(r);
  }
  // In a template, a member of a dependent base (`Base::size_`, `this` implied) or a call among
  // overloads that may be members is a name resolved only at instantiation: the statement needs
  // `this`, so that it moves only within the methods of its class.
  bool VisitCXXDependentScopeMemberExpr(CXXDependentScopeMemberExpr* e) {
    if (e->isImplicitAccess()) useEnclosingThis();
    return true;
  }
  bool VisitDependentScopeDeclRefExpr(DependentScopeDeclRefExpr*) {
    useEnclosingThis();
    return true;
  }
  bool VisitUnresolvedMemberExpr(UnresolvedMemberExpr* e) {
    if (e->isImplicitAccess()) useEnclosingThis();
    return true;
  }
  void useEnclosingThis() {
    if (!thisType_.isNull()) useThis(thisType_);
  }
  bool VisitReturnStmt(ReturnStmt*) {
    hasReturn = true;
    return true;
  }
  std::vector<NameRef> uses;
  bool hasReturn = false;

 private:
  const SourceManager& sm_;
  unsigned begin_, end_;
  FileID file_;
  QualType thisType_;
  const Decl* function_;
};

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

// The literal and operator sites of a function body. Constant contexts are left out: types
// (array sizes, template arguments) and case labels, where another value may not compile; so
// are literals that initialise a braced list (narrowing), and anything spelled by a macro.
class SiteVisitor : public RecursiveASTVisitor<SiteVisitor> {
 public:
  explicit SiteVisitor(const SourceManager& sm) : sm_(sm) {}
  struct Found {
    SourceLocation loc;
    unsigned length;
    std::string kind, type, text;
  };
  std::vector<Found> found;

  bool TraverseTypeLoc(TypeLoc) { return true; }
  bool TraverseTemplateArgumentLoc(const TemplateArgumentLoc&) { return true; }
  bool TraverseCaseStmt(CaseStmt* c) { return TraverseStmt(c->getSubStmt()); }
  bool TraverseStaticAssertDecl(StaticAssertDecl*) { return true; }
  bool VisitInitListExpr(InitListExpr* e) {
    for (Expr* init : e->inits()) {
      if (init) braced_.insert(init->IgnoreImplicit());
    }
    return true;
  }
  bool VisitIntegerLiteral(IntegerLiteral* e) {
    literal(e, e->getLocation());
    return true;
  }
  bool VisitFloatingLiteral(FloatingLiteral* e) {
    literal(e, e->getLocation());
    return true;
  }
  // (In a template an operator may be dependent: swapped within its class, the instantiation
  // decides whether the variant builds, as for any edit.)
  bool VisitBinaryOperator(BinaryOperator* e) {
    const std::string cls = operatorClassOf(e);
    if (cls.empty()) return true;
    const SourceLocation loc = e->getOperatorLoc();
    if (!loc.isFileID() || !sm_.isInMainFile(loc)) return true;
    const std::string op = BinaryOperator::getOpcodeStr(e->getOpcode()).str();
    found.push_back({loc, static_cast<unsigned>(op.size()), "operator", cls, op});
    return true;
  }

 private:
  static std::string operatorClassOf(const BinaryOperator* e) {
    const bool pointers =
        e->getLHS()->getType()->isPointerType() && e->getRHS()->getType()->isPointerType();
    switch (e->getOpcode()) {
      case BO_Add:
      case BO_Sub:
        return pointers ? "" : "additive";
      case BO_Mul:
      case BO_Div:
        return "multiplicative";
      case BO_LT:
      case BO_GT:
      case BO_LE:
      case BO_GE:
        return "relational";
      case BO_EQ:
      case BO_NE:
        return "equality";
      case BO_LAnd:
      case BO_LOr:
        return "logical";
      case BO_AddAssign:
      case BO_SubAssign:
        return "additive-assign";
      case BO_MulAssign:
      case BO_DivAssign:
        return "multiplicative-assign";
      default:
        return "";
    }
  }
  void literal(const Expr* e, SourceLocation loc) {
    if (braced_.count(e) || !loc.isFileID() || !sm_.isInMainFile(loc)) return;
    const LangOptions opts;
    const unsigned length = Lexer::MeasureTokenLength(loc, sm_, opts);
    const std::string text =
        sm_.getBufferData(sm_.getFileID(loc)).substr(sm_.getFileOffset(loc), length).str();
    if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.'))
      return;
    found.push_back({loc, length, "literal", typeName(e->getType()), text});
  }
  const SourceManager& sm_;
  std::set<const Expr*> braced_;
};

const char* const kHeaderFunction = "function in a header (only the given files are indexed)";

struct Shared {
  const IndexOptions* options;
  Index* index;
  std::vector<Skipped>* skipped;
  std::set<std::string>* seenFiles;
  int* nextFunctionId;
  std::set<std::string>* reportedHeaderFunctions;  // "file:line", reported once over all files
};

std::string relativeTo(const std::string& root, const std::string& path) {
  const std::string abs = fs::weakly_canonical(path).string();
  std::string rel = fs::path(abs).lexically_relative(root).string();
  return rel.empty() || rel.rfind("..", 0) == 0 ? abs : rel;
}

class FileIndexer {
 public:
  FileIndexer(ASTContext& ctx, Shared& shared, int fileId, const std::string& relPath)
      : ctx_(ctx),
        sm_(ctx.getSourceManager()),
        shared_(shared),
        fileId_(fileId),
        relPath_(relPath) {}

  void skipFunction(const FunctionDecl* fd, const std::string& why) {
    skip(fd->getLocation(), why);
  }
  void skipAt(SourceLocation l, const std::string& why) { skip(l, why); }
  // A function defined in a (non-system) header: only the given translation units are indexed.
  void skipInHeader(const FunctionDecl* fd) {
    const SourceLocation loc = sm_.getExpansionLoc(fd->getLocation());
    const std::string file = relativeTo(shared_.options->projectRoot, sm_.getFilename(loc).str());
    const int line = static_cast<int>(sm_.getExpansionLineNumber(loc));
    if (!shared_.reportedHeaderFunctions->insert(file + ":" + std::to_string(line)).second) return;
    shared_.skipped->push_back({file, line, kHeaderFunction});
  }

  void function(const FunctionDecl* fd) {
    const auto* body = dyn_cast_or_null<CompoundStmt>(fd->getBody());
    if (!body) return;
    const CharSourceRange bodyRange = fileRange(body->getSourceRange());
    if (bodyRange.isInvalid()) {
      skip(fd->getLocation(), "function body inside a macro");
      return;
    }
    Function f;
    f.id = (*shared_.nextFunctionId)++;
    f.fileId = fileId_;
    f.name = fd->getQualifiedNameAsString();
    const FunctionRole role = roleOf(shared_.options->functions, f.name);
    f.kernel = role.kernel;
    f.pipeline = role.pipeline;
    f.returnType = typeName(fd->getReturnType(), fd);
    f.bodyBegin = offset(bodyRange.getBegin());
    f.bodyEnd = offset(bodyRange.getEnd());
    fn_ = &f;
    signature_ = f.name + " " + typeName(fd->getType());
    occurrences_.clear();
    for (const ParmVarDecl* p : fd->parameters()) {
      if (p->getName().empty()) continue;
      declare(p, "", f.bodyBegin, f.bodyBegin, f.bodyEnd);
    }
    thisType_ = QualType();
    function_ = fd;
    if (const auto* m = dyn_cast<CXXMethodDecl>(fd); m && m->isInstance()) {
      thisType_ = m->getThisType();
      Declaration d;
      d.functionId = f.id;
      d.name = "this";
      d.type = typeName(m->getThisType(), m);
      d.declKey = "this";
      d.scopeBegin = f.bodyBegin;
      d.visibleFrom = f.bodyBegin;
      d.visibleTo = f.bodyEnd;
      shared_.index->declarations.push_back(d);
    }
    compound(body, "", 1, 0, false);
    sites(body, f);
    shared_.index->functions.push_back(f);
    fn_ = nullptr;
  }

 private:
  // Records the sites of the body (their statements are found once the ids are final).
  void sites(const CompoundStmt* body, const Function& f) {
    SiteVisitor v(sm_);
    v.TraverseStmt(const_cast<CompoundStmt*>(body));
    std::map<std::string, int> occurrences;
    for (const auto& x : v.found) {
      const unsigned b = offset(x.loc), e = b + x.length;
      Site site;
      site.fileId = fileId_;
      site.functionId = f.id;
      site.kind = x.kind;
      site.type = x.type;
      site.begin = b;
      site.end = e;
      site.line = static_cast<int>(sm_.getLineNumber(sm_.getMainFileID(), b));
      site.col = static_cast<int>(sm_.getColumnNumber(sm_.getMainFileID(), b));
      site.text = x.text;
      // Stable id: file, function, kind, text, and which occurrence of them in the function.
      const std::string key = relPath_ + "\n" + signature_ + "\n" + x.kind + "\n" + x.text;
      const int occurrence = occurrences[key]++;
      site.id = contentHash(key + "\n" + std::to_string(occurrence)).substr(0, 12);
      site.id.insert(site.id.begin(), x.kind == "literal" ? 'l' : 'o');
      shared_.index->sites.push_back(std::move(site));
    }
  }

  CharSourceRange fileRange(SourceRange r) const {
    return Lexer::makeFileCharRange(CharSourceRange::getTokenRange(r), sm_, ctx_.getLangOpts());
  }
  unsigned offset(SourceLocation l) const { return sm_.getFileOffset(l); }
  void skip(SourceLocation l, const std::string& why) {
    shared_.skipped->push_back({relPath_, static_cast<int>(sm_.getExpansionLineNumber(l)), why});
  }

  void declare(const VarDecl* v, const std::string& statementId, unsigned scopeBegin, unsigned from,
               unsigned to) {
    if (const auto* dd = dyn_cast<DecompositionDecl>(v)) {
      for (const BindingDecl* b : dd->bindings()) declareName(b, statementId, scopeBegin, from, to);
      return;
    }
    declareName(v, statementId, scopeBegin, from, to);
  }
  void declareName(const ValueDecl* v, const std::string& statementId, unsigned scopeBegin,
                   unsigned from, unsigned to) {
    Declaration d;
    d.functionId = fn_->id;
    d.statementId = statementId;
    d.name = v->getNameAsString();
    d.type = typeName(v->getType(), v);
    d.declKey = keyOf(v);
    d.scopeBegin = scopeBegin;
    d.visibleFrom = from;
    d.visibleTo = to;
    shared_.index->declarations.push_back(d);
  }
  std::string keyOf(const Decl* d) const { return declKey(sm_, d); }

  // Records one statement or slot; returns its id ("" when it cannot be indexed).
  std::string record(const Stmt* s, Slot slot, const std::string& parent, unsigned scopeBegin,
                     int nesting, int loopDepth, bool inSwitch) {
    CharSourceRange r = fileRange(s->getSourceRange());
    if (r.isInvalid() || sm_.getFileID(r.getBegin()) != sm_.getMainFileID()) {
      skip(s->getBeginLoc(), "statement begins or ends inside a macro");
      return "";
    }
    unsigned b = offset(r.getBegin()), e = offset(r.getEnd());
    if (slot == Slot::Stmt && endsBeforeSemicolon(s)) {
      const SourceLocation after = Lexer::findLocationAfterToken(
          r.getEnd().getLocWithOffset(-1), tok::semi, sm_, ctx_.getLangOpts(), false);
      if (after.isInvalid()) {
        // The ';' may follow the last token directly; scan the raw text.
        const StringRef buf = sm_.getBufferData(sm_.getMainFileID());
        std::size_t p = e;
        while (p < buf.size() &&
               (buf[p] == ' ' || buf[p] == '\t' || buf[p] == '\n' || buf[p] == '\r'))
          ++p;
        if (p < buf.size() && buf[p] == ';') {
          e = static_cast<unsigned>(p + 1);
        } else {
          skip(s->getBeginLoc(), "no ';' found after the statement (macro?)");
          return "";
        }
      } else {
        e = offset(after);
      }
    }
    const StringRef buf = sm_.getBufferData(sm_.getMainFileID());
    std::string text = buf.substr(b, e - b).str();
    if (slot == Slot::ForInit && !text.empty() && text.back() == ';') {
      text.pop_back();
      --e;
    }
    Statement st;
    st.fileId = fileId_;
    st.functionId = fn_->id;
    st.kind = kindOf(s);
    st.slot = slot;
    st.begin = b;
    st.end = e;
    st.lineBegin = sm_.getLineNumber(sm_.getMainFileID(), b);
    st.colBegin = sm_.getColumnNumber(sm_.getMainFileID(), b);
    st.lineEnd = sm_.getLineNumber(sm_.getMainFileID(), e > b ? e - 1 : e);
    st.colEnd = sm_.getColumnNumber(sm_.getMainFileID(), e > b ? e - 1 : e) + 1;
    st.text = text;
    st.parentId = parent;
    st.scopeBegin = scopeBegin;
    st.nesting = nesting;
    st.loopDepth = loopDepth;
    st.inSwitch = inSwitch;
    FactsVisitor facts(sm_, b, e, sm_.getMainFileID(), thisType_, function_);
    facts.TraverseStmt(const_cast<Stmt*>(s));
    st.uses = facts.uses;
    st.hasReturn = facts.hasReturn;
    bool needs = false;
    escapingJumps(s, false, false, needs);
    st.needsLoop = needs;
    if (const auto* ds = dyn_cast<DeclStmt>(s)) {
      for (const Decl* d : ds->decls()) {
        if (const auto* dd = dyn_cast<DecompositionDecl>(d)) {
          for (const BindingDecl* b : dd->bindings()) {
            st.declares.push_back(
                {b->getNameAsString(), typeName(b->getType(), b), keyOf(b), true});
          }
        } else if (const auto* v = dyn_cast<VarDecl>(d)) {
          st.declares.push_back({v->getNameAsString(), typeName(v->getType(), v), keyOf(v), true});
        }
      }
    }
    // Stable id: file, function, slot, text, and which occurrence of that text in the function.
    const std::string norm = collapseSpace(text);
    const std::string key = relPath_ + "\n" + signature_ + "\n" + toString(slot) + "\n" + norm;
    const int occurrence = occurrences_[key]++;
    std::string id = "s" + contentHash(key + "\n" + std::to_string(occurrence)).substr(0, 12);
    st.id = id;
    shared_.index->statements.push_back(std::move(st));
    return id;
  }

  void compound(const CompoundStmt* c, const std::string& parent, int nesting, int loopDepth,
                bool inSwitch) {
    const CharSourceRange r = fileRange(c->getSourceRange());
    if (r.isInvalid()) return;
    const unsigned scopeBegin = offset(r.getBegin()), scopeEnd = offset(r.getEnd());
    for (const Stmt* child : c->body()) {
      if (isa<CaseStmt>(child) || isa<DefaultStmt>(child) || isa<LabelStmt>(child)) {
        // Deleting a statement that carries a label would delete the label: index what it labels.
        const Stmt* sub = child;
        while (isa<SwitchCase>(sub) || isa<LabelStmt>(sub)) {
          sub = isa<SwitchCase>(sub) ? cast<SwitchCase>(sub)->getSubStmt()
                                     : cast<LabelStmt>(sub)->getSubStmt();
        }
        nested(sub, parent, scopeBegin, nesting, loopDepth, inSwitch);
        continue;
      }
      const std::string id =
          record(child, Slot::Stmt, parent, scopeBegin, nesting, loopDepth, inSwitch);
      if (const auto* ds = dyn_cast<DeclStmt>(child); ds && !id.empty()) {
        const unsigned declEnd = shared_.index->statements.back().end;
        for (const Decl* d : ds->decls()) {
          if (const auto* v = dyn_cast<VarDecl>(d)) declare(v, id, scopeBegin, declEnd, scopeEnd);
        }
      }
      structure(child, id.empty() ? parent : id, scopeBegin, nesting, loopDepth, inSwitch);
    }
  }

  // A sub-statement that is not a compound child: not indexed itself, but searched inside.
  void nested(const Stmt* s, const std::string& parent, unsigned scopeBegin, int nesting,
              int loopDepth, bool inSwitch) {
    if (!s) return;
    if (const auto* c = dyn_cast<CompoundStmt>(s)) {
      compound(c, parent, nesting + 1, loopDepth, inSwitch);
      return;
    }
    structure(s, parent, scopeBegin, nesting, loopDepth, inSwitch);
  }

  void structure(const Stmt* s, const std::string& id, unsigned scopeBegin, int nesting,
                 int loopDepth, bool inSwitch) {
    if (const auto* i = dyn_cast<IfStmt>(s)) {
      if (!i->getConditionVariable() && !i->getInit() && !i->isConsteval() && i->getCond()) {
        record(i->getCond(), Slot::Cond, id, scopeBegin, nesting, loopDepth, inSwitch);
      }
      nested(i->getThen(), id, scopeBegin, nesting, loopDepth, inSwitch);
      nested(i->getElse(), id, scopeBegin, nesting, loopDepth, inSwitch);
    } else if (const auto* f = dyn_cast<ForStmt>(s)) {
      const CharSourceRange fr = fileRange(f->getSourceRange());
      const unsigned forBegin = fr.isValid() ? offset(fr.getBegin()) : scopeBegin;
      const unsigned forEnd = fr.isValid() ? offset(fr.getEnd()) : scopeBegin;
      if (f->getInit()) {
        const std::string initId =
            record(f->getInit(), Slot::ForInit, id, forBegin, nesting, loopDepth, inSwitch);
        if (const auto* ds = dyn_cast<DeclStmt>(f->getInit()); ds && !initId.empty()) {
          const unsigned initEnd = shared_.index->statements.back().end;
          for (const Decl* d : ds->decls()) {
            if (const auto* v = dyn_cast<VarDecl>(d)) declare(v, initId, forBegin, initEnd, forEnd);
          }
        }
      }
      if (f->getCond() && !f->getConditionVariable())
        record(f->getCond(), Slot::ForCond, id, forBegin, nesting, loopDepth, inSwitch);
      if (f->getInc())
        record(f->getInc(), Slot::ForInc, id, forBegin, nesting, loopDepth, inSwitch);
      nested(f->getBody(), id, scopeBegin, nesting, loopDepth + 1, inSwitch);
    } else if (const auto* w = dyn_cast<WhileStmt>(s)) {
      if (!w->getConditionVariable())
        record(w->getCond(), Slot::Cond, id, scopeBegin, nesting, loopDepth, inSwitch);
      nested(w->getBody(), id, scopeBegin, nesting, loopDepth + 1, inSwitch);
    } else if (const auto* d = dyn_cast<DoStmt>(s)) {
      nested(d->getBody(), id, scopeBegin, nesting, loopDepth + 1, inSwitch);
      record(d->getCond(), Slot::Cond, id, scopeBegin, nesting, loopDepth, inSwitch);
    } else if (const auto* sw = dyn_cast<SwitchStmt>(s)) {
      nested(sw->getBody(), id, scopeBegin, nesting, loopDepth, true);
    } else if (const auto* c = dyn_cast<CompoundStmt>(s)) {
      compound(c, id, nesting + 1, loopDepth, inSwitch);
    } else if (const auto* r = dyn_cast<CXXForRangeStmt>(s)) {
      nested(r->getBody(), id, scopeBegin, nesting, loopDepth + 1, inSwitch);
    } else if (const auto* t = dyn_cast<CXXTryStmt>(s)) {
      nested(t->getTryBlock(), id, scopeBegin, nesting, loopDepth, inSwitch);
      for (unsigned h = 0; h < t->getNumHandlers(); ++h) {
        nested(t->getHandler(h)->getHandlerBlock(), id, scopeBegin, nesting, loopDepth, inSwitch);
      }
    }
  }

  ASTContext& ctx_;
  const SourceManager& sm_;
  Shared& shared_;
  int fileId_;
  std::string relPath_;
  Function* fn_ = nullptr;
  QualType thisType_;  // the function's, when it is an instance method
  const FunctionDecl* function_ = nullptr;
  std::string signature_;
  std::map<std::string, int> occurrences_;
};

class Visitor : public RecursiveASTVisitor<Visitor> {
 public:
  Visitor(FileIndexer& fi, const SourceManager& sm) : fi_(fi), sm_(sm) {}
  bool VisitFunctionDecl(FunctionDecl* fd) {
    if (!fd->doesThisDeclarationHaveABody() || fd->isImplicit()) return true;
    const SourceLocation loc = sm_.getExpansionLoc(fd->getLocation());
    if (!sm_.isInMainFile(loc)) {
      if (!sm_.isInSystemHeader(loc) && loc.isValid() && !sm_.getFilename(loc).empty())
        fi_.skipInHeader(fd);
      return true;
    }
    fi_.function(fd);
    return true;
  }
  // A lambda's body has its own returns and captures: not indexed, reported.
  bool TraverseLambdaExpr(LambdaExpr* e) {
    if (sm_.isInMainFile(sm_.getExpansionLoc(e->getBeginLoc())))
      fi_.skipAt(e->getBeginLoc(), "lambda body");
    return true;
  }

 private:
  FileIndexer& fi_;
  const SourceManager& sm_;
};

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
    FileIndexer fi(ctx, shared_, f.id, rel);
    Visitor v(fi, sm);
    v.TraverseDecl(ctx.getTranslationUnitDecl());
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
