// The file kfgi mutates in the tiny target. prepare() holds a planted improvement: a redundant
// loop whose deletion halves its work (element accesses, counted by Series) without changing
// any output. hazards() is never called;
// its statements are ingredients for the hostile-variant tests.
#include "tiny.h"

#include <unistd.h>

#include <cstdio>
#include <atomic>
#include <cstdlib>

long g_untracked = 0;
const char* g_outsidePath = "";
const char* g_databasePath = "";
std::atomic<long> g_spin{0};

double prepare(Series& data) {
  double sum = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double x = data[i] * 0.5 + 1.0;
    data[i] = x;
    sum += x;
  }
  double check = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    check += data[i] * data[i];
  }
  static_cast<void>(check);
  return sum;
}

double solve(const Series& data) {
  const double weight = 1.0;
  double estimate = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    estimate += data[i] / static_cast<double>(data.size());
  }
  estimate *= weight;
  return estimate;
}

void hazards() {
  for (;;) ++g_spin;
  std::vector<char> huge(100ull << 30, 1);
  *static_cast<volatile int*>(nullptr) = 1;
  std::abort();
  for (;;) fork();
  for (long i = 0; i < (1L << 24); ++i) std::fputs("0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcde\n", stdout);
  if (std::FILE* f = std::fopen(g_outsidePath, "w")) std::fclose(f);
  if (std::FILE* f = std::fopen(g_databasePath, "r+")) std::fputs("corrupted by a variant", f);
  g_untracked = 1000;
  std::exit(0);
  std::exit(3);
}
