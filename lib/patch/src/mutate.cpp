#include <algorithm>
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

Mutator::Mutator(const Index& index, MutationWeights weights)
    : index_(index), rules_(index), weights_(std::move(weights)) {
  double total = 0;
  // A statement's or site's weight: its function's pipeline weight (missing = 1).
  auto pipelineWeight = [&](int functionId) {
    const Function* f = index.findFunction(functionId);
    if (!f) return 1.0;
    const auto it = weights_.pipeline.find(f->pipeline);
    return it == weights_.pipeline.end() ? 1.0 : it->second;
  };
  for (const Statement& s : index.statements) {
    total += std::max(0.0, pipelineWeight(s.functionId));
    cumulativeTargetWeight_.push_back(total);
    bySlot_[s.slot].push_back(&s);
  }
  if (index.statements.empty() || total <= 0) throw Error("no statement can be a target (empty index or zero weights)");
  for (const Site& x : index.sites) {
    const double w = pipelineWeight(x.functionId);
    if (w <= 0) continue;
    if (x.kind == "literal" && !literalAlternatives(x, index).empty()) {
      literals_.push_back(&x);
      literalWeight_.push_back((literalWeight_.empty() ? 0 : literalWeight_.back()) + w);
    } else if (x.kind == "operator" && operatorClass(x.type).size() > 1) {
      operators_.push_back(&x);
      operatorWeight_.push_back((operatorWeight_.empty() ? 0 : operatorWeight_.back()) + w);
    }
  }
}

// A literal or operator edit of a site drawn by pipeline weight; false when there is none.
bool Mutator::siteEdit(Edit::Kind kind, Rng& rng, Edit& out) const {
  const bool literal = kind == Edit::Kind::Literal;
  const auto& pool = literal ? literals_ : operators_;
  const auto& weight = literal ? literalWeight_ : operatorWeight_;
  if (pool.empty()) return false;
  const double r = rng.unit() * weight.back();
  const std::size_t i = std::min<std::size_t>(std::upper_bound(weight.begin(), weight.end(), r) - weight.begin(),
                                              pool.size() - 1);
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
  const auto it = std::upper_bound(cumulativeTargetWeight_.begin(), cumulativeTargetWeight_.end(), r);
  const std::size_t i = std::min<std::size_t>(it - cumulativeTargetWeight_.begin(), index_.statements.size() - 1);
  return index_.statements[i];
}

Edit Mutator::randomEdit(Rng& rng) const {
  // Site kinds without a site weigh nothing (a target with no literal or operator).
  const double literal = literals_.empty() ? 0 : weights_.literal, op = operators_.empty() ? 0 : weights_.op;
  const double statements = weights_.remove + weights_.insert + weights_.replace;
  const double total = statements + literal + op;
  if (total <= 0) throw Error("all edit-type weights are zero");
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double r = rng.unit() * total;
    if (r >= statements) {
      Edit e;
      if (siteEdit(r < statements + literal ? Edit::Kind::Literal : Edit::Kind::Operator, rng, e)) return e;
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
std::vector<std::tuple<int, unsigned, std::string>> declaredInto(const Index& index, const Edit& e) {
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

Patch Mutator::mutate(const Patch& parent, Rng& rng) const {
  Patch child = parent;
  for (int attempt = 0;; ++attempt) {
    const Edit e = randomEdit(rng);
    if (!redeclares(parent, e)) {
      child.edits.push_back(e);
      break;
    }
    if (attempt == 10000) throw Error("no random edit fits beside the patch's " + std::to_string(parent.edits.size()) + " edits");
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
      if (std::none_of(mine.begin(), mine.end(), [&](const auto& d) { return declared.count(d) > 0; })) {
        declared.insert(mine.begin(), mine.end());
        p.edits.push_back(e);
        p.edits.back().line = 0;
        break;
      }
      if (attempt == 10000) throw Error("no random edit fits beside the patch's " + std::to_string(i) + " edits");
    }
  }
  return p;
}

Patch Mutator::crossover(const Patch& a, const Patch& b) const {
  Patch child = a;
  for (const Edit& e : b.edits) {
    if (!redeclares(child, e)) child.edits.push_back(e);
  }
  for (Edit& e : child.edits) e.line = 0;
  return child;
}

Patch Mutator::onePointCrossover(const Patch& a, const Patch& b, Rng& rng) {
  const std::size_t cutA = rng.below(a.edits.size() + 1), cutB = rng.below(b.edits.size() + 1);
  Patch child;
  child.edits.assign(a.edits.begin(), a.edits.begin() + cutA);
  child.edits.insert(child.edits.end(), b.edits.begin() + cutB, b.edits.end());
  for (Edit& e : child.edits) e.line = 0;
  return child;
}

}  // namespace kfgi
