// lib/confirm: the gains and intervals an A/B confirmation reports, from paired runs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kfgi/confirm.h"
#include "kfgi/error.h"

using namespace kfgi;

namespace {

// One run's metrics: pipelines p, q and r, and an accuracy (lower is better).
CaseMetrics run(double p, double q, double r, double accuracy) {
  CaseMetrics m;
  m.pipelines = {{"p", p}, {"q", q}, {"r", r}};
  m.accuracy = accuracy;
  return m;
}

// Case a: the variant's p is 20 % cheaper, q and r unchanged, the accuracy 10 % better, each
// pair jittered by a little load (the same for both runs of a pair, as interleaving intends).
PairedRuns caseA() {
  PairedRuns pr{std::string("a"), {}, {}};
  for (int i = 0; i < 9; ++i) {
    const double load = 1 + 0.01 * (i % 3);
    pr.reference.push_back(run(10 * load, 10 * load, 5 * load, 1.0));
    pr.variant.push_back(run(8 * load, 10 * load, 5 * load, 0.9));
  }
  return pr;
}

}  // namespace

// Each pipeline's, the computation's (the named pipelines' sum) and the total's median gain are
// the per-pair gains' median, inside their interval; the mean over the cases is reported too.
TEST(Confirmation, GainsPerPipelineComputationAndTotal) {
  const Confirmation c = estimateGains("h", {caseA()}, 0.95, 1, {"p", "q"});
  EXPECT_EQ(c.pairs, 9);
  EXPECT_NEAR(c.find("a", "p").median, 20, 1e-9);
  EXPECT_NEAR(c.find("a", "q").median, 0, 1e-9);
  EXPECT_NEAR(c.find("a", "computation").median, 10, 1e-9);  // (20 - 18) / 20
  EXPECT_NEAR(c.find("a", "total").median, 8, 1e-9);         // (25 - 23) / 25
  EXPECT_NEAR(c.find("a", "accuracy").median, 10, 1e-9);
  const GainEstimate& comp = c.find("mean", "computation");
  EXPECT_LE(comp.interval.lo, comp.median);
  EXPECT_GE(comp.interval.hi, comp.median);
  EXPECT_GT(comp.interval.lo, 0);  // faster in every pair: the interval excludes 0
  EXPECT_LT(c.find("a", "p").p, 0.05);
  EXPECT_THROW(c.find("b", "p"), Error);
}

// Without a computation list there is no computation measure; an accuracy where higher is
// better turns the sign of its gain; the same seed gives the same intervals.
TEST(Confirmation, NoComputationHigherAccuracyAndDeterminism) {
  const Confirmation c = estimateGains("h", {caseA()}, 0.95, 7);
  EXPECT_THROW(c.find("a", "computation"), Error);
  EXPECT_THROW(c.find("mean", "computation"), Error);
  const Confirmation higher = estimateGains("h", {caseA()}, 0.95, 7, {}, true);
  EXPECT_NEAR(higher.find("a", "accuracy").median, -10, 1e-9);
  const Confirmation again = estimateGains("h", {caseA()}, 0.95, 7);
  EXPECT_EQ(again.find("mean", "total").interval.lo, c.find("mean", "total").interval.lo);
  EXPECT_EQ(again.find("mean", "total").interval.hi, c.find("mean", "total").interval.hi);
  EXPECT_EQ(estimateGains("h", {}, 0.95, 1).estimates.size(), 0u);
}

// What confirm claims: a time gain is faster only when its whole interval clears the smallest
// gain claimed, slower only when it lies below its negative (an interval above 0 but within the
// floor is what identical programs reach on a drifting machine: no difference).
TEST(Confirmation, TheVerdictNeedsTheIntervalBeyondTheSmallestGainClaimed) {
  GainEstimate e;
  e.interval = {0.32, 1.29};  // an empty patch's interval on kfusion
  EXPECT_EQ(timeVerdict(e), Verdict::NoDifference);
  EXPECT_EQ(timeVerdict(e, 0.0), Verdict::Faster);
  e.interval = {0.51, 3.0};
  EXPECT_EQ(timeVerdict(e, 0.5), Verdict::Faster);
  EXPECT_EQ(timeVerdict(e, 0.51), Verdict::NoDifference);  // on the floor is not above it
  e.interval = {-9.4, -0.6};
  EXPECT_EQ(timeVerdict(e, 0.5), Verdict::Slower);
  EXPECT_EQ(timeVerdict(e, 1.0), Verdict::NoDifference);
  e.interval = {-0.4, 0.4};
  EXPECT_EQ(timeVerdict(e, 0.0), Verdict::NoDifference);
  EXPECT_STREQ(toString(Verdict::Faster), "faster");
  EXPECT_STREQ(toString(Verdict::NoDifference), "no difference");
  EXPECT_STREQ(toString(Verdict::Slower), "slower");
}
