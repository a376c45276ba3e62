#include "method.h"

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

std::vector<const Individual*> individualsAt(const std::vector<int>& indices,
                                             const std::vector<Individual>& evaluated) {
  std::vector<const Individual*> out;
  for (int k : indices) out.push_back(&evaluated[static_cast<std::size_t>(k)]);
  return out;
}

std::unique_ptr<Method> makeMethod(const std::string& name) {
  if (name == "novelty") return noveltyMethod();
  if (name == "objective") return nsga2Method();
  if (name == "random") return randomMethod();
  throw Error("unknown search method '" + name + "' (novelty, objective or random)");
}

}  // namespace kfgi
