#include "kfusion/reconstruction.h"

#include <algorithm>
#include <cmath>

namespace kfusion {

std::vector<Vec3> zeroCrossings(const Volume& volume, double mu) {
  const unsigned nx = volume.sizeXY.x, ny = volume.sizeXY.y, nz = volume.sizeZ;
  const double vx = volume.dim.x / nx, vy = volume.dim.y / ny, vz = volume.dim.z / nz;
  const double steep[3] = {2 * vx / mu, 2 * vy / mu, 2 * vz / mu};
  const std::size_t stride[3] = {1, nx, static_cast<std::size_t>(nx) * ny};
  const short2* data = volume.data.data();
  std::vector<Vec3> out;
  for (unsigned z = 0; z < nz; ++z) {
    for (unsigned y = 0; y < ny; ++y) {
      for (unsigned x = 0; x < nx; ++x) {
        const std::size_t at = x + stride[1] * y + stride[2] * z;
        if (data[at].y <= 0) continue;
        const double a = data[at].x / 32766.0;
        const bool inside[3] = {x + 1 < nx, y + 1 < ny, z + 1 < nz};
        for (int axis = 0; axis < 3; ++axis) {
          if (!inside[axis]) continue;
          const short2 next = data[at + stride[axis]];
          if (next.y <= 0) continue;
          const double b = next.x / 32766.0;
          if ((a > 0) == (b > 0) || std::fabs(a - b) > steep[axis]) continue;
          const double s = a / (a - b);  // where the line through a and b is 0, in [0, 1]
          Vec3 p{(x + 0.5) * vx, (y + 0.5) * vy, (z + 0.5) * vz};
          if (axis == 0) p.x += s * vx;
          if (axis == 1) p.y += s * vy;
          if (axis == 2) p.z += s * vz;
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

ReconstructionError reconstructionError(const Volume& volume, double mu, const Scene& scene,
                                        const double r[9], const double t[3]) {
  ReconstructionError e;
  std::vector<double> d;
  for (const Vec3& p : zeroCrossings(volume, mu)) {
    const Vec3 w{r[0] * p.x + r[1] * p.y + r[2] * p.z + t[0],
                 r[3] * p.x + r[4] * p.y + r[5] * p.z + t[1],
                 r[6] * p.x + r[7] * p.y + r[8] * p.z + t[2]};
    d.push_back(scene.distance(w));
  }
  e.points = d.size();
  if (d.empty()) return e;
  double sum = 0, squares = 0;
  for (double v : d) {
    sum += v;
    squares += v * v;
  }
  e.mean = sum / d.size();
  e.rms = std::sqrt(squares / d.size());
  std::sort(d.begin(), d.end());
  const std::size_t n = d.size();
  e.median = n % 2 ? d[n / 2] : (d[n / 2 - 1] + d[n / 2]) / 2;
  e.p90 = d[std::min(n - 1, static_cast<std::size_t>(0.9 * (n - 1) + 0.5))];
  return e;
}

}  // namespace kfusion
