// The objectives of a variant and Pareto dominance: NSGA-II's non-dominated sort and crowding
// distance, and the front of a set of points.
#include <algorithm>
#include <cmath>
#include <limits>

#include "kfgi/search.h"

namespace kfgi {

Objectives meanGains(const std::vector<CaseGains>& gains) {
  Objectives o;
  for (const auto& g : gains) {
    o.cost += g.total / static_cast<double>(gains.size());
    o.accuracy += g.accuracy / static_cast<double>(gains.size());
  }
  return o;
}

bool dominates(const Objectives& a, const Objectives& b) {
  return a.cost >= b.cost && a.accuracy >= b.accuracy &&
         (a.cost > b.cost || a.accuracy > b.accuracy);
}

std::vector<std::vector<int>> nondominatedSort(const std::vector<Objectives>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<std::vector<int>> dominatedBy(n);
  std::vector<int> count(n, 0);
  std::vector<std::vector<int>> fronts(1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      if (dominates(p[i], p[j]))
        dominatedBy[i].push_back(j);
      else if (dominates(p[j], p[i]))
        ++count[i];
    }
    if (count[i] == 0) fronts[0].push_back(i);
  }
  for (std::size_t f = 0; f < fronts.size() && !fronts[f].empty(); ++f) {
    std::vector<int> next;
    for (int i : fronts[f]) {
      for (int j : dominatedBy[i]) {
        if (--count[j] == 0) next.push_back(j);
      }
    }
    if (!next.empty()) fronts.push_back(next);
  }
  if (fronts.size() == 1 && fronts[0].empty()) fronts.clear();
  return fronts;
}

std::vector<double> crowdingDistance(const std::vector<int>& front,
                                     const std::vector<Objectives>& p) {
  const std::size_t n = front.size();
  std::vector<double> d(n, 0);
  if (n <= 2) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    return d;
  }
  for (int objective = 0; objective < 2; ++objective) {
    auto value = [&](std::size_t k) {
      return objective == 0 ? p[front[k]].cost : p[front[k]].accuracy;
    };
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
    const double range = value(order.back()) - value(order.front());
    d[order.front()] = d[order.back()] = std::numeric_limits<double>::infinity();
    if (range <= 0) continue;
    for (std::size_t k = 1; k + 1 < n; ++k)
      d[order[k]] += (value(order[k + 1]) - value(order[k - 1])) / range;
  }
  return d;
}

std::vector<int> paretoFront(const std::vector<Objectives>& points) {
  const auto fronts = nondominatedSort(points);
  return fronts.empty() ? std::vector<int>{} : fronts.front();
}

}  // namespace kfgi
