#include <gtest/gtest.h>

#include <cmath>

#include "kfgi/stats.h"

using namespace kfgi;

TEST(Stats, MedianAndBootstrapInterval) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
  std::vector<double> x;
  for (int i = 1; i <= 101; ++i) x.push_back(i);
  const Interval ci = bootstrapMedian(x, 0.95, 4000, 7);
  EXPECT_LT(ci.lo, 51);
  EXPECT_GT(ci.hi, 51);
  EXPECT_GT(ci.lo, 35);  // the median of 101 values does not wander far
  EXPECT_LT(ci.hi, 67);
  const Interval again = bootstrapMedian(x, 0.95, 4000, 7);
  EXPECT_EQ(ci.lo, again.lo);
  EXPECT_EQ(ci.hi, again.hi);
  const Interval constant = bootstrapMedian({50, 50, 50, 50});
  EXPECT_DOUBLE_EQ(constant.lo, 50);
  EXPECT_DOUBLE_EQ(constant.hi, 50);
}

TEST(Stats, WilcoxonSignedRankExactByHand) {
  // |d| ranks 1..5, W+ = 11, W- = 4: 7 of the 32 sign patterns have W- <= 4 -> p = 14/32.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({1, 2, 3, -4, 5}), 14.0 / 32);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({1, 2, 3, 4, 5, 6}), 2.0 / 64);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({-0.5, -1.5, -2.5, -3.5, -4.5, -5.5}), 2.0 / 64);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({0, 0, 0}), 1);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({0, 1, 2, 3, 4, 5, 6}), 2.0 / 64);  // zeros dropped
  // Ties: three equal |d| share rank 2; W+ = 4 of 12; 4 of 8 patterns have W+ >= 8 -> p = 1.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({1, 1, -1}), 1);
}

TEST(Stats, WilcoxonNormalApproximationBeyondTwentyFive) {
  std::vector<double> d;
  for (int i = 1; i <= 30; ++i) d.push_back(i);
  // W+ = 465, mean 232.5, variance 2363.75: z = 232 / 48.62 = 4.77, p = 1.8e-6.
  const double p = wilcoxonSignedRank(d);
  EXPECT_GT(p, 1.5e-6);
  EXPECT_LT(p, 2.1e-6);
  // Balanced signs: no evidence at all.
  for (std::size_t i = 0; i < d.size(); i += 2) d[i] = -d[i];
  EXPECT_GT(wilcoxonSignedRank(d), 0.5);
}

TEST(Stats, MannWhitneyUExactByHand) {
  MannWhitney r = mannWhitneyU({1, 2, 3}, {4, 5, 6});
  EXPECT_DOUBLE_EQ(r.u, 0);
  EXPECT_DOUBLE_EQ(r.p, 2.0 / 20);
  r = mannWhitneyU({5, 6, 7, 8}, {1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(r.u, 16);
  EXPECT_DOUBLE_EQ(r.p, 2.0 / 70);
  // U = 3 of 9 (3>2, 5>2, 5>4); 7 of the 20 arrangements have U <= 3.
  r = mannWhitneyU({1, 3, 5}, {2, 4, 6});
  EXPECT_DOUBLE_EQ(r.u, 3);
  EXPECT_DOUBLE_EQ(r.p, 14.0 / 20);
  // Ties count one half and switch to the normal approximation.
  r = mannWhitneyU({1, 1, 2}, {1, 2, 2});
  EXPECT_DOUBLE_EQ(r.u, 3);
  EXPECT_GT(r.p, 0.3);
  EXPECT_LE(r.p, 1);
  // Vargha-Delaney A12: U over the pairs; 1 when every a beats every b, 0.5 for ties only.
  EXPECT_DOUBLE_EQ(r.a12, 3.0 / 9);
  EXPECT_DOUBLE_EQ(mannWhitneyU({5, 6, 7, 8}, {1, 2, 3, 4}).a12, 1.0);
  EXPECT_DOUBLE_EQ(mannWhitneyU({2, 2}, {2, 2, 2}).a12, 0.5);
  EXPECT_DOUBLE_EQ(mannWhitneyU({1, 3, 5}, {2, 4, 6}).a12, 1.0 / 3);
}

// Quartiles as R's type 7: linear between order statistics, the median at 0.5.
TEST(Stats, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> x = {7, 1, 3, 5};  // sorted 1 3 5 7
  EXPECT_DOUBLE_EQ(quantile(x, 0), 1);
  EXPECT_DOUBLE_EQ(quantile(x, 0.25), 2.5);
  EXPECT_DOUBLE_EQ(quantile(x, 0.5), median(x));
  EXPECT_DOUBLE_EQ(quantile(x, 0.75), 5.5);
  EXPECT_DOUBLE_EQ(quantile(x, 1), 7);
  EXPECT_DOUBLE_EQ(quantile({4}, 0.25), 4);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Stats, HypervolumeOfHandMadeFronts) {
  const std::vector<Objectives> front = {{3, 1}, {2, 2}, {1, 3}};
  EXPECT_DOUBLE_EQ(hypervolume(front, {0, 0}), 3 + 2 + 1);
  // A dominated point and points that do not dominate the reference add nothing.
  std::vector<Objectives> more = front;
  more.push_back({1, 1});
  more.push_back({-1, 5});
  more.push_back({4, 0});
  EXPECT_DOUBLE_EQ(hypervolume(more, {0, 0}), 6);
  // A lower reference point: every rectangle grows.
  EXPECT_DOUBLE_EQ(hypervolume(front, {-1, -1}), 4 * 2 + 3 * 1 + 2 * 1);
  EXPECT_DOUBLE_EQ(hypervolume({}, {0, 0}), 0);
}

TEST(Stats, SpearmanRanksWithTiesAndRefusesConstants) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 400}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // Ties take their mean rank: x ranks 1, 2.5, 2.5, 4 against 1, 2, 3, 4.
  EXPECT_NEAR(spearman({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(4.5 * 5), 1e-12);
  EXPECT_TRUE(std::isnan(spearman({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(spearman({1}, {2})));
}

// Wilson's interval by hand (z = 1.959964 at 95 %): 0 of 40 is [0, 8.76 %], 5 of 10 is
// [23.66, 76.34 %], 40 of 40 is [91.24, 100 %]; no trials, no interval.
TEST(Stats, WilsonIntervalOfAProportion) {
  const Interval none = wilsonInterval(0, 40);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.08762, 1e-4);
  const Interval half = wilsonInterval(5, 10);
  EXPECT_NEAR(half.lo, 0.23659, 1e-4);
  EXPECT_NEAR(half.hi, 0.76341, 1e-4);
  const Interval all = wilsonInterval(40, 40);
  EXPECT_NEAR(all.lo, 0.91238, 1e-4);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_GT(wilsonInterval(0, 40, 0.99).hi, none.hi);
  EXPECT_TRUE(std::isnan(wilsonInterval(0, 0).lo));
}

// Holm by hand: p = (0.01, 0.04, 0.03, 0.5) sorted 0.01, 0.03, 0.04, 0.5 -> 4 x 0.01 = 0.04,
// 3 x 0.03 = 0.09, 2 x 0.04 = 0.08 raised to 0.09 (step-down), 1 x 0.5; back in the given order.
TEST(Stats, HolmAdjustmentStepsDown) {
  const std::vector<double> a = holmAdjusted({0.01, 0.04, 0.03, 0.5});
  ASSERT_EQ(a.size(), 4U);
  EXPECT_NEAR(a[0], 0.04, 1e-12);
  EXPECT_NEAR(a[1], 0.09, 1e-12);
  EXPECT_NEAR(a[2], 0.09, 1e-12);
  EXPECT_NEAR(a[3], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(holmAdjusted({0.6, 0.7})[0], 1.0);  // capped at 1
  EXPECT_TRUE(holmAdjusted({}).empty());
}
