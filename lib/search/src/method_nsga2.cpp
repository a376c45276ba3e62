// NSGA-II on the two objectives' gains (the baseline): survivors by non-dominated fronts and
// crowding among the valid (one copy of each variant), then as many offspring by binary
// tournament on rank, then crowding.
#include <algorithm>
#include <set>

#include "method.h"

namespace kfgi {

namespace {

class Nsga2 final : public Method {
 public:
  Selection select(const std::vector<Individual>& evaluated,
                   const SearchSettings& s) const override {
    Selection sel;
    std::vector<int> valid;
    std::set<std::string> seen;
    for (std::size_t k = 0; k < evaluated.size(); ++k) {
      if (evaluated[k].valid && seen.insert(evaluated[k].hash).second)
        valid.push_back(static_cast<int>(k));
    }
    std::vector<Objectives> objs;
    for (int k : valid) objs.push_back(evaluated[k].objectives);
    int r = 0;
    for (const auto& front : nondominatedSort(objs)) {
      const auto cd = crowdingDistance(front, objs);
      std::vector<std::size_t> order(front.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return cd[a] > cd[b]; });
      for (std::size_t k : order) {
        if (static_cast<int>(sel.parents.size()) >= s.population) break;
        sel.parents.push_back(valid[front[k]]);
        sel.rank.push_back(r);
        sel.crowding.push_back(cd[k]);
      }
      ++r;
    }
    return sel;
  }

  std::vector<Patch> next(const std::vector<Individual>& evaluated, const SearchSettings& s,
                          Breeding& b) const override {
    const Selection sel = select(evaluated, s);
    const std::vector<const Individual*> parents = individualsAt(sel.parents, evaluated);
    auto tournament = [&]() -> const Individual& {
      const std::size_t x = b.rng.below(parents.size()), y = b.rng.below(parents.size());
      if (sel.rank[x] != sel.rank[y]) return *parents[sel.rank[x] < sel.rank[y] ? x : y];
      return *parents[sel.crowding[x] >= sel.crowding[y] ? x : y];
    };
    std::vector<Patch> next;
    for (const auto* p : parents) next.push_back(p->patch);
    for (int k = 0; k < s.population; ++k) next.push_back(b.child(parents, tournament));
    for (int k = static_cast<int>(parents.size()); k < s.population; ++k)
      next.push_back(b.randomPatch(1));
    return next;
  }
};

}  // namespace

std::unique_ptr<Method> nsga2Method() { return std::make_unique<Nsga2>(); }

}  // namespace kfgi
