// Golden input for kf-index: one of each construct the indexer must handle.
#define SQUARE_INTO(out, v) out = (v) * (v)

int global_counter = 0;

struct Accumulator {
  int total = 0;
  void add(int v) {
    total += v;
    ++global_counter;
  }
};

int sum(const int* values, int n) {
  int s = 0;
  for (int i = 0; i < n; ++i) {
    if (values[i] < 0) continue;
    s += values[i];
  }
  int k = 0;
  while (k < 3) k++;
  do {
    --k;
  } while (k > 0);
  if (s > 100)
    return 100;
  else
    s = s + 1;
  switch (n) {
    case 0:
      s = 0;
      break;
    default:
      break;
  }
  int sq;
  SQUARE_INTO(sq, s);
  auto twice = [](int x) { return 2 * x; };
  return twice(s) + sq;
}
