// lib/search: the search config and settings, descriptors, novelty, NSGA-II, selection, the
// stored individuals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "kfgi/config.h"
#include "kfgi/error.h"
#include "kfgi/search.h"

using namespace kfgi;

// Both configs read their values with the same readers: a wrong value is refused naming the
// file and the key, in the same words.
TEST(SearchConfig, WrongValuesAreNamedAsInTheTargetConfig) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("kfgi-search-" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  const auto refused = [&](const std::string& yaml, const std::string& says) {
    std::ofstream(path) << yaml;
    try {
      kfgi::loadSearchConfig(path);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const kfgi::Error& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": " + says), std::string::npos) << e.what();
    }
  };
  refused("target: t.yaml\npopulation: many\n", "'population' must be a whole number");
  refused("target: t.yaml\nlocal_accept: greedy\n",
          "'local_accept' is 'greedy'; it must be first or best");
  refused("target: t.yaml\nlocal_accuracy: mean\n",
          "'local_accuracy' is 'mean'; it must be incumbent or each_case");
  refused("target: t.yaml\nsweep_kinds: [literal, insert]\n",
          "'sweep_kinds' holds 'insert'; each must be literal, operator, delete or condition");
  refused("target: t.yaml\nsweep_kinds: [delete, delete]\n", "'sweep_kinds' names 'delete' twice");
  refused("target: t.yaml\nsweep_kinds: []\n", "'sweep_kinds' is empty");
  refused("target: t.yaml\nsweep_singles: -4\n",
          "'sweep_singles' is -4; it must be 0 (all) or more");
  refused("target: t.yaml\npopulation: 4294967298\n", "'population' is 4294967298, out of range");
  refused("target: t.yaml\nparents: half\n", "'parents' must be a number");
  refused("target: [t.yaml]\n", "'target' must be a string");
  refused("target: t.yaml\ntrain_cases: small\n", "'train_cases' must be a list of strings");
  refused("target: t.yaml\nweights: {pipelines: {tracking: fast}}\n",
          "'weights.pipelines.tracking' must be a number");
  refused("target: t.yaml\nseed: -1\n", "'seed' must be a whole number of 0 or more");
  refused("target: t.yaml\npopulation: [\n", "not valid YAML");
  std::ofstream(path) << "target: t.yaml\nsweep_kinds: [literal, operator, delete, condition]\n";
  EXPECT_EQ(kfgi::loadSearchConfig(path).settings.sweepKinds,
            (std::vector<std::string>{"literal", "operator", "delete", "condition"}));
  std::filesystem::remove(path);
  try {
    kfgi::loadSearchConfig(path);
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const kfgi::Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open search config");
  }
}

// A run names its method by word; one the engine does not have is refused, listing those it has.
TEST(SearchSettings, AnUnknownMethodIsRefusedListingTheKnownOnes) {
  kfgi::SearchSettings s;
  const kfgi::TargetConfig target;
  for (const char* known : {"novelty", "objective", "random", "local", "sweep", "map-elites"}) {
    s.method = known;
    try {
      kfgi::checkSettings(s, target, "search.yaml");
    } catch (const kfgi::Error& e) {
      EXPECT_EQ(std::string(e.what()).find("unknown search method"), std::string::npos) << e.what();
    }
  }
  s.method = "annealing";
  try {
    kfgi::checkSettings(s, target, "search.yaml");
    ADD_FAILURE() << "an unknown method was accepted";
  } catch (const kfgi::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "search.yaml: unknown search method 'annealing' (novelty, objective, random, "
              "local, sweep or map-elites)");
  }
}

// A generation's individuals as stored: the objectives' gains under neutral keys since schema 9,
// and those of older databases ("ext", "ate") still read.
TEST(StoredIndividuals, ReadNeutralAndOlderKeys) {
  const std::string common =
      R"("patch": "", "hash": "h", "outcome": "ok", "valid": true, "gains": [],
                                 "descriptor": [], "novelty": 0.5)";
  const auto now =
      individualsFromJson("[{" + common + R"(, "cost_gain": 1.5, "accuracy_gain": -2)" + "}]");
  const auto old = individualsFromJson("[{" + common + R"(, "ext": 3, "ate": 4)" + "}]");
  ASSERT_EQ(now.size(), 1u);
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(now[0].objectives.cost, 1.5);
  EXPECT_EQ(now[0].objectives.accuracy, -2);
  EXPECT_EQ(old[0].objectives.cost, 3);
  EXPECT_EQ(old[0].objectives.accuracy, 4);
}

TEST(Descriptor, BinEdgesAndBeyondBothEnds) {
  const DescriptorSettings s;  // lower -45, increment 10, N 18
  EXPECT_EQ(gainBin(-45.0, s), 0);
  EXPECT_EQ(gainBin(-44.999, s), 1);
  EXPECT_EQ(gainBin(-35.0, s), 1);
  EXPECT_EQ(gainBin(-34.999, s), 2);
  EXPECT_EQ(gainBin(0.0, s), 5);  // ceil(4.5)
  EXPECT_EQ(gainBin(5.0, s), 5);  // ceil(5.0)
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
  s.weights.literal = 2.5;
  s.weights.op = 0.5;
  s.weights.hot = 0.25;
  s.trainCases = {"a", "b"};
  s.racePairs = 3;
  const SearchSettings t = settingsFromJson(settingsToJson(s));
  EXPECT_EQ(t.racePairs, 3);
  // A run stored before the race has no race_pairs: it did not race.
  auto old = nlohmann::json::parse(settingsToJson(s));
  old.erase("race_pairs");
  EXPECT_EQ(settingsFromJson(old.dump()).racePairs, 0);
  // Every setting the search draws with survives (a run reads them back from its folder).
  EXPECT_EQ(t.weights.literal, 2.5);
  EXPECT_EQ(t.weights.op, 0.5);
  EXPECT_EQ(t.weights.hot, 0.25);
  EXPECT_EQ(t.weights.remove, s.weights.remove);
  EXPECT_EQ(t.method, "objective");
  EXPECT_EQ(t.population, 7);
  EXPECT_EQ(t.seed, 99u);
  EXPECT_EQ(t.weights.pipeline.at("tracking"), 2);
  EXPECT_EQ(t.trainCases, s.trainCases);
}

namespace {
Individual individual(const std::string& hash, bool valid, double novelty, double cost,
                      double accuracy) {
  Individual i;
  i.hash = hash;
  i.valid = valid;
  i.outcome = valid ? Outcome::Ok : Outcome::BuildFailed;
  i.novelty = novelty;
  i.objectives = {cost, accuracy};
  return i;
}

}  // namespace

TEST(Selection, NeverPicksAnInvalidIndividual) {
  // The invalid ones carry the highest novelty and dominating objectives: a selection that looked
  // at them at all would pick them first.
  std::vector<Individual> pop = {
      individual("a", false, 99, 90, 90), individual("b", true, 3, 1, 1),
      individual("c", true, 5, 2, -1),    individual("d", false, 98, 80, 80),
      individual("e", true, 1, -1, 2),    individual("f", true, 4, 0, 0)};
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

// Local search's acceptance: slot 0 is the incumbent; first improvement takes the first
// neighbour with a higher cost gain at an accuracy no lower, `best` the highest such gain, and a
// minimum gain refuses the neighbours that gain less than it over the incumbent.
TEST(Selection, LocalSearchAcceptsFirstBestOrAMinimumGain) {
  const std::vector<Individual> pop = {
      individual("inc", true, 0, 10, 5),     individual("worse", true, 0, 9, 9),
      individual("drift", true, 0, 10.1, 5), individual("lostAcc", true, 0, 30, 4),
      individual("big", true, 0, 14, 5),     individual("invalid", false, 0, 50, 50),
      individual("bigger", true, 0, 16, 6)};
  SearchSettings s;
  s.method = "local";
  s.population = 7;
  const auto pick = [&] {
    return pop[static_cast<std::size_t>(selectParents(pop, s).parents.at(0))].hash;
  };
  EXPECT_EQ(pick(), "drift");
  s.localBest = true;
  EXPECT_EQ(pick(), "bigger");
  s.localBest = false;
  s.localMinGain = 2;
  EXPECT_EQ(pick(), "big");
  s.localMinGain = 10;  // none gains 10 points: the incumbent stays
  EXPECT_EQ(pick(), "inc");
}

// local_accuracy: each_case: a neighbour whose mean accuracy is better but that loses accuracy on
// one training case against the base is refused; one that spends accuracy the incumbent bought,
// staying no worse than the base on every case, is taken.
TEST(Selection, LocalSearchEachCaseAccuracyBound) {
  const auto withCases = [](Individual i, double a, double b) {
    i.gains = {CaseGains{"one", a, {}, 0}, CaseGains{"two", b, {}, 0}};
    return i;
  };
  const std::vector<Individual> pop = {withCases(individual("inc", true, 0, 10, 5), 6, 4),
                                       withCases(individual("overfit", true, 0, 20, 9), 23, -4),
                                       withCases(individual("spends", true, 0, 15, 1), 1, 1)};
  SearchSettings s;
  s.method = "local";
  s.population = 3;
  s.localBest = true;
  const auto pick = [&] {
    return pop[static_cast<std::size_t>(selectParents(pop, s).parents.at(0))].hash;
  };
  EXPECT_EQ(pick(), "overfit");  // the mean: 9 >= 5 at the higher cost gain
  s.localEachCase = true;
  EXPECT_EQ(pick(), "spends");
}

TEST(Selection, NsgaKeepsOneCopyOfEachVariant) {
  std::vector<Individual> pop = {individual("a", true, 0, 5, 5), individual("a", true, 0, 5, 5),
                                 individual("b", true, 0, 1, 1)};
  SearchSettings s;
  s.population = 3;
  s.method = "objective";
  EXPECT_EQ(selectParents(pop, s).parents, (std::vector<int>{0, 2}));
}
