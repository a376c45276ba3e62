#include "kfgi/edit_rules.h"

#include <algorithm>

namespace kfgi {

EditRules::EditRules(const Index& index) : index_(index) {
  for (const auto& d : index.declarations) declsByFunction_[d.functionId].push_back(&d);
  for (const auto& s : index.statements) statementsByFunction_[s.functionId].push_back(&s);
}

namespace {
void say(std::string* why, const std::string& text) {
  if (why) *why = text;
}
}  // namespace

// Every local name B uses must resolve at A's position to a declaration of the same type;
// names B uses that are global must be the same declaration (one translation unit).
bool EditRules::namesVisible(const Statement& a, const Statement& b, std::string* why) const {
  const auto it = declsByFunction_.find(a.functionId);
  for (const NameRef& use : b.uses) {
    if (!use.isLocal) {
      if (a.fileId != b.fileId) {
        say(why, "'" + use.name + "' is a global of another file");
        return false;
      }
      continue;
    }
    const Declaration* found = nullptr;
    if (it != declsByFunction_.end()) {
      for (const Declaration* d : it->second) {
        if (d->name != use.name || a.begin < d->visibleFrom || a.begin >= d->visibleTo) continue;
        // The innermost visible declaration wins (shadowing).
        if (!found || d->visibleFrom > found->visibleFrom) found = d;
      }
    }
    if (!found) {
      say(why, "'" + use.name + "' is not in scope at the target");
      return false;
    }
    if (found->type != use.type) {
      say(why, "'" + use.name + "' is " + found->type + " at the target, " + use.type +
                   " in the ingredient");
      return false;
    }
  }
  return true;
}

bool EditRules::contextFits(const Statement& a, const Statement& b, bool replacing,
                            std::string* why) const {
  if (a.slot != b.slot) {
    say(why, "slot " + toString(b.slot) + " cannot go into slot " + toString(a.slot));
    return false;
  }
  if (b.needsLoop && a.loopDepth == 0 && !(b.kind == "break" && a.inSwitch)) {
    say(why, "break/continue outside a loop");
    return false;
  }
  if (b.hasReturn) {
    const Function* fa = index_.findFunction(a.functionId);
    const Function* fb = index_.findFunction(b.functionId);
    if (!fa || !fb || fa->returnType != fb->returnType) {
      say(why, "return of another type");
      return false;
    }
  }
  for (const NameRef& n : b.declares) {
    if (!declarationFits(a, n, replacing, why)) return false;
  }
  return true;
}

// A declaration put at A must not redeclare a name of A's scope (it would not compile), nor hide
// a name visible there: the statements after it would use the new variable instead, often
// before it holds a value (undefined behaviour the compiler need not report).
bool EditRules::declarationFits(const Statement& a, const NameRef& n, bool replacing,
                                std::string* why) const {
  static const std::vector<const Declaration*> none;
  const auto it = declsByFunction_.find(a.functionId);
  const auto& decls = it == declsByFunction_.end() ? none : it->second;
  // What A declares counts unless A is replaced.
  const auto gone = [&](const Declaration* d) { return replacing && d->statementId == a.id; };
  for (const Declaration* d : decls) {
    if (d->name == n.name && !gone(d) && d->scopeBegin == a.scopeBegin) {
      say(why, "'" + n.name + "' is already declared in that scope");
      return false;
    }
  }
  for (const Declaration* d : decls) {
    if (d->name == n.name && !gone(d) && a.begin >= d->visibleFrom && a.begin < d->visibleTo) {
      const Statement* at = d->statementId.empty() ? nullptr : index_.findStatement(d->statementId);
      say(why, "'" + n.name + "' would hide the " +
                   (at ? "one declared at line " + std::to_string(at->lineBegin) : "parameter"));
      return false;
    }
  }
  if (const auto it = statementsByFunction_.find(a.functionId); it != statementsByFunction_.end()) {
    for (const Statement* s : it->second) {
      if (s->begin < a.begin) continue;
      for (const NameRef& u : s->uses) {
        if (!u.isLocal && u.name == n.name) {
          say(why, "'" + n.name + "' would hide the global that line " +
                       std::to_string(s->lineBegin) + " uses");
          return false;
        }
      }
    }
  }
  return true;
}

// Deleting or replacing A removes the names it declares; refuse while a later statement of
// the same scope uses one, unless the replacement declares it again with the same type.
bool EditRules::declarationsStillNeeded(const Statement& a, const Statement* keeps,
                                        std::string* why) const {
  if (a.declares.empty()) return false;
  const auto it = statementsByFunction_.find(a.functionId);
  if (it == statementsByFunction_.end()) return false;
  for (const NameRef& d : a.declares) {
    if (keeps) {
      bool kept = false;
      for (const NameRef& k : keeps->declares) kept |= k.name == d.name && k.type == d.type;
      if (kept) continue;
    }
    for (const Statement* s : it->second) {
      if (s->begin < a.end) continue;
      for (const NameRef& u : s->uses) {
        if (u.declKey == d.declKey) {
          say(why, "'" + d.name + "' is used later (line " + std::to_string(s->lineBegin) + ")");
          return true;
        }
      }
    }
  }
  return false;
}

// The return at the top of a non-void function's body is what keeps control from falling
// off its end (-Werror=return-type, and undefined behaviour without it).
bool EditRules::isFinalReturn(const Statement& a) const {
  if (a.kind != "return" || a.nesting != 1) return false;
  const Function* f = index_.findFunction(a.functionId);
  return f && f->returnType != "void";
}

bool EditRules::canDelete(const Statement& a, std::string* why) const {
  if (a.slot != Slot::Stmt) {
    say(why, "a " + toString(a.slot) + " slot can be replaced, not deleted");
    return false;
  }
  if (isFinalReturn(a)) {
    say(why, "the function would fall off its end without this return");
    return false;
  }
  return !declarationsStillNeeded(a, nullptr, why);
}

bool EditRules::canInsertBefore(const Statement& a, const Statement& b, std::string* why) const {
  if (a.slot != Slot::Stmt || b.slot != Slot::Stmt) {
    say(why, "only statements can be inserted");
    return false;
  }
  return contextFits(a, b, false, why) && namesVisible(a, b, why);
}

bool EditRules::canReplace(const Statement& a, const Statement& b, std::string* why) const {
  if (a.id == b.id) {
    say(why, "a statement replaced by itself");
    return false;
  }
  if (!contextFits(a, b, true, why) || !namesVisible(a, b, why)) return false;
  if (isFinalReturn(a) && b.kind != "return") {
    say(why, "the function would fall off its end without this return");
    return false;
  }
  return !declarationsStillNeeded(a, &b, why);
}

}  // namespace kfgi
