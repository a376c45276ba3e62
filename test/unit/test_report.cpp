#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kfgi/compare.h"
#include "kfgi/report.h"
#include "kfgi/text_file.h"

using namespace kfgi;
namespace fs = std::filesystem;

namespace {
ComparedRun handMade(int id, const std::string& method, const std::vector<Objectives>& front) {
  ComparedRun r;
  r.run.record.id = id;
  r.run.record.method = method;
  r.run.record.seed = static_cast<std::uint64_t>(id);
  for (const auto& o : front) {
    Individual i;
    i.valid = true;
    i.hash = "r" + std::to_string(id) + "m" + std::to_string(r.run.front.size());
    i.objectives = o;
    r.run.front.push_back(i);
  }
  return r;
}
}  // namespace

TEST(Compare, HypervolumeAndMannWhitneyOnHandMadeFronts) {
  const fs::path out = fs::temp_directory_path() / ("kfgi-compare-" + std::to_string(getpid()));
  // Reference point (0, -10): novelty 10x10 = 100; 20x10 + 10x5 = 250; 30x10 = 300.
  // objective 1x10 = 10; 2x10 = 20; (3, -20) does not dominate the reference: 0.
  std::vector<ComparedRun> runs = {
      handMade(1, "novelty", {{10, 0}}),  handMade(2, "novelty", {{20, 0}, {10, 5}}),
      handMade(3, "novelty", {{30, 0}}),  handMade(4, "objective", {{1, 0}}),
      handMade(5, "objective", {{2, 0}}), handMade(6, "objective", {{3, -20}})};
  // Run 1 has two generations (8, then 16 evaluations so far): its best gain at no accuracy
  // loss is 5, then 10 (the 40 % member loses accuracy); both valid ones share one cell.
  ComparedRun& first = runs[0];
  const auto ind = [](double cost, double accuracy, bool valid) {
    Individual i;
    i.valid = valid;
    i.objectives = {cost, accuracy};
    i.hash = std::to_string(cost);
    return i;
  };
  first.run.generations = {{ind(5, 0, true), ind(40, -1, false)}, {ind(10, 1, true)}};
  first.run.evaluationsAfter = {8, 16};
  first.run.evaluations = 16;
  CompareOptions options;
  options.out = out.string();
  const std::string md = writeComparison(runs, options);
  for (const char* row : {"| 1 | novelty | 1 | 2 | 16 | 0 | 0 | 1 | 1 | 100.000 |",
                          "| 2 | novelty | 2 | 0 | 0 | 0 | 0 | 0 | 2 | 250.000 |",
                          "| 3 | novelty | 3 | 0 | 0 | 0 | 0 | 0 | 1 | 300.000 |",
                          "| 4 | objective | 4 | 0 | 0 | 0 | 0 | 0 | 1 | 10.000 |",
                          "| 6 | objective | 6 | 0 | 0 | 0 | 0 | 0 | 1 | 0.000 |"}) {
    EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md;
  }
  // The best at no accuracy loss of each front: run 6's one member loses accuracy, it has none.
  EXPECT_NE(
      md.find("| 6 | objective | 6 | 0 | 0 | 0 | 0 | 0 | 1 | 0.000 | +3.00 % | -20.00 % | n/a |"),
      std::string::npos)
      << md;
  // Medians and quartiles (type 7): hypervolumes 100, 250, 300; best EXT 10, 20, 30; cells 1, 0, 0.
  EXPECT_NE(
      md.find("| novelty | 3 | 250.000 [175.000, 275.000] | - | +20.00 % [+15.00 %, +25.00 %] "
              "| - | - | - | 0.0 [0.0, 0.5] |"),
      std::string::npos)
      << md;
  // Every novelty hypervolume above every objective one: U = 9 of 9, exact p = 2/20, A12 = 1.
  // Best EXT at no ATE loss (train): 10, 20, 30 against 1, 2 (run 6 has none): U = 6 of 6, exact
  // p = 2/10. Cells 1, 0, 0 against 0, 0, 0: three wins and six ties, U = 6, A12 = 0.67 (with
  // ties: the normal approximation).
  EXPECT_NE(md.find("| novelty vs objective | 9.0 | 0.1 | 1.00 | 6.0 | 0.2 | 1.00 | 6.0 | 0.505 | "
                    "0.67 |"),
            std::string::npos)
      << md;
  EXPECT_GT(fs::file_size(out / "fronts.png"), 1000u);
  // Convergence: novelty's median and quartiles of the best gain after 8 and 16 evaluations (runs
  // 2 and 3 have no generation: the base's 0).
  std::ifstream conv(out / "convergence.dat");
  std::stringstream convText;
  convText << conv.rdbuf();
  EXPECT_NE(convText.str().find("8 0.0000 0.0000 2.5000\n16 0.0000 0.0000 5.0000\n"),
            std::string::npos)
      << convText.str();
  EXPECT_GT(fs::file_size(out / "convergence.png"), 1000u);
  std::ifstream saved(out / "compare.md");
  std::stringstream text;
  text << saved.rdbuf();
  EXPECT_EQ(text.str(), md);
  fs::remove_all(out);
}

// The held-out cases judge the run's pick (its best training gain at no training accuracy loss)
// and choose nothing: a member that only the held-out cases would prefer is not what the run
// hands over.
TEST(Compare, HeldOutHypervolumeThePickJudgedThereAndItsTiming) {
  const fs::path out =
      fs::temp_directory_path() / ("kfgi-compare-held-" + std::to_string(getpid()));
  std::vector<ComparedRun> runs = {
      handMade(1, "novelty", {{10, 0}, {25, -3}}), handMade(2, "novelty", {{20, 0}}),
      handMade(3, "random", {{5, 0}}), handMade(4, "objective", {{30, -5}, {60, -40}})};
  const auto held = [&](int run, std::size_t k, double cost, double accuracy) {
    HeldOutMember m;
    m.member = runs[static_cast<std::size_t>(run)].run.front[k];
    m.gains = {cost, accuracy};
    return m;
  };
  // Run 1: its pick (10, 0) loses accuracy held out (8, -2), where the member it rejected, (25,
  // -3), does best (30, 1): held-out hypervolume 30x11 = 330, the pick's +8 % not kept (0).
  // Run 2: its pick holds, (12, 0): kept 12, timed. Run 3: its pick failed on a held-out case.
  // Run 4: no member without a training accuracy loss, so no pick; its (60, -40), below the
  // reference point in training, adds nothing to the held-out hypervolume, though held out it
  // would be all of it (70, 5): 168 = 28x6 alone.
  for (auto& r : runs) r.heldOutMeasured = true;
  runs[0].heldOut = {held(0, 0, 8, -2), held(0, 1, 30, 1)};
  runs[1].heldOut = {held(1, 0, 12, 0)};
  runs[3].heldOut = {held(3, 0, 28, -4), held(3, 1, 70, 5)};
  EXPECT_EQ(trainingPick(runs[0].run), &runs[0].run.front[0]);
  EXPECT_EQ(heldOutPick(runs[0]), &runs[0].heldOut[0]);
  EXPECT_EQ(bestAtNoAccuracyLoss(runs[0].heldOut), &runs[0].heldOut[1]);  // chosen held out
  EXPECT_EQ(keptGain(heldOutPick(runs[0])), 0.0);
  EXPECT_EQ(keptGain(heldOutPick(runs[1])), 12.0);
  EXPECT_FALSE(keepsAccuracy(heldOutPick(runs[0])));
  EXPECT_TRUE(keepsAccuracy(heldOutPick(runs[1])));
  EXPECT_EQ(heldOutPick(runs[2]), nullptr);
  EXPECT_EQ(trainingPick(runs[3].run), nullptr);
  EXPECT_EQ(keptGain(heldOutPick(runs[3])), 0.0);
  FrontTiming t;
  t.measure = "computation";
  t.pairs = 5;
  t.timeMedian = 9.5;
  t.timeLo = 8;
  t.timeHi = 11;
  runs[1].timed = t;
  CompareOptions options;
  options.out = out.string();
  options.heldOutCases = {"kt0", "kt2"};
  const std::string md = writeComparison(runs, options);
  EXPECT_NE(md.find("| 330.000 | +8.00 % | -2.00 % | - |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| 120.000 | +12.00 % | +0.00 % | +9.50 % [+8.00 %, +11.00 %] (5 pairs, "
                    "faster) |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0.000 | failed | failed | - |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| n/a | 168.000 | n/a | n/a | - |\n"), std::string::npos) << md;
  // Methods: training hypervolumes 205 (25x7 + 10x3), 200; held out 330, 120; kept 0, 12; one
  // pick of two kept its accuracy; timed 9.5 alone, faster.
  EXPECT_NE(md.find("| novelty | 2 | 202.500 [201.250, 203.750] | 225.000 [172.500, 277.500] | "
                    "+6.00 % [+3.00 %, +9.00 %] | 1 of 2 | +9.50 % [+9.50 %, +9.50 %] | 1 of 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| random | 1 | 50.000 [50.000, 50.000] | 0.000 [0.000, 0.000] | +0.00 % "
                    "[+0.00 %, +0.00 %] | 0 of 1 | - | - |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| objective | 1 | 150.000 [150.000, 150.000] | 168.000 [168.000, 168.000] "
                    "| +0.00 % [+0.00 %, +0.00 %] | 0 of 1 | - | - |"),
            std::string::npos)
      << md;
  // The same timing judged at a smallest gain claimed above its lower bound: no difference, and
  // not counted faster.
  options.minGain = 8.5;
  const std::string strict = writeComparison(runs, options);
  EXPECT_NE(strict.find("| +9.50 % [+8.00 %, +11.00 %] (5 pairs, no difference) |\n"),
            std::string::npos)
      << strict;
  EXPECT_NE(strict.find("| +9.50 % [+9.50 %, +9.50 %] | 0 of 1 |"), std::string::npos) << strict;
  EXPECT_NE(strict.find("the interval lies above +8.50 %"), std::string::npos) << strict;
  EXPECT_NE(md.find("| U (hypervolume, held out) | p | A12 | U (pick's cost kept, held out) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| U (timed cost) | p | A12 |"), std::string::npos) << md;
  EXPECT_NE(md.find("how much of the counted gain is real time"), std::string::npos) << md;
  // The same rows for scripts (runs.csv, of the last comparison written: at 8.5 %): the pick,
  // its held-out figures, what is kept, the best member chosen held out and the timing with its
  // verdict; empty fields where nothing was measured.
  {
    std::ifstream in(out / "runs.csv");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_EQ(lines[0].substr(0, 19), "run,method,seed,gen");
    for (const auto& l : lines)
      EXPECT_EQ(std::count(l.begin(), l.end(), ','), 23) << l;  // 24 fields
    EXPECT_NE(lines[1].find(",10.0000,r1m0,330.0000,8.0000,-2.0000,0.0000,30.0000,,,,,"),
              std::string::npos)
        << lines[1];
    EXPECT_NE(lines[2].find(",r2m0,120.0000,12.0000,0.0000,12.0000,12.0000,9.5000,8.0000,11.0000,"
                            "5,no difference"),
              std::string::npos)
        << lines[2];
    EXPECT_NE(lines[3].find(",r3m0,0.0000,,,0.0000,,,,,,"), std::string::npos) << lines[3];
    EXPECT_NE(lines[4].find(",,,168.0000,,,0.0000,70.0000,,,,,"), std::string::npos) << lines[4];
  }
  fs::remove_all(out);
}

TEST(Compare, TimingCacheTimesAMemberOnceForTheSameCasesAndPairs) {
  const fs::path dir = fs::temp_directory_path() / ("kfgi-timed-" + std::to_string(getpid()));
  const std::string file = (dir / "timed.csv").string();
  int calls = 0;
  const FrontTimer timer = [&](const Individual& m, const std::vector<std::string>&, int pairs) {
    ++calls;
    FrontTiming t;
    t.hash = m.hash;
    t.measure = "computation";
    t.pairs = pairs;
    t.timeMedian = 4.25;
    t.timeLo = 1;
    t.timeHi = 7.5;
    if (m.hash == "bad") t.failure = "crashed, on kt0\nsignal 11";
    return t;
  };
  Individual a, bad;
  a.hash = "a";
  bad.hash = "bad";
  {
    TimingCache cache(file);
    EXPECT_EQ(cache.time(a, {"kt0", "kt2"}, 5, timer).timeMedian, 4.25);
    cache.time(bad, {"kt0", "kt2"}, 5, timer);
    EXPECT_EQ(calls, 2);
  }
  TimingCache again(file);  // read back from the file
  const FrontTiming kept = again.time(a, {"kt0", "kt2"}, 5, timer);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(kept.timeHi, 7.5);
  EXPECT_EQ(kept.measure, "computation");
  EXPECT_EQ(again.time(bad, {"kt0", "kt2"}, 5, timer).failure, "crashed, on kt0 signal 11");
  again.time(a, {"kt0", "kt2"}, 7, timer);  // other pairs: timed anew
  again.time(a, {"kt0"}, 5, timer);         // other cases: timed anew
  EXPECT_EQ(calls, 4);
  {
    std::ofstream(dir / "bad.csv") << "something else\n";
  }
  try {
    TimingCache broken((dir / "bad.csv").string());
    FAIL() << "a file that is not a table of timings was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: not a table of timings"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// The tables kfgi reads back (pareto.csv, timed.csv) keep empty fields: a timing without a failure
// ends in an empty column, a member without a confirmation has empty ones in the middle.
TEST(CsvFields, EmptyFieldsKeepTheirPlace) {
  EXPECT_EQ(csvFields("a,,b"), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(csvFields(",x"), (std::vector<std::string>{"", "x"}));
  EXPECT_EQ(csvFields("a,"), (std::vector<std::string>{"a"}));
  EXPECT_TRUE(csvFields("").empty());
}
