// Statistics for results a reviewer can trust: medians with bootstrap intervals, Wilcoxon's
// signed-rank test for paired A/B runs, the Mann-Whitney U test between methods, and the
// hypervolume of a two-objective front.
#pragma once

#include <cstdint>
#include <vector>

#include "kfgi/objectives.h"

namespace kfgi {

double median(std::vector<double> x);  // NaN when empty
// The q-quantile (0 <= q <= 1) with linear interpolation between order statistics (R's type 7,
// so quantile(x, 0.5) is the median); NaN when empty.
double quantile(std::vector<double> x, double q);

struct Interval {
  double lo = 0, hi = 0;
};
// Percentile bootstrap interval of the median (`level` e.g. 0.95), `resamples` draws, seeded.
Interval bootstrapMedian(const std::vector<double>& x, double level = 0.95, int resamples = 10000,
                         std::uint64_t seed = 1);

// Wilson's score interval of a proportion, `successes` of `trials` (0 <= successes <= trials), at
// `level`, as fractions within [0, 1]; both bounds NaN when trials is 0. (A false discovery rate
// of 0 of 40 controls is at most 8.8 % at 95 %, not 0.)
Interval wilsonInterval(int successes, int trials, double level = 0.95);

// Two-sided p-value of Wilcoxon's signed-rank test that the paired differences are centred on
// zero. Zero differences are dropped (Wilcoxon's method); exact null distribution for up to
// 25 non-zero differences, the normal approximation with tie and continuity correction beyond.
// 1 when every difference is zero.
double wilcoxonSignedRank(const std::vector<double>& differences);

// Holm's step-down adjustment of p-values tested together: rejecting those adjusted below alpha
// keeps the chance of any false rejection among them at most alpha. In the order given; each at
// most 1, and never below its own p.
std::vector<double> holmAdjusted(const std::vector<double>& p);

struct MannWhitney {
  double u = 0;  // U of the first sample: the pairs (a, b) with a > b, ties counting one half
  double p = 1;  // two-sided
  // Vargha and Delaney's A12 effect size: the probability that a value of the first sample is
  // larger than one of the second, ties counting one half (U / (m n)); 0.5 is no effect.
  double a12 = 0.5;
};
// Exact null distribution when there are no ties and both samples have at most 20 values; the
// normal approximation with tie and continuity correction otherwise.
MannWhitney mannWhitneyU(const std::vector<double>& a, const std::vector<double>& b);

// Spearman's rank correlation of paired values (ties get their mean rank); NaN with fewer than
// two pairs or when either side is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);
// The area dominated by `front` (both objectives maximised) and bounded below by `reference`;
// points that do not dominate the reference add nothing.
double hypervolume(const std::vector<Objectives>& front, const Objectives& reference);

}  // namespace kfgi
