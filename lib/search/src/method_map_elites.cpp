// MAP-Elites over the seed's behaviour descriptor (the binned gains): an archive of one elite
// per cell, the valid individual of that cell with the highest cost gain so far; each
// generation's children are made from elites drawn uniformly from the filled cells (crossover
// and mutation as the other methods make them). The run folder's elites.csv lists the map.
#include "method.h"

namespace kfgi {

namespace {

class MapElites final : public Method {
 public:
  Selection select(const std::vector<Individual>&, const SearchSettings&) const override {
    return {};  // the parents are the archive's elites, not this generation's
  }

  std::vector<Patch> next(const std::vector<Individual>& evaluated, const SearchSettings& s,
                          Breeding& b) const override {
    const std::vector<Individual> elites = elitesOf(b.history);
    std::vector<const Individual*> parents;
    for (const auto& e : elites) parents.push_back(&e);
    std::vector<Patch> next;
    for (int k = 0; k < s.population; ++k) {
      next.push_back(b.child(
          parents, [&]() -> const Individual& { return *parents[b.rng.below(parents.size())]; }));
    }
    static_cast<void>(evaluated);
    return next;
  }
};

}  // namespace

std::unique_ptr<Method> mapElitesMethod() { return std::make_unique<MapElites>(); }

}  // namespace kfgi
