#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kfgi/report.h"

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
  // Medians and quartiles (type 7): hypervolumes 100, 250, 300; best EXT 10, 20, 30; cells 1, 0, 0.
  EXPECT_NE(md.find("| novelty | 3 | 250.000 [175.000, 275.000] | +20.00 % [+15.00 %, +25.00 %] | "
                    "0.0 [0.0, 0.5] |"),
            std::string::npos)
      << md;
  // Every novelty hypervolume above every objective one: U = 9 of 9, exact p = 2/20, A12 = 1.
  // Best EXT (train): 10, 20, 30 against 1, 2, 3: the same.
  EXPECT_NE(md.find("| novelty vs objective | 9.0 | 0.1 | 1.00 | 9.0 | 0.1 | 1.00 |"),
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
