// A search method: which individuals of an evaluated generation become parents, and how the next
// population is made from them. One file each (method_novelty.cpp, method_nsga2.cpp,
// method_random.cpp); another method (MAP-Elites over the same descriptor, say) is one more file
// and a line in makeMethod.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kfgi/search.h"

namespace kfgi {

// What every method makes children with; its draws come from the search's one generator, in
// the order the methods make them (a seeded search is reproducible, and resumable mid-run).
struct Breeding {
  Rng& rng;
  const Mutator& mutator;
  double crossoverShare;
  std::function<Patch(int)> randomPatch;  // a random patch of that many edits
  int generation;                         // the generation just evaluated (0 first)
  // Every valid individual of the run so far, this generation's included (the methods that
  // keep an archive of their own, as MAP-Elites and the sweep do, rebuild it from this).
  const std::vector<Individual>& history;
  // A child of parents chosen by pick: with probability crossoverShare (and two parents or
  // more) the crossover of two, else a mutation of one; a random edit when there are none.
  Patch child(const std::vector<const Individual*>& parents,
              const std::function<const Individual&()>& pick) const;
};

class Method {
 public:
  virtual ~Method() = default;
  // The parents (indices into evaluated), valid individuals only.
  virtual Selection select(const std::vector<Individual>& evaluated,
                           const SearchSettings& s) const = 0;
  // The next population, settings.population patches and more.
  virtual std::vector<Patch> next(const std::vector<Individual>& evaluated, const SearchSettings& s,
                                  Breeding& b) const = 0;
  // The first population (b.generation is -1): settings.population random single edits (on the
  // base), unless the method starts otherwise.
  virtual std::vector<Patch> first(const SearchSettings& s, Breeding& b) const;
};

// Whether `a` improves on `b` as local search and the sweep accept it: a higher cost gain at an
// accuracy gain no lower.
bool improvesOn(const Objectives& a, const Objectives& b);

// The individuals at these indices of evaluated (a selection's parents).
std::vector<const Individual*> individualsAt(const std::vector<int>& indices,
                                             const std::vector<Individual>& evaluated);

std::unique_ptr<Method> noveltyMethod();
std::unique_ptr<Method> nsga2Method();
std::unique_ptr<Method> randomMethod();
std::unique_ptr<Method> localMethod();
std::unique_ptr<Method> sweepMethod();
std::unique_ptr<Method> mapElitesMethod();
// The method a run's settings name; throws Error for an unknown one.
std::unique_ptr<Method> makeMethod(const std::string& name);
// Whether a method has that name; the names for a message ("novelty, objective or random").
bool isMethod(const std::string& name);
std::string methodNames();

}  // namespace kfgi
