// kf-stats: lib/stats for the bench/ scripts, so that a figure a script writes is computed as
// kf-patch confirm and kf-compare compute theirs (one implementation of each statistic).
//   kf-stats paired [--level 0.95] [--resamples 10000] [--seed 1] < gains
//     one number per line: n, median, the bootstrap interval of the median, Wilcoxon's p
//   kf-stats spearman < pairs
//     two numbers per line (x y): n and Spearman's rho
//   kf-stats proportion K N [--level 0.95]
//     K successes of N trials: the rate and Wilson's score interval
//   kf-stats verdict [--min-gain 0.5] < intervals
//     a time gain's interval per line (lo hi, %): kf-patch confirm's verdict on each (lib/confirm)
// Prints one JSON object; a line that is not the numbers asked for is an error naming it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "kfgi/confirm.h"
#include "kfgi/error.h"
#include "kfgi/stats.h"

using namespace kfgi;

namespace {
// Every non-empty line of stdin as `columns` numbers.
std::vector<std::vector<double>> readRows(std::size_t columns) {
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int n = 1; std::getline(std::cin, line); ++n) {
    std::istringstream in(line);
    std::vector<double> row;
    std::string word;
    while (in >> word) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size() || !std::isfinite(v))
        throw Error("stdin:" + std::to_string(n) + ": '" + word + "' is not a finite number");
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (row.size() != columns)
      throw Error("stdin:" + std::to_string(n) + ": " + std::to_string(row.size()) +
                  " number(s), expected " + std::to_string(columns));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw Error("stdin: no numbers");
  return rows;
}
}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kf-stats: the statistics of kf-patch confirm and kf-compare on numbers from stdin, as JSON."};
  app.require_subcommand(1);
  double level = 0.95;
  int resamples = 10000;
  std::uint64_t seed = 1;
  auto* paired = app.add_subcommand(
      "paired", "one gain per line: n, median, bootstrap interval of the median, Wilcoxon's p");
  paired->add_option("--level", level, "the interval's level")
      ->check(cli::finiteNumber())
      ->check(CLI::Range(0.5, 0.999))
      ->capture_default_str();
  paired->add_option("--resamples", resamples, "bootstrap resamples")
      ->check(CLI::Range(100, 10000000))
      ->capture_default_str();
  paired->add_option("--seed", seed, "bootstrap seed")->capture_default_str();
  auto* spearman =
      app.add_subcommand("spearman", "two numbers per line (x y): n and Spearman's rho");
  int successes = 0, trials = 0;
  auto* proportion = app.add_subcommand(
      "proportion", "K successes of N trials: the rate and Wilson's score interval");
  proportion->add_option("K", successes, "successes")->required()->check(CLI::Range(0, 1000000000));
  proportion->add_option("N", trials, "trials")->required()->check(CLI::Range(1, 1000000000));
  proportion->add_option("--level", level, "the interval's level")
      ->check(cli::finiteNumber())
      ->check(CLI::Range(0.5, 0.999))
      ->capture_default_str();
  double minGain = kMinGain;
  auto* verdict = app.add_subcommand(
      "verdict",
      "a time gain's interval per line (lo hi, %): kf-patch confirm's verdict on each (faster, "
      "no difference, slower)");
  cli::addMinGain(*verdict, minGain);
  if (auto stop = cli::parse(app, "kf-stats", argc, argv)) return *stop;
  nlohmann::json out;
  if (paired->parsed()) {
    std::vector<double> x;
    for (const auto& r : readRows(1)) x.push_back(r[0]);
    const Interval i = bootstrapMedian(x, level, resamples, seed);
    out = {{"n", x.size()}, {"median", median(x)}, {"lo", i.lo},
           {"hi", i.hi},    {"level", level},      {"wilcoxon_p", wilcoxonSignedRank(x)}};
  } else if (spearman->parsed()) {
    std::vector<double> x, y;
    for (const auto& r : readRows(2)) {
      x.push_back(r[0]);
      y.push_back(r[1]);
    }
    out = {{"n", x.size()}, {"rho", kfgi::spearman(x, y)}};
  } else if (proportion->parsed()) {
    if (successes > trials)
      throw Error("proportion: " + std::to_string(successes) + " successes of " +
                  std::to_string(trials) + " trials: more successes than trials");
    const Interval i = wilsonInterval(successes, trials, level);
    out = {{"k", successes}, {"n", trials}, {"rate", static_cast<double>(successes) / trials},
           {"lo", i.lo},     {"hi", i.hi},  {"level", level}};
  } else if (verdict->parsed()) {
    nlohmann::json verdicts = nlohmann::json::array();
    int n = 0;
    for (const auto& r : readRows(2)) {
      ++n;
      if (r[0] > r[1])
        throw Error("stdin: interval " + std::to_string(n) + ": lo " + std::to_string(r[0]) +
                    " above hi " + std::to_string(r[1]));
      verdicts.push_back(toString(timeVerdict(Interval{r[0], r[1]}, minGain)));
    }
    out = {{"min_gain", minGain}, {"verdicts", verdicts}};
  }
  std::cout << out.dump() << "\n";
  return 0;
} catch (const std::exception& e) {
  return cli::fail("kf-stats", e);
}
