// The tiny target's benchmark runner (not mutated): tiny-bench -i INPUT --metrics FILE
// [--outside PATH] [--database PATH]. Writes metrics in the same contract as kfusion-bench.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "tiny.h"

int main(int argc, char** argv) {
  std::string input, metrics;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "-i")
      input = argv[i + 1];
    else if (a == "--metrics")
      metrics = argv[i + 1];
    else if (a == "--outside")
      g_outsidePath = argv[i + 1];
    else if (a == "--database")
      g_databasePath = argv[i + 1];
    else {
      std::fprintf(stderr, "tiny-bench: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::ifstream in(input);
  if (!in) {
    std::fprintf(stderr, "tiny-bench: %s: cannot open\n", input.c_str());
    return 1;
  }
  std::vector<double> data;
  for (double x; in >> x;) data.push_back(x);
  const double truth = [&] {
    double s = 0;
    for (double x : data) s += (x * 0.5 + 1.0) / data.size();
    return s;
  }();
  long prepareOps = 0, solveOps = 0;
  Series series(data);
  series.countInto(&prepareOps);
  const double sum = prepare(series);
  series.countInto(&solveOps);
  const double estimate = solve(series);
  const long frames = static_cast<long>(data.size());
  const long tracked = frames - std::min(frames, g_untracked);
  std::FILE* out = std::fopen(metrics.c_str(), "w");
  if (!out) return 1;
  std::fprintf(
      out,
      "{\"frames\": %ld, \"tracked\": %ld, \"ate\": {\"rmse\": %.12g}, \"checksum\": %.12g,\n"
      " \"pipelines\": {\"prepare\": %.9g, \"solve\": %.9g}}\n",
      frames, tracked, std::fabs(estimate - truth) + 1e-6, sum, prepareOps * 1e-6, solveOps * 1e-6);
  std::fclose(out);
  return 0;
}
