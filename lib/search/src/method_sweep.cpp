// The parameter-tuning baseline any claim of the search must beat: every literal site of the
// pipelines the weights leave on (pipeline weight > 0), at fixed scales (floating x0.5 to x2,
// integer +-1; sweepValues), hottest sites first, each alone on the base; once every single edit
// is evaluated, the good ones (a cost gain at no accuracy loss) are combined greedily: each
// generation tries the best member so far with each good single edit it lacks, best singles
// first. Deterministic: the seed decides nothing.
#include <algorithm>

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
    const std::vector<Edit> singles = b.mutator.sweepEdits();
    const Patch base = b.randomPatch(0);
    const std::size_t n = static_cast<std::size_t>(s.population);
    std::vector<Patch> out;
    for (std::size_t k = generation * n; k < singles.size() && out.size() < n; ++k) {
      Patch p = base;
      p.edits.push_back(singles[k]);
      out.push_back(p);
    }
    if (out.size() < n) combine(base, s, b, out);
    while (out.size() < n) out.push_back(out.empty() ? base : out.back());  // cache hits
    return out;
  }

  // The best member so far with each good single edit it lacks (best single first).
  static void combine(const Patch& base, const SearchSettings& s, Breeding& b,
                      std::vector<Patch>& out) {
    const std::size_t n = static_cast<std::size_t>(s.population);
    std::vector<const Individual*> good;
    const Individual* best = nullptr;
    for (const Individual& i : b.history) {
      if (!i.valid || i.objectives.accuracy < 0 || i.objectives.cost <= 0) continue;
      if (i.patch.edits.size() == base.edits.size() + 1) good.push_back(&i);
      if (!best || i.objectives.cost > best->objectives.cost) best = &i;
    }
    if (!best) return;
    std::stable_sort(good.begin(), good.end(), [](const Individual* x, const Individual* y) {
      return x->objectives.cost > y->objectives.cost;
    });
    for (const Individual* g : good) {
      if (out.size() >= n) break;
      const Edit& e = g->patch.edits.back();
      if (Mutator::sameChange(best->patch, e)) continue;
      Patch p = best->patch;
      p.edits.push_back(e);
      out.push_back(p);
    }
  }
};

}  // namespace

std::unique_ptr<Method> sweepMethod() { return std::make_unique<Sweep>(); }

}  // namespace kfgi
