// The runner of the nanoflann target (not mutated): knn CASE-FILE. The case file sets the
// scene: `points N`, `queries M`, `k K`, `leaf L`, `seed S`, one per line. The points are a
// noisy scan of a room (floor, walls, boxes, a ball); the queries lie near its surfaces. For
// each query it prints the squared distances of the k neighbours found, recomputed here from
// their indices and sorted, so the output says how good the answer is whatever the search does;
// an index out of range or given twice fails the run (exit 3).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "knn.h"

namespace {

// A small deterministic generator (64-bit LCG): the same case file gives the same points.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed * 2862933555777941757ULL + 3037000493ULL) {}
  double uniform() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) * (1.0 / 9007199254740992.0);
  }
  double in(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

// A point on one of the room's surfaces, with up to 5 mm of noise.
knn::Point surfacePoint(Random& r) {
  const double noise = r.in(-0.005, 0.005);
  const double u = r.uniform(), v = r.uniform();
  switch (static_cast<int>(r.uniform() * 6)) {
    case 0:
      return {float(5 * u), float(noise), float(4 * v)};  // floor
    case 1:
      return {float(noise), float(2.5 * u), float(4 * v)};  // wall x = 0
    case 2:
      return {float(5 * u), float(2.5 * v), float(4 + noise)};  // wall z = 4
    case 3:
      return {float(1 + 0.8 * u), float(0.5 + noise), float(1 + 0.6 * v)};  // a table's top
    case 4:
      return {float(3.5 + noise), float(0.9 * u), float(2 + 1.2 * v)};  // a cupboard's side
    default: {                                                          // a ball
      const double theta = 2 * M_PI * u, z = 2 * v - 1, s = std::sqrt(1 - z * z);
      const double radius = 0.3 + noise;
      return {float(2.5 + radius * s * std::cos(theta)), float(1.2 + radius * z),
              float(2.5 + radius * s * std::sin(theta))};
    }
  }
}

double squaredDistance(const knn::Point& a, const knn::Point& b) {
  const double dx = double(a.x) - b.x, dy = double(a.y) - b.y, dz = double(a.z) - b.z;
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: knn CASE-FILE\n");
    return 2;
  }
  std::map<std::string, long> settings = {
      {"points", 20000}, {"queries", 2000}, {"k", 8}, {"leaf", 10}, {"seed", 1}};
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "knn: %s: cannot open\n", argv[1]);
    return 1;
  }
  for (std::string key; in >> key;) {
    long value = 0;
    if (!settings.count(key) || !(in >> value) || value < 1) {
      std::fprintf(
          stderr,
          "knn: %s: '%s' is not one of points, queries, k, leaf, seed with a positive value\n",
          argv[1], key.c_str());
      return 1;
    }
    settings[key] = value;
  }
  const int k = static_cast<int>(settings["k"]);
  if (k > settings["points"]) {
    std::fprintf(stderr, "knn: %s: k %d is more than the %ld points\n", argv[1], k,
                 settings["points"]);
    return 1;
  }
  Random random(static_cast<std::uint64_t>(settings["seed"]));
  std::vector<knn::Point> points(settings["points"]), queries(settings["queries"]);
  for (auto& p : points) p = surfacePoint(random);
  for (auto& q : queries) {
    const knn::Point s = surfacePoint(random);
    q = {float(s.x + random.in(-0.05, 0.05)), float(s.y + random.in(-0.05, 0.05)),
         float(s.z + random.in(-0.05, 0.05))};
  }

  std::vector<std::uint32_t> found;
  knn::nearest(points, queries, k, static_cast<int>(settings["leaf"]), found);
  if (found.size() != queries.size() * k) {
    std::fprintf(stderr, "knn: %zu neighbours returned for %zu queries of %d\n", found.size(),
                 queries.size(), k);
    return 3;
  }
  std::vector<double> d(k);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const std::uint32_t* ids = &found[q * k];
    for (int j = 0; j < k; ++j) {
      if (ids[j] >= points.size() || std::find(ids, ids + j, ids[j]) != ids + j) {
        std::fprintf(stderr, "knn: query %zu: neighbour %d is %s\n", q, j,
                     ids[j] >= points.size() ? "out of range" : "given twice");
        return 3;
      }
      d[j] = squaredDistance(queries[q], points[ids[j]]);
    }
    std::sort(d.begin(), d.end());
    for (int j = 0; j < k; ++j) std::printf(j ? " %.9g" : "%.9g", d[j]);
    std::printf("\n");
  }
  return 0;
}
