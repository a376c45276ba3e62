// A plain program with no harness (test target of `metrics: none` and `check`): prints, for
// each number of its input file, how many primes lie below it. Nothing here knows kfgi.
#include <cstdio>
#include <fstream>

static bool isPrime(long n) {
  if (n < 2) return false;
  for (long d = 2; d * d <= n; ++d) {
    if (n % d == 0) return false;
  }
  return true;
}

static long countPrimes(long below) {
  long count = 0;
  for (long n = 2; n < below; ++n) {
    if (isPrime(n)) ++count;
  }
  return count;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plain INPUT\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "plain: %s: cannot open\n", argv[1]);
    return 1;
  }
  long numbers = 0;
  for (long n; in >> n;) {
    std::printf("%ld %ld\n", n, countPrimes(n));
    ++numbers;
  }
  std::fprintf(stderr, "plain: %ld numbers\n", numbers);
  return 0;
}
