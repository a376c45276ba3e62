// Golden input for kf-index: range-for, templates, structured bindings, goto, try/catch,
// if/else chains, nested loops.
#include <stdexcept>
#include <utility>

#include "constructs_helper.h"

template <typename T>
T twice(T v) {
  T r = v + v;
  return r;
}

int classify(int x) {
  if (x < 0) {
    return -1;
  } else if (x == 0) {
    return 0;
  } else {
    x = twice(x);
  }
  return x;
}

int total(const int (&values)[4]) {
  int sum = 0;
  for (int v : values) {
    sum += v;
  }
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      sum += i * j;
    }
  auto [a, b] = std::pair<int, int>(1, 2);
  sum += a + b;
  if (sum > 1000) goto done;
  sum += 1;
done:
  try {
    if (sum < 0) throw std::runtime_error("negative");
  } catch (const std::exception&) {
    sum = 0;
  }
  return sum;
}

#ifdef KFGI_NEVER_DEFINED
int hidden(int x) { return x * 2; }
#endif
