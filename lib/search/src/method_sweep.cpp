// The parameter-tuning baseline any claim of the search must beat: every literal site of the
// pipelines the weights leave on (pipeline weight > 0), at fixed scales (floating x0.5 to x2,
// integer +-1; sweepValues), hottest sites first, each alone on the base (with sweep_kinds
// naming operator, delete or condition, also every operator site's other operators, every
// deletable statement and every condition replaced by each other that fits, merged into the same
// order of heat; sweep_singles: only the hottest that many); once
// every single edit is evaluated, the good ones (a cost gain at no accuracy loss) are combined
// greedily: each generation tries the best member so far with each good single edit it lacks, best
// singles first, until none is left to try (then the run ends). From a base (--from), a site the
// base already tuned is swept around the base's value, the single then being the base with that
// value changed. Deterministic: the seed decides nothing.
#include <algorithm>
#include <set>
#include <string>

#include "method.h"

namespace kfgi {

namespace {

class Sweep final : public Method {
 public:
  Selection select(const std::vector<Individual>&, const SearchSettings&) const override {
    return {};  // no parents: the sweep's order is fixed
  }

  std::vector<Patch> first(const SearchSettings& s, Breeding& b) const override {
    return slice(0, s, b);
  }

  std::vector<Patch> next(const std::vector<Individual>&, const SearchSettings& s,
                          Breeding& b) const override {
    return slice(static_cast<std::size_t>(b.generation) + 1, s, b);
  }

 private:
  // Generation g's patches: the singles [g * population, ...), then greedy combinations.
  static std::vector<Patch> slice(std::size_t generation, const SearchSettings& s, Breeding& b) {
    const Patch base = b.randomPatch(0);
    std::vector<Edit::Kind> kinds;
    for (const auto& k : s.sweepKinds) {
      kinds.push_back(k == "operator"    ? Edit::Kind::Operator
                      : k == "delete"    ? Edit::Kind::Delete
                      : k == "condition" ? Edit::Kind::Replace
                                         : Edit::Kind::Literal);
    }
    std::vector<Edit> singles = b.mutator.sweepEdits(base, kinds);
    if (s.sweepSingles > 0 && singles.size() > static_cast<std::size_t>(s.sweepSingles))
      singles.resize(static_cast<std::size_t>(s.sweepSingles));  // the hottest sweep_singles
    const std::size_t n = static_cast<std::size_t>(s.population);
    std::vector<Patch> out;
    for (std::size_t k = generation * n; k < singles.size() && out.size() < n; ++k)
      out.push_back(Mutator::withEdit(base, singles[k]));
    if (out.size() < n) combine(base, s, b, out);
    // Nothing left to try (every single evaluated, every combination of the best member tried):
    // no next generation, and the run ends (generation 0 still evaluates the base alone).
    if (out.empty() && generation > 0) return out;
    while (out.size() < n) out.push_back(out.empty() ? base : out.back());  // cache hits
    return out;
  }

  // The edit that makes p one of the base's singles (the base with it: withEdit), or null.
  static const Edit* singleOf(const Patch& base, const Patch& p) {
    if (p.edits.size() == base.edits.size() + 1 &&
        std::equal(base.edits.begin(), base.edits.end(), p.edits.begin()))
      return &p.edits.back();
    if (p.edits.size() != base.edits.size()) return nullptr;
    const Edit* changed = nullptr;
    for (std::size_t k = 0; k < p.edits.size(); ++k) {
      if (p.edits[k] == base.edits[k]) continue;
      if (changed || p.edits[k].kind != base.edits[k].kind ||
          p.edits[k].target != base.edits[k].target || !isSiteEdit(p.edits[k].kind))
        return nullptr;
      changed = &p.edits[k];
    }
    return changed;
  }

  // The best member so far with each good single edit it lacks (best single first); a single
  // that retunes a site the best member already gives a value replaces that value. A
  // combination evaluated before (it did not become the best) is not tried again.
  static void combine(const Patch& base, const SearchSettings& s, Breeding& b,
                      std::vector<Patch>& out) {
    const std::size_t n = static_cast<std::size_t>(s.population);
    std::vector<std::pair<const Individual*, const Edit*>> good;
    const Individual* best = nullptr;
    for (const Individual& i : b.history) {
      if (!i.valid || i.objectives.accuracy < 0 || i.objectives.cost <= 0) continue;
      if (const Edit* e = singleOf(base, i.patch)) good.emplace_back(&i, e);
      if (!best || i.objectives.cost > best->objectives.cost) best = &i;
    }
    if (!best) return;
    std::stable_sort(good.begin(), good.end(), [](const auto& x, const auto& y) {
      return x.first->objectives.cost > y.first->objectives.cost;
    });
    std::set<std::string> evaluated;  // every patch of the history, in text form
    for (const Individual& h : b.history) evaluated.insert(printPatch(h.patch));
    for (const auto& [g, e] : good) {
      if (out.size() >= n) break;
      const bool retune =
          isSiteEdit(e->kind) && std::any_of(best->patch.edits.begin(), best->patch.edits.end(),
                                             [&](const Edit& f) { return f.target == e->target; });
      if (std::find(best->patch.edits.begin(), best->patch.edits.end(), *e) !=
              best->patch.edits.end() ||
          (!retune && Mutator::sameChange(best->patch, *e)))
        continue;
      Patch tried = Mutator::withEdit(best->patch, *e);
      if (!evaluated.count(printPatch(tried))) out.push_back(std::move(tried));
    }
  }
};

}  // namespace

std::unique_ptr<Method> sweepMethod() { return std::make_unique<Sweep>(); }

}  // namespace kfgi
