#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "kfgi/error.h"
#include "kfgi/search.h"

using namespace kfgi;

// Metrics read back from a target or the database: a count that is no whole number, or JSON of
// the wrong shape, is an Error (a count of 1e29 used to be converted to long: undefined).
TEST(MetricsJson, RefusesCountsThatAreNoWholeNumbersAndWrongShapes) {
  EXPECT_EQ(metricsFromJson(R"({"frames": 60, "tracked": 58, "accuracy": 0.01, "pipelines": {"a": 1.5}})").tracked, 58);
  for (const char* bad : {R"({"frames": 1e29})", R"({"frames": -1})", R"({"tracked": 2.5})", R"({"frames": "60"})",
                          R"([1, 2])", R"({"pipelines": {"a": "x"}})", "{", ""}) {
    EXPECT_THROW(metricsFromJson(bad), Error) << bad;
  }
  EXPECT_THROW(evaluationFromJson(R"({"cases": [{"metrics": {"frames": 1e29}}]})"), Error);
  EXPECT_THROW(evaluationFromJson("[]"), Error);
}

TEST(Descriptor, BinEdgesAndBeyondBothEnds) {
  const DescriptorSettings s;  // lower -45, increment 10, N 18
  EXPECT_EQ(gainBin(-45.0, s), 0);
  EXPECT_EQ(gainBin(-44.999, s), 1);
  EXPECT_EQ(gainBin(-35.0, s), 1);
  EXPECT_EQ(gainBin(-34.999, s), 2);
  EXPECT_EQ(gainBin(0.0, s), 5);   // ceil(4.5)
  EXPECT_EQ(gainBin(5.0, s), 5);   // ceil(5.0)
  EXPECT_EQ(gainBin(5.001, s), 6);
  EXPECT_EQ(gainBin(135.0, s), 18);
  EXPECT_EQ(gainBin(135.001, s), 18);  // clamped at N
  EXPECT_EQ(gainBin(1e9, s), 18);
  EXPECT_EQ(gainBin(-1e9, s), 0);
  EXPECT_EQ(gainBin(std::numeric_limits<double>::quiet_NaN(), s), 0);
}

TEST(Descriptor, LayoutIsAccuracyThenPipelinesPerCase) {
  CaseGains a{"kt1", 10, {{"tracking", -50}, {"raycasting", 20}}, 0};
  CaseGains b{"kt3", -45, {{"tracking", 0}, {"raycasting", 200}}, 0};
  const auto d = describe({a, b}, {"raycasting", "tracking"}, DescriptorSettings{});
  EXPECT_EQ(d, (BehaviourDescriptor{6, 7, 0, 0, 18, 5}));
}

TEST(Novelty, AgainstAHandComputedArchive) {
  Archive archive;
  archive.add({0, 0});
  archive.add({2, 2});
  archive.add({5, 1});
  // Distances of (1, 1): 2, 2, 4 -> mean 8/3; the 2 nearest: 2.
  EXPECT_DOUBLE_EQ(archive.novelty({1, 1}), 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(archive.novelty({1, 1}, 2), 2.0);
  EXPECT_EQ(manhattan({1, 2, 3}, {3, 2, 1}), 4);
  EXPECT_DOUBLE_EQ(Archive().novelty({1}), 0.0);
}

TEST(Nsga2, FrontsAndCrowdingOnATextbookExample) {
  // Maximising both: (0,6) (1,5) (2,4) (3,3) are non-dominated; (2,2) next; (1,1) last.
  const std::vector<Objectives> p = {{1, 5}, {2, 2}, {3, 3}, {1, 1}, {0, 6}, {2, 4}};
  const auto fronts = nondominatedSort(p);
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(std::set<int>(fronts[0].begin(), fronts[0].end()), (std::set<int>{0, 2, 4, 5}));
  EXPECT_EQ(fronts[1], std::vector<int>{1});
  EXPECT_EQ(fronts[2], std::vector<int>{3});
  const std::vector<int> f = {4, 0, 5, 2};  // (0,6) (1,5) (2,4) (3,3)
  const auto cd = crowdingDistance(f, p);
  EXPECT_TRUE(std::isinf(cd[0]));
  EXPECT_TRUE(std::isinf(cd[3]));
  EXPECT_DOUBLE_EQ(cd[1], 2.0 / 3.0 + 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(cd[2], 2.0 / 3.0 + 2.0 / 3.0);
  EXPECT_TRUE(dominates({1, 1}, {1, 0}));
  EXPECT_FALSE(dominates({1, 1}, {1, 1}));
  EXPECT_EQ(paretoFront({{1, 1}, {1, 1}}).size(), 2u);  // ties stay
}

TEST(Settings, RoundTripThroughJson) {
  SearchSettings s;
  s.method = "objective";
  s.population = 7;
  s.seed = 99;
  s.weights.pipeline["tracking"] = 2;
  s.trainCases = {"a", "b"};
  const SearchSettings t = settingsFromJson(settingsToJson(s));
  EXPECT_EQ(t.method, "objective");
  EXPECT_EQ(t.population, 7);
  EXPECT_EQ(t.seed, 99u);
  EXPECT_EQ(t.weights.pipeline.at("tracking"), 2);
  EXPECT_EQ(t.trainCases, s.trainCases);
}

namespace {
Individual individual(const std::string& hash, bool valid, double novelty, double ext, double ate) {
  Individual i;
  i.hash = hash;
  i.valid = valid;
  i.outcome = valid ? "ok" : "build_failed";
  i.novelty = novelty;
  i.objectives = {ext, ate};
  return i;
}
}  // namespace

TEST(Selection, NeverPicksAnInvalidIndividual) {
  // The invalid ones carry the highest novelty and dominating objectives: a selection that looked
  // at them at all would pick them first.
  std::vector<Individual> pop = {individual("a", false, 99, 90, 90), individual("b", true, 3, 1, 1),
                                 individual("c", true, 5, 2, -1), individual("d", false, 98, 80, 80),
                                 individual("e", true, 1, -1, 2), individual("f", true, 4, 0, 0)};
  SearchSettings s;
  s.population = 6;
  s.method = "novelty";
  const Selection n = selectParents(pop, s);
  EXPECT_EQ(n.parents, (std::vector<int>{2, 5, 1}));  // best half of 6 by novelty, valid only
  s.method = "objective";
  const Selection o = selectParents(pop, s);
  ASSERT_EQ(o.parents.size(), 4u);
  for (int k : o.parents) EXPECT_TRUE(pop[k].valid) << pop[k].hash;
  EXPECT_EQ(o.rank, (std::vector<int>{0, 0, 0, 1}));  // c, b, e on the first front, f behind b
  // With every individual invalid there are no parents (the next population is all random).
  for (auto& i : pop) i.valid = false;
  for (const char* m : {"novelty", "objective"}) {
    s.method = m;
    EXPECT_TRUE(selectParents(pop, s).parents.empty()) << m;
  }
}

TEST(Selection, NsgaKeepsOneCopyOfEachVariant) {
  std::vector<Individual> pop = {individual("a", true, 0, 5, 5), individual("a", true, 0, 5, 5),
                                 individual("b", true, 0, 1, 1)};
  SearchSettings s;
  s.population = 3;
  s.method = "objective";
  EXPECT_EQ(selectParents(pop, s).parents, (std::vector<int>{0, 2}));
}
