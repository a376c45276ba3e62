#include "method.h"

#include <algorithm>
#include <iterator>

#include "kfgi/error.h"

namespace kfgi {

Patch Breeding::child(const std::vector<const Individual*>& parents,
                      const std::function<const Individual&()>& pick) const {
  if (parents.empty()) return randomPatch(1);
  if (parents.size() >= 2 && rng.unit() < crossoverShare) {
    const Individual& a = pick();
    const Individual& b = pick();
    return mutator.crossover(a.patch, b.patch);
  }
  return mutator.mutate(pick().patch, rng);
}

std::vector<Patch> Method::first(const SearchSettings& s, Breeding& b) const {
  std::vector<Patch> out;
  for (int i = 0; i < s.population; ++i) out.push_back(b.randomPatch(1));
  return out;
}

bool improvesOn(const Objectives& a, const Objectives& b) {
  return a.cost > b.cost && a.accuracy >= b.accuracy;
}

std::vector<const Individual*> individualsAt(const std::vector<int>& indices,
                                             const std::vector<Individual>& evaluated) {
  std::vector<const Individual*> out;
  for (int k : indices) out.push_back(&evaluated[static_cast<std::size_t>(k)]);
  return out;
}

namespace {

struct Known {
  const char* name;
  std::unique_ptr<Method> (*make)();
};
// The methods a run's settings may name (the one place a new method is added).
constexpr Known kMethods[] = {{"novelty", noveltyMethod}, {"objective", nsga2Method},
                              {"random", randomMethod},   {"local", localMethod},
                              {"sweep", sweepMethod},     {"map-elites", mapElitesMethod}};

}  // namespace

bool isMethod(const std::string& name) {
  return std::any_of(std::begin(kMethods), std::end(kMethods),
                     [&](const Known& k) { return name == k.name; });
}

std::string methodNames() {
  std::string out;
  const std::size_t n = std::size(kMethods);
  for (std::size_t i = 0; i < n; ++i)
    out.append(i == 0 ? "" : i + 1 == n ? " or " : ", ").append(kMethods[i].name);
  return out;
}

std::unique_ptr<Method> makeMethod(const std::string& name) {
  for (const Known& k : kMethods) {
    if (name == k.name) return k.make();
  }
  throw Error("unknown search method '" + name + "' (" + methodNames() + ")");
}

}  // namespace kfgi
