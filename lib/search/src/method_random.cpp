// Random search: each generation is new random patches, one edit longer than the last.
#include "method.h"

namespace kfgi {

namespace {

class RandomSearch final : public Method {
 public:
  Selection select(const std::vector<Individual>&, const SearchSettings&) const override {
    return {};  // no parents: nothing carries over
  }
  std::vector<Patch> next(const std::vector<Individual>&, const SearchSettings& s,
                          Breeding& b) const override {
    std::vector<Patch> next;
    for (int i = 0; i < s.population; ++i) next.push_back(b.randomPatch(b.generation + 2));
    return next;
  }
};

}  // namespace

std::unique_ptr<Method> randomMethod() { return std::make_unique<RandomSearch>(); }

}  // namespace kfgi
