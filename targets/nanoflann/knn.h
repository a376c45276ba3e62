// The second target: k-nearest-neighbour search with nanoflann (a public header-only KD-tree
// library, Debian's libnanoflann-dev; see README.md). The runner (knn_main.cpp, not mutated) makes
// the points and checks and prints the answers; knn_search.cpp (mutated, with the library's
// header) finds them.
#pragma once

#include <cstdint>
#include <vector>

namespace knn {

struct Point {
  float x, y, z;
};

// For each query, the indices of its k nearest points (squared Euclidean distance), written to
// out[q * k .. q * k + k - 1]. `leafSize` is the KD-tree's largest leaf.
void nearest(const std::vector<Point>& points, const std::vector<Point>& queries, int k,
             int leafSize, std::vector<std::uint32_t>& out);

}  // namespace knn
