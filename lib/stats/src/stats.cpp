#include "kfgi/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace kfgi {

namespace {

// Average ranks (1-based) of x, and the sizes of the groups of ties.
std::vector<double> ranks(const std::vector<double>& x, std::vector<int>& ties) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  ties.clear();
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double avg = (static_cast<double>(i + 1) + static_cast<double>(j + 1)) / 2;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = avg;
    if (j > i) ties.push_back(static_cast<int>(j - i + 1));
    i = j + 1;
  }
  return r;
}

double tieSum(const std::vector<int>& ties) {
  double s = 0;
  for (int t : ties) s += static_cast<double>(t) * t * t - t;
  return s;
}

double twoSidedNormal(double z) { return std::min(1.0, std::erfc(std::fabs(z) / std::sqrt(2.0))); }

// The z with two-sided normal tail 1 - level (1.96 at 0.95), by bisection.
double normalCritical(double level) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (twoSidedNormal(mid) > 1 - level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double median(std::vector<double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

double quantile(std::vector<double> x, double q) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (at - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

Interval bootstrapMedian(const std::vector<double>& x, double level, int resamples,
                         std::uint64_t seed) {
  if (x.empty())
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 gen(seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> medians(static_cast<std::size_t>(std::max(1, resamples)));
  std::vector<double> sample(x.size());
  for (auto& m : medians) {
    for (auto& v : sample) v = x[pick(gen)];
    m = median(sample);
  }
  std::sort(medians.begin(), medians.end());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(medians.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, medians.size() - 1);
    return medians[i] + (pos - static_cast<double>(i)) * (medians[j] - medians[i]);
  };
  const double tail = (1 - level) / 2;
  return {quantile(tail), quantile(1 - tail)};
}

double wilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double v : differences) {
    if (v != 0 && std::isfinite(v)) d.push_back(v);
  }
  const std::size_t n = d.size();
  if (n == 0) return 1;
  std::vector<double> absd;
  for (double v : d) absd.push_back(std::fabs(v));
  std::vector<int> ties;
  const std::vector<double> r = ranks(absd, ties);
  double wPlus = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (d[i] > 0) wPlus += r[i];
  }
  if (n <= 25) {
    // Exact: every sign pattern equally likely. Ranks are multiples of 1/2: count subsets by
    // twice their rank sum.
    std::vector<long> twice;
    long total = 0;
    for (double v : r) {
      twice.push_back(std::lround(2 * v));
      total += twice.back();
    }
    std::vector<double> ways(static_cast<std::size_t>(total + 1), 0.0);
    ways[0] = 1;
    for (long t : twice) {
      for (long s = total; s >= t; --s)
        ways[static_cast<std::size_t>(s)] += ways[static_cast<std::size_t>(s - t)];
    }
    const long w = std::lround(2 * wPlus);
    double below = 0, above = 0, all = 0;
    for (long s = 0; s <= total; ++s) {
      all += ways[static_cast<std::size_t>(s)];
      if (s <= w) below += ways[static_cast<std::size_t>(s)];
      if (s >= w) above += ways[static_cast<std::size_t>(s)];
    }
    return std::min(1.0, 2 * std::min(below, above) / all);
  }
  const double nn = static_cast<double>(n);
  const double mean = nn * (nn + 1) / 4;
  const double var = nn * (nn + 1) * (2 * nn + 1) / 24 - tieSum(ties) / 48;
  if (var <= 0) return 1;
  const double z = std::max(0.0, std::fabs(wPlus - mean) - 0.5) / std::sqrt(var);
  return twoSidedNormal(z);
}

MannWhitney mannWhitneyU(const std::vector<double>& a, const std::vector<double>& b) {
  MannWhitney out;
  const std::size_t m = a.size(), n = b.size();
  if (m == 0 || n == 0) return out;
  for (double x : a) {
    for (double y : b) out.u += x > y ? 1.0 : x == y ? 0.5 : 0.0;
  }
  out.a12 = out.u / (static_cast<double>(m) * static_cast<double>(n));
  std::vector<double> all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::vector<int> ties;
  ranks(all, ties);
  if (ties.empty() && m <= 20 && n <= 20) {
    // Exact: N(i, j, u) arrangements of i a's and j b's with U = u; the largest value is an a
    // (adding j to U) or a b.
    const std::size_t umax = m * n;
    std::vector<std::vector<std::vector<double>>> N(m + 1, std::vector<std::vector<double>>(n + 1));
    for (std::size_t i = 0; i <= m; ++i) {
      for (std::size_t j = 0; j <= n; ++j) {
        N[i][j].assign(i * j + 1, 0.0);
        if (i == 0 || j == 0) {
          N[i][j][0] = 1;
          continue;
        }
        for (std::size_t u = 0; u <= i * j; ++u) {
          double v = 0;
          if (u >= j && u - j <= (i - 1) * j) v += N[i - 1][j][u - j];
          if (u <= i * (j - 1)) v += N[i][j - 1][u];
          N[i][j][u] = v;
        }
      }
    }
    const auto u = static_cast<std::size_t>(std::lround(out.u));
    double below = 0, above = 0, total = 0;
    for (std::size_t k = 0; k <= umax; ++k) {
      total += N[m][n][k];
      if (k <= u) below += N[m][n][k];
      if (k >= u) above += N[m][n][k];
    }
    out.p = std::min(1.0, 2 * std::min(below, above) / total);
    return out;
  }
  const double mm = static_cast<double>(m), nn = static_cast<double>(n), total = mm + nn;
  const double mean = mm * nn / 2;
  const double var = mm * nn / 12 * ((total + 1) - tieSum(ties) / (total * (total - 1)));
  if (var <= 0) return out;
  out.p = twoSidedNormal(std::max(0.0, std::fabs(out.u - mean) - 0.5) / std::sqrt(var));
  return out;
}

double hypervolume(const std::vector<Objectives>& front, const Objectives& reference) {
  std::vector<Objectives> p;
  for (const auto& o : front) {
    if (o.cost > reference.cost && o.accuracy > reference.accuracy) p.push_back(o);
  }
  std::sort(p.begin(), p.end(), [](const Objectives& x, const Objectives& y) {
    return x.cost != y.cost ? x.cost > y.cost : x.accuracy > y.accuracy;
  });
  double area = 0, top = reference.accuracy;
  for (const auto& o : p) {
    if (o.accuracy > top) {
      area += (o.cost - reference.cost) * (o.accuracy - top);
      top = o.accuracy;
    }
  }
  return area;
}

namespace {
std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = (static_cast<double>(i + j) / 2) + 1;
    i = j + 1;
  }
  return r;
}
}  // namespace

std::vector<double> holmAdjusted(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  double running = 0;  // step-down: never below the adjusted p of a smaller p
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double m = static_cast<double>(order.size() - k);
    running = std::max(running, std::min(1.0, m * p[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

Interval wilsonInterval(int successes, int trials, double level) {
  if (trials <= 0) return {std::nan(""), std::nan("")};
  const double n = trials, p = static_cast<double>(successes) / n, z = normalCritical(level);
  const double shrink = 1 + z * z / n;
  const double centre = (p + z * z / (2 * n)) / shrink;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / shrink;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::nan("");
  const std::vector<double> rx = ranks({x.begin(), x.begin() + static_cast<long>(n)});
  const std::vector<double> ry = ranks({y.begin(), y.begin() + static_cast<long>(n)});
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += rx[i] / static_cast<double>(n);
    my += ry[i] / static_cast<double>(n);
  }
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : std::nan("");
}

}  // namespace kfgi
