// Speed of patch application: a 50-edit random patch applied to the indexed kernels file
// (goal: well under 1 ms), and the unified diff of the result.
//   kfgi-patch-bench DB [--edits 50] [--repeat 2000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "kfgi/db.h"
#include "kfgi/patch.h"

using namespace kfgi;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: kfgi-patch-bench DB [--edits N] [--repeat R]\n";
    return 2;
  }
  int edits = 50, repeat = 2000;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--edits")
      edits = std::atoi(argv[i + 1]);
    else if (a == "--repeat")
      repeat = std::atoi(argv[i + 1]);
  }
  try {
    const Index index = MutationDb::open(argv[1], false).loadIndex();
    const Mutator mutator(index);
    Rng rng(1);
    Patch p;
    for (int k = 0; k < edits; ++k) p = mutator.mutate(p, rng);
    using clock = std::chrono::steady_clock;
    std::size_t skipped = 0;
    const auto t0 = clock::now();
    for (int r = 0; r < repeat; ++r) skipped = applyPatch(p, index).skipped.size();
    const auto t1 = clock::now();
    const Variant v = applyPatch(p, index);
    std::size_t diffBytes = 0;
    for (int r = 0; r < repeat / 10; ++r) diffBytes = unifiedDiff(index, v).size();
    const auto t2 = clock::now();
    const double applyUs = std::chrono::duration<double, std::micro>(t1 - t0).count() / repeat;
    const double diffUs =
        std::chrono::duration<double, std::micro>(t2 - t1).count() / (repeat / 10);
    std::printf(
        "apply %d-edit patch (%zu skipped by the conflict rule): %.1f us; unified diff (%zu bytes): %.1f us\n",
        edits, skipped, applyUs, diffBytes, diffUs);
  } catch (const std::exception& e) {
    std::cerr << "kfgi-patch-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
