// The mutated translation unit: the KD-tree of nanoflann (upstream/nanoflann.hpp, a copy of the
// installed library header) over the runner's points.
#include <cstddef>

#include "knn.h"
#include "nanoflann.hpp"

namespace knn {
namespace {

// nanoflann's dataset interface over a vector of points.
struct Cloud {
  const std::vector<Point>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    const Point& p = points[i];
    return dim == 0 ? p.x : dim == 1 ? p.y : p.z;
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // let the tree compute it
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

}  // namespace

void nearest(const std::vector<Point>& points, const std::vector<Point>& queries, int k, int leafSize,
             std::vector<std::uint32_t>& out) {
  const Cloud cloud{points};
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(leafSize));
  std::vector<float> distances(k);
  out.assign(queries.size() * k, UINT32_MAX);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const float at[3] = {queries[q].x, queries[q].y, queries[q].z};
    tree.knnSearch(at, k, &out[q * k], distances.data());
  }
}

}  // namespace knn
