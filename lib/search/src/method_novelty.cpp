// GISMOE with Novelty Search (the seed paper's method): the most novel half of the valid
// individuals are parents; their children replace the valid ones, new random patches the rest.
#include <algorithm>
#include <cmath>

#include "method.h"

namespace kfgi {

namespace {

class Novelty final : public Method {
 public:
  Selection select(const std::vector<Individual>& evaluated,
                   const SearchSettings& s) const override {
    Selection sel;
    std::vector<int> valid;
    for (std::size_t k = 0; k < evaluated.size(); ++k) {
      if (evaluated[k].valid) valid.push_back(static_cast<int>(k));  // every copy on its own
    }
    std::stable_sort(valid.begin(), valid.end(),
                     [&](int a, int b) { return evaluated[a].novelty > evaluated[b].novelty; });
    const std::size_t n =
        std::min(valid.size(), static_cast<std::size_t>(std::ceil(s.parentShare * s.population)));
    sel.parents.assign(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n));
    return sel;
  }

  std::vector<Patch> next(const std::vector<Individual>& evaluated, const SearchSettings& s,
                          Breeding& b) const override {
    const Selection sel = select(evaluated, s);
    const std::vector<const Individual*> parents = individualsAt(sel.parents, evaluated);
    const int invalid = static_cast<int>(std::count_if(
        evaluated.begin(), evaluated.end(), [](const Individual& i) { return !i.valid; }));
    std::vector<Patch> next;
    for (int k = 0; k < s.population - invalid; ++k) {
      next.push_back(b.child(
          parents, [&]() -> const Individual& { return *parents[b.rng.below(parents.size())]; }));
    }
    for (int k = 0; k < invalid; ++k)
      next.push_back(b.randomPatch(1));  // failed ones replaced by new random ones
    return next;
  }
};

}  // namespace

std::unique_ptr<Method> noveltyMethod() { return std::make_unique<Novelty>(); }

}  // namespace kfgi
