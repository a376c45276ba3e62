// First-improvement local search over single edits (MAGPIE's default; in Blot and Petke's study
// of 18 methods the strongest on runtime): the incumbent starts as the base (the unmodified
// program, or --from's patch); each generation evaluates population - 1 neighbours of it (one
// edit added or, a third of the time when it has edits of its own, one removed), and the first
// neighbour in order that improves on it (a lower cost, an accuracy no worse) becomes the
// incumbent. With `local_accept: best` the neighbour with the highest cost gain among those that
// improve becomes it instead (the batch is evaluated whole either way, so best improvement costs
// no more evaluations), and `local_min_gain` asks an improvement to gain at least that many
// percentage points of cost over the incumbent, so edits that change next to nothing (drift) are
// not taken; `local_accuracy: each_case` asks every training case's accuracy to stay no worse
// than the base's instead of the mean's to stay no worse than the incumbent's. The incumbent
// rides along as the first member of the next population, where it is a cache hit: that is how
// the method keeps its state across generations and resumes.
#include "method.h"

namespace kfgi {

namespace {

// Whether `i` improves on the incumbent's objectives `current` (its cost already raised by the
// minimum gain): a higher cost gain and, by `local_accuracy`, a mean accuracy gain no lower than
// the incumbent's, or each training case's accuracy gain no lower than the base's (0).
bool improves(const Individual& i, const Objectives& current, const SearchSettings& s) {
  if (!s.localEachCase) return improvesOn(i.objectives, current);
  if (!(i.objectives.cost > current.cost)) return false;
  for (const CaseGains& g : i.gains)
    if (g.accuracy < 0) return false;
  return true;
}

// The slot of the accepted individual: the first (or with `best`, the highest-gaining) that
// improves on the incumbent (slot 0 when hasIncumbent, else the base with gains 0) by at least
// the minimum gain, the incumbent itself when none does, -1 (the base) when there is neither.
int accepted(const std::vector<Individual>& evaluated, bool hasIncumbent, const SearchSettings& s) {
  Objectives current = hasIncumbent ? evaluated[0].objectives : Objectives{};
  current.cost += s.localMinGain;
  int chosen = -1;
  for (std::size_t k = hasIncumbent ? 1 : 0; k < evaluated.size(); ++k) {
    const Individual& i = evaluated[k];
    if (!i.valid || !improves(i, current, s)) continue;
    if (!s.localBest) return static_cast<int>(k);
    if (chosen < 0 ||
        i.objectives.cost > evaluated[static_cast<std::size_t>(chosen)].objectives.cost)
      chosen = static_cast<int>(k);
  }
  if (chosen >= 0) return chosen;
  return hasIncumbent ? 0 : -1;
}

class LocalSearch final : public Method {
 public:
  // (As after the first generation: evaluated[0] is the incumbent when it is valid.)
  Selection select(const std::vector<Individual>& evaluated,
                   const SearchSettings& s) const override {
    Selection sel;
    const int k = accepted(evaluated, !evaluated.empty() && evaluated[0].valid, s);
    if (k >= 0) sel.parents.push_back(k);
    return sel;
  }

  std::vector<Patch> next(const std::vector<Individual>& evaluated, const SearchSettings& s,
                          Breeding& b) const override {
    // From the second generation on, next() put the incumbent first.
    const bool hasIncumbent = b.generation > 0 && !evaluated.empty() && evaluated[0].valid;
    const int k = accepted(evaluated, hasIncumbent, s);
    const Patch incumbent = k < 0 ? b.randomPatch(0) : evaluated[static_cast<std::size_t>(k)].patch;
    std::vector<Patch> next{incumbent};
    while (static_cast<int>(next.size()) < s.population) next.push_back(neighbour(incumbent, b));
    return next;
  }

  std::vector<Patch> first(const SearchSettings& s, Breeding& b) const override {
    const Patch base = b.randomPatch(0);
    std::vector<Patch> out;
    for (int i = 0; i < s.population; ++i) out.push_back(b.mutator.mutate(base, b.rng));
    return out;
  }

 private:
  static Patch neighbour(const Patch& incumbent, Breeding& b) {
    Patch shrunk = b.mutator.withoutOne(incumbent, b.rng);
    if (shrunk.edits.size() < incumbent.edits.size() && b.rng.below(3) == 0) return shrunk;
    return b.mutator.mutate(incumbent, b.rng);
  }
};

}  // namespace

std::unique_ptr<Method> localMethod() { return std::make_unique<LocalSearch>(); }

}  // namespace kfgi
