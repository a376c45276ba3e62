// One translation unit's main file indexed: its functions' statements with their facts (names
// used, declarations, jumps, returns) and their literal and operator sites.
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

namespace kfgi {

using namespace detail;

namespace {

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

}  // namespace

void detail::indexMainFile(ASTContext& ctx, Shared& shared, int fileId, const std::string& rel) {
  FileIndexer fi(ctx, shared, fileId, rel);
  Visitor v(fi, ctx.getSourceManager());
  v.TraverseDecl(ctx.getTranslationUnitDecl());
}

}  // namespace kfgi
