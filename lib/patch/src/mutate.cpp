#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>
#include <tuple>

#include "kfgi/error.h"
#include "kfgi/patch.h"

namespace kfgi {

std::size_t Rng::below(std::size_t n) {
  if (n == 0) throw Error("Rng::below(0)");
  // Lemire's multiply-shift: portable and, for n far below 2^64, unbiased enough to ignore.
  return static_cast<std::size_t>((static_cast<unsigned __int128>(engine_()) * n) >> 64);
}

double Rng::unit() { return (engine_() >> 11) * (1.0 / 9007199254740992.0); }

std::string Rng::state() const {
  std::ostringstream out;
  out << engine_;
  return out.str();
}

void Rng::restore(const std::string& state) {
  std::istringstream in(state);
  in >> engine_;
  if (!in) throw Error("cannot restore the random generator from its stored state");
}

namespace {
// Cumulative draw weights: each item's base weight (its pipeline's), mixed with its heat as
// weights.hot says: (1 - hot) * base / sum(base) + hot * base * heat / sum(base * heat). Without
// heat, the base weights themselves (the draws of a search without it, bit for bit).
std::vector<double> cumulative(const std::vector<double>& base, const std::vector<double>& heat,
                               double hot) {
  double sumBase = 0, sumHeat = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    sumBase += base[i];
    sumHeat += base[i] * heat[i];
  }
  std::vector<double> out;
  double total = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    double w = base[i];
    if (hot > 0 && sumHeat > 0 && sumBase > 0)
      w = (1 - hot) * base[i] / sumBase + hot * base[i] * heat[i] / sumHeat;
    out.push_back(total += w);
  }
  return out;
}

// The 1-based line of each byte offset of `text`, by binary search over the line starts.
struct LineTable {
  std::vector<unsigned> starts{0};
  explicit LineTable(const std::string& text) {
    for (unsigned i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts.push_back(i + 1);
    }
  }
  int lineOf(unsigned offset) const {
    return static_cast<int>(std::upper_bound(starts.begin(), starts.end(), offset) -
                            starts.begin());
  }
};

bool identifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Whether `text` calls `name`: the identifier, not part of a longer one, followed by '('.
bool calls(const std::string& text, const std::string& name) {
  for (std::size_t p = text.find(name); p != std::string::npos; p = text.find(name, p + 1)) {
    if (p > 0 && identifierChar(text[p - 1])) continue;
    std::size_t q = p + name.size();
    if (q < text.size() && identifierChar(text[q])) continue;
    while (q < text.size() && std::isspace(static_cast<unsigned char>(text[q]))) ++q;
    if (q < text.size() && text[q] == '(') return true;
  }
  return false;
}
// A condition (of an if, a loop, a for's init or increment) decides whether the statement it
// belongs to runs its body, so it is as hot as that statement: `frame <= 3` gating a kernel's
// call weighs the kernel, not the one comparison of its line. (A second pass: it does not rely
// on parents being indexed before their children.)
void conditionsAsHotAsTheirStatements(const Index& index, std::map<std::string, double>& heat) {
  for (const Statement& s : index.statements) {
    if (s.slot == Slot::Stmt || s.parentId.empty()) continue;
    const auto parent = heat.find(s.parentId);
    if (parent != heat.end()) heat[s.id] = std::max(heat[s.id], parent->second);
  }
}
}  // namespace

std::map<std::string, double> statementHeat(const Index& index, const LineHeat& lines) {
  auto rangeCost = [&](int fileId, int from, int to) {
    const SourceFile* f = index.findFile(fileId);
    if (!f) return 0.0;
    const auto file = lines.find(f->path);
    if (file == lines.end()) return 0.0;
    double sum = 0;
    for (auto it = file->second.lower_bound(from); it != file->second.end() && it->first <= to;
         ++it) {
      sum += std::max(0.0, it->second);
    }
    return sum;
  };
  std::map<int, LineTable> tables;
  auto table = [&](int fileId) -> const LineTable& {
    auto it = tables.find(fileId);
    if (it == tables.end()) {
      const SourceFile* f = index.findFile(fileId);
      it = tables.emplace(fileId, LineTable(f ? f->content : std::string())).first;
    }
    return it->second;
  };
  // Each function: its unqualified name, its own cost, the functions its body calls.
  struct Callee {
    std::string name;
    double self = 0;
    std::vector<std::size_t> calls;
  };
  std::vector<Callee> fns;
  for (const Function& f : index.functions) {
    const std::size_t colon = f.name.rfind("::");
    Callee c;
    c.name = colon == std::string::npos ? f.name : f.name.substr(colon + 2);
    const LineTable& t = table(f.fileId);
    c.self = rangeCost(f.fileId, t.lineOf(f.bodyBegin), t.lineOf(f.bodyEnd));
    fns.push_back(c);
  }
  auto calledBy = [&](const std::string& text) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < fns.size(); ++i) {
      if (!fns[i].name.empty() && calls(text, fns[i].name)) out.push_back(i);
    }
    return out;
  };
  for (std::size_t i = 0; i < fns.size(); ++i) {
    const Function& f = index.functions[i];
    const SourceFile* file = index.findFile(f.fileId);
    if (!file || f.bodyEnd > file->content.size() || f.bodyBegin > f.bodyEnd) continue;
    for (std::size_t j : calledBy(file->content.substr(f.bodyBegin, f.bodyEnd - f.bodyBegin))) {
      if (j != i) fns[i].calls.push_back(j);
    }
  }
  // Inclusive cost of a set of callees: every function reachable from them once.
  auto inclusive = [&](const std::vector<std::size_t>& roots, int own) {
    std::set<std::size_t> seen;
    std::vector<std::size_t> stack = roots;
    double sum = 0;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      if (static_cast<int>(i) == own || !seen.insert(i).second) continue;
      sum += fns[i].self;
      stack.insert(stack.end(), fns[i].calls.begin(), fns[i].calls.end());
    }
    return sum;
  };
  std::map<int, std::size_t> functionIndex;
  for (std::size_t i = 0; i < index.functions.size(); ++i) functionIndex[index.functions[i].id] = i;
  std::map<std::string, double> out;
  for (const Statement& s : index.statements) {
    const auto own = functionIndex.find(s.functionId);
    out[s.id] = rangeCost(s.fileId, s.lineBegin, s.lineEnd) +
                inclusive(calledBy(s.text),
                          own == functionIndex.end() ? -1 : static_cast<int>(own->second));
  }
  conditionsAsHotAsTheirStatements(index, out);
  return out;
}

Mutator::Mutator(const Index& index, MutationWeights weights, const LineHeat& heat)
    : index_(index), heat_(heat), rules_(index), weights_(std::move(weights)) {
  if (!(weights_.hot >= 0 && weights_.hot <= 1)) throw Error("weights.hot must lie in [0, 1]");
  // A statement's or site's weight: its function's pipeline weight (missing = 1).
  auto pipelineWeight = [&](int functionId) {
    const Function* f = index.findFunction(functionId);
    if (!f) return 1.0;
    const auto it = weights_.pipeline.find(f->pipeline);
    return it == weights_.pipeline.end() ? 1.0 : it->second;
  };
  // (No heat is computed when no draw uses it.)
  const std::map<std::string, double> heatOf = heat.empty() || weights_.hot <= 0
                                                   ? std::map<std::string, double>{}
                                                   : statementHeat(index, heat);
  auto heatOfStatement = [&](const std::string& id) {
    const auto it = heatOf.find(id);
    return it == heatOf.end() ? 0.0 : it->second;
  };
  std::vector<double> base, hotness;
  for (const Statement& s : index.statements) {
    base.push_back(std::max(0.0, pipelineWeight(s.functionId)));
    hotness.push_back(heatOfStatement(s.id));
    bySlot_[s.slot].push_back(&s);
  }
  cumulativeTargetWeight_ = cumulative(base, hotness, weights_.hot);
  if (index.statements.empty() || cumulativeTargetWeight_.back() <= 0) {
    throw Error("no statement can be a target (empty index or zero weights)");
  }
  std::vector<double> literalBase, literalHeat, operatorBase, operatorHeat;
  for (const Site& x : index.sites) {
    const double w = pipelineWeight(x.functionId);
    if (w <= 0) continue;
    if (x.kind == "literal" && !literalAlternatives(x, index).empty()) {
      literals_.push_back(&x);
      literalBase.push_back(w);
      literalHeat.push_back(heatOfStatement(x.statementId));
    } else if (x.kind == "operator" && operatorClass(x.type).size() > 1) {
      operators_.push_back(&x);
      operatorBase.push_back(w);
      operatorHeat.push_back(heatOfStatement(x.statementId));
    }
  }
  literalWeight_ = cumulative(literalBase, literalHeat, weights_.hot);
  operatorWeight_ = cumulative(operatorBase, operatorHeat, weights_.hot);
}

// A literal or operator edit of a site drawn by pipeline weight; false when there is none.
bool Mutator::siteEdit(Edit::Kind kind, Rng& rng, Edit& out) const {
  const bool literal = kind == Edit::Kind::Literal;
  const auto& pool = literal ? literals_ : operators_;
  const auto& weight = literal ? literalWeight_ : operatorWeight_;
  if (pool.empty()) return false;
  const double r = rng.unit() * weight.back();
  const std::size_t i = std::min<std::size_t>(
      std::upper_bound(weight.begin(), weight.end(), r) - weight.begin(), pool.size() - 1);
  const Site& x = *pool[i];
  std::vector<std::string> values;
  if (literal) {
    values = literalAlternatives(x, index_);
  } else {
    for (const auto& o : operatorClass(x.type)) {
      if (o != x.text) values.push_back(o);
    }
  }
  out.kind = kind;
  out.target = x.id;
  out.ingredient = values[rng.below(values.size())];
  return true;
}

const Statement& Mutator::pickTarget(Rng& rng) const {
  const double r = rng.unit() * cumulativeTargetWeight_.back();
  const auto it =
      std::upper_bound(cumulativeTargetWeight_.begin(), cumulativeTargetWeight_.end(), r);
  const std::size_t i =
      std::min<std::size_t>(it - cumulativeTargetWeight_.begin(), index_.statements.size() - 1);
  return index_.statements[i];
}

Edit Mutator::randomEdit(Rng& rng) const {
  // Site kinds without a site weigh nothing (a target with no literal or operator).
  const double literal = literals_.empty() ? 0 : weights_.literal,
               op = operators_.empty() ? 0 : weights_.op;
  const double statements = weights_.remove + weights_.insert + weights_.replace;
  const double total = statements + literal + op;
  if (total <= 0) throw Error("all edit-type weights are zero");
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double r = rng.unit() * total;
    if (r >= statements) {
      Edit e;
      if (siteEdit(r < statements + literal ? Edit::Kind::Literal : Edit::Kind::Operator, rng, e))
        return e;
      continue;
    }
    const Statement& a = pickTarget(rng);
    Edit e;
    e.target = a.id;
    if (r < weights_.remove) {
      if (!rules_.canDelete(a)) continue;
      e.kind = Edit::Kind::Delete;
      return e;
    }
    const auto& pool = bySlot_.at(a.slot);
    const Statement& b = *pool[rng.below(pool.size())];
    e.ingredient = b.id;
    if (r < weights_.remove + weights_.insert) {
      if (!rules_.canInsertBefore(a, b)) continue;
      e.kind = Edit::Kind::Insert;
    } else {
      if (!rules_.canReplace(a, b)) continue;
      e.kind = Edit::Kind::Replace;
    }
    return e;
  }
  throw Error("no valid random edit found in 100000 attempts (is the index too small?)");
}

namespace {
// What an insert or replace declares, and where: (function, scope, name) for each name its
// ingredient declares, in the target's scope. Nothing for a deletion or an unknown id.
std::vector<std::tuple<int, unsigned, std::string>> declaredInto(const Index& index,
                                                                 const Edit& e) {
  std::vector<std::tuple<int, unsigned, std::string>> out;
  if (e.kind == Edit::Kind::Delete || isSiteEdit(e.kind)) return out;
  const Statement* a = index.findStatement(e.target);
  const Statement* b = index.findStatement(e.ingredient);
  if (!a || !b) return out;
  for (const NameRef& n : b->declares) out.emplace_back(a->functionId, a->scopeBegin, n.name);
  return out;
}
}  // namespace

bool Mutator::redeclares(const Patch& p, const Edit& e) const {
  const auto mine = declaredInto(index_, e);
  if (mine.empty()) return false;
  for (const Edit& other : p.edits) {
    for (const auto& d : declaredInto(index_, other)) {
      if (std::find(mine.begin(), mine.end(), d) != mine.end()) return true;
    }
  }
  return false;
}

bool Mutator::sameChange(const Patch& p, const Edit& e) {
  return std::any_of(p.edits.begin(), p.edits.end(), [&](const Edit& f) {
    return f == e ||
           (e.kind != Edit::Kind::Insert && f.kind != Edit::Kind::Insert && f.target == e.target);
  });
}

Patch Mutator::mutate(const Patch& original, Rng& rng) const {
  const bool atBound = maxEdits_ > 0 && original.edits.size() >= kept_ + maxEdits_;
  const Patch parent = atBound ? withoutOne(original, rng) : original;
  Patch child = parent;
  for (int attempt = 0;; ++attempt) {
    const Edit e = randomEdit(rng);
    if (!redeclares(parent, e) && !sameChange(parent, e)) {
      child.edits.push_back(e);
      break;
    }
    if (attempt == 10000)
      throw Error("no random edit fits beside the patch's " + std::to_string(parent.edits.size()) +
                  " edits");
  }
  for (Edit& e : child.edits) e.line = 0;
  return child;
}

Patch Mutator::randomPatch(std::size_t edits, Rng& rng) const {
  Patch p;
  std::set<std::tuple<int, unsigned, std::string>> declared;
  for (std::size_t i = 0; i < edits; ++i) {
    for (int attempt = 0;; ++attempt) {
      const Edit e = randomEdit(rng);
      const auto mine = declaredInto(index_, e);
      if (std::none_of(mine.begin(), mine.end(),
                       [&](const auto& d) { return declared.count(d) > 0; }) &&
          !sameChange(p, e)) {
        declared.insert(mine.begin(), mine.end());
        p.edits.push_back(e);
        p.edits.back().line = 0;
        break;
      }
      if (attempt == 10000)
        throw Error("no random edit fits beside the patch's " + std::to_string(i) + " edits");
    }
  }
  return p;
}

Patch Mutator::crossover(const Patch& a, const Patch& b) const {
  Patch child = a;
  for (const Edit& e : b.edits) {
    if (!redeclares(child, e) && !sameChange(child, e)) child.edits.push_back(e);
  }
  if (maxEdits_ > 0 && child.edits.size() > kept_ + maxEdits_)
    child.edits.resize(kept_ + maxEdits_);
  for (Edit& e : child.edits) e.line = 0;
  return child;
}

Patch Mutator::withoutOne(const Patch& p, Rng& rng) const {
  if (p.edits.size() <= kept_) return p;
  Patch out = p;
  const std::size_t drop = kept_ + rng.below(p.edits.size() - kept_);
  out.edits.erase(out.edits.begin() + static_cast<std::ptrdiff_t>(drop));
  return out;
}

Patch Mutator::withEdit(const Patch& p, const Edit& e) {
  Patch out = p;
  if (isSiteEdit(e.kind)) {
    for (Edit& f : out.edits) {
      if (f.kind == e.kind && f.target == e.target) {
        f.ingredient = e.ingredient;
        f.line = 0;
        return out;
      }
    }
  }
  out.edits.push_back(e);
  return out;
}

namespace {
// Where a base leaves no room for another edit: inside a statement it deletes or replaces (the
// splicer skips an edit there), and at a statement holding a site it rewrote (deleting or
// replacing that statement is skipped too). A single there would be the base again.
class BaseFootprint {
 public:
  BaseFootprint(const Index& index, const Patch& base) {
    for (const Edit& e : base.edits) {
      if (e.kind == Edit::Kind::Delete || e.kind == Edit::Kind::Replace) {
        if (const Statement* s = index.findStatement(e.target))
          removed_.emplace_back(s->fileId, s->begin, s->end);
      } else if (isSiteEdit(e.kind)) {
        if (const Site* x = index.findSite(e.target))
          rewritten_.emplace_back(x->fileId, x->begin, x->end);
      }
    }
  }
  // [begin, end) lies in a statement the base deletes or replaces.
  bool removed(int file, unsigned begin, unsigned end) const {
    return std::any_of(removed_.begin(), removed_.end(), [&](const auto& r) {
      return std::get<0>(r) == file && std::get<1>(r) <= begin && end <= std::get<2>(r);
    });
  }
  // Deleting or replacing st would be skipped, or would be inside what the base removed.
  bool blocks(const Statement& st) const {
    return removed(st.fileId, st.begin, st.end) ||
           std::any_of(rewritten_.begin(), rewritten_.end(), [&](const auto& x) {
             return std::get<0>(x) == st.fileId && st.begin <= std::get<1>(x) &&
                    std::get<2>(x) <= st.end;
           });
  }

 private:
  std::vector<std::tuple<int, unsigned, unsigned>> removed_, rewritten_;
};
}  // namespace

std::vector<Edit> Mutator::sweepEdits(const Patch& base,
                                      const std::vector<Edit::Kind>& kinds) const {
  const BaseFootprint footprint(index_, base);
  const std::map<std::string, double> heat =
      heat_.empty() ? std::map<std::string, double>{} : statementHeat(index_, heat_);
  auto wanted = [&](Edit::Kind k) {
    return std::find(kinds.begin(), kinds.end(), k) != kinds.end();
  };
  auto heatOf = [&](const std::string& statementId) {
    const auto h = heat.find(statementId);
    return h == heat.end() ? 0.0 : h->second;
  };
  auto inPipeline = [&](int functionId) {
    const Function* f = index_.findFunction(functionId);
    const auto w = f ? weights_.pipeline.find(f->pipeline) : weights_.pipeline.end();
    return w == weights_.pipeline.end() || w->second > 0;
  };
  // (heat, rank of the kind, the site's or statement's edits), sorted hottest first.
  std::vector<std::tuple<double, int, std::vector<Edit>>> groups;
  for (const Site& x : index_.sites) {
    const bool literal = x.kind == "literal";
    if (!inPipeline(x.functionId) ||
        !wanted(literal ? Edit::Kind::Literal : Edit::Kind::Operator) ||
        footprint.removed(x.fileId, x.begin, x.end))
      continue;
    const Edit::Kind kind = literal ? Edit::Kind::Literal : Edit::Kind::Operator;
    Site at = x;
    const auto given = std::find_if(base.edits.begin(), base.edits.end(), [&](const Edit& e) {
      return e.kind == kind && e.target == x.id;
    });
    if (given != base.edits.end()) at.text = given->ingredient;  // around the base's value
    std::vector<Edit> edits;
    const std::vector<std::string> values = literal ? sweepValues(at) : operatorClass(x.type);
    for (const auto& v : values) {
      if (v != x.text && v != at.text) edits.push_back({kind, x.id, v, 0});
    }
    if (!edits.empty()) groups.emplace_back(heatOf(x.statementId), literal ? 0 : 1, edits);
  }
  if (wanted(Edit::Kind::Delete)) {
    for (const Statement& st : index_.statements) {
      const Edit e{Edit::Kind::Delete, st.id, "", 0};
      if (!inPipeline(st.functionId) || !rules_.canDelete(st) || footprint.blocks(st)) continue;
      groups.emplace_back(heatOf(st.id), 2, std::vector<Edit>{e});
    }
  }
  if (wanted(Edit::Kind::Replace)) {
    // Conditions only (an if's or loop's, a for's test): they decide which frames, pixels or
    // voxels get work, and each has few that fit its scope, where replacing every statement by
    // every other would be quadratic in the index.
    for (const Statement& st : index_.statements) {
      if ((st.slot != Slot::Cond && st.slot != Slot::ForCond) || !inPipeline(st.functionId) ||
          footprint.blocks(st))
        continue;
      std::vector<Edit> edits;
      for (const Statement* b : bySlot_.at(st.slot)) {
        if (b->text != st.text && rules_.canReplace(st, *b))
          edits.push_back({Edit::Kind::Replace, st.id, b->id, 0});
      }
      if (!edits.empty()) groups.emplace_back(heatOf(st.id), 3, edits);
    }
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
    return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) > std::get<0>(b)
                                            : std::get<1>(a) < std::get<1>(b);
  });
  std::vector<Edit> out;
  for (const auto& g : groups) out.insert(out.end(), std::get<2>(g).begin(), std::get<2>(g).end());
  return out;
}

}  // namespace kfgi
