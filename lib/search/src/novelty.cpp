// The behaviour of a variant for Novelty Search: its binned gains, and its novelty against the
// archive of those seen.
#include <algorithm>
#include <cmath>
#include <limits>

#include "kfgi/search.h"

namespace kfgi {

int gainBin(double gain, const DescriptorSettings& s) {
  const double b = std::ceil((gain - s.lower) / s.increment);
  if (!(b > 0)) return 0;  // also NaN
  return b > s.bins ? s.bins : static_cast<int>(b);
}

BehaviourDescriptor describe(const std::vector<CaseGains>& trainGains,
                             const std::vector<std::string>& pipelines,
                             const DescriptorSettings& s) {
  BehaviourDescriptor d;
  for (const CaseGains& g : trainGains) {
    d.push_back(gainBin(g.accuracy, s));
    for (const auto& p : pipelines) {
      const auto it = g.pipelines.find(p);
      d.push_back(gainBin(it == g.pipelines.end() ? 0.0 : it->second, s));
    }
  }
  return d;
}

int manhattan(const BehaviourDescriptor& a, const BehaviourDescriptor& b) {
  int d = 0;
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    d += std::abs((i < a.size() ? a[i] : 0) - (i < b.size() ? b[i] : 0));
  }
  return d;
}

double Archive::novelty(const BehaviourDescriptor& d, int k) const {
  if (items_.empty()) return 0;
  std::vector<int> dist;
  dist.reserve(items_.size());
  for (const auto& x : items_) dist.push_back(manhattan(d, x));
  std::size_t n = dist.size();
  if (k > 0 && static_cast<std::size_t>(k) < n) {
    std::nth_element(dist.begin(), dist.begin() + k, dist.end());
    n = static_cast<std::size_t>(k);
  }
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += dist[i];
  return sum / static_cast<double>(n);
}

}  // namespace kfgi
