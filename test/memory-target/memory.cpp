// A plain program whose costs lie where instruction counts do not look (test/e2e/cost_memory.sh).
// walk sums a 16 MB array with given strides: walkRows asks for row order, walkColumns (never
// called) for column order, and an edit that takes walkColumns's call into walkRows executes
// the same instructions in three times the time, the difference all cache misses. smooth
// calls libm's exp in its loop: one call instruction that executes dozens.
#include <cmath>
#include <cstdio>
#include <vector>

long walk(const std::vector<int>& a, int n, int rowStride, int columnStride) {
  long s = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s += a[i * rowStride + j * columnStride];
  }
  return s;
}

long walkRows(const std::vector<int>& a, int n) {
  long s = 0;
  for (int pass = 0; pass < 6; ++pass) {
    s += walk(a, n, n, 1);
  }
  return s;
}

long walkColumns(const std::vector<int>& a, int n) {
  long s = 0;
  for (int pass = 0; pass < 6; ++pass) {
    s += walk(a, n, 1, n);
  }
  return s;
}

double smooth(const std::vector<int>& a, int m) {
  double s = 0;
  for (int k = 0; k < m; ++k) {
    double x = a[k] * 1e-3;
    x = std::exp(x);
    s += x;
  }
  return s;
}

int main() {
  const int n = 2000;
  std::vector<int> a(static_cast<std::size_t>(n) * n);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = static_cast<int>(k % 7);
  const long sum = walkRows(a, n);
  const double smoothed = smooth(a, 1 << 21);
  std::printf("%ld %.3f\n", sum, smoothed);
  return 0;
}
