// The analytic scene of kfusion-synth: boxes, vertical cylinders, spheres and the inside of a room,
// read from one JSON file. It is both what the synthetic camera sees (exact ray casting, no
// meshing) and the ground-truth surface (distance from a point to the nearest surface).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace kfusion {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(Vec3 a) { return a * (1.0 / norm(a)); }

enum class PrimitiveType { Room, Box, Cylinder, Sphere };

struct Primitive {
  std::string name;
  PrimitiveType type = PrimitiveType::Box;
  // Room and Box: axis-aligned [lo, hi] in the box's own frame; a box may turn by `yaw`
  // radians about the vertical (y) axis through its centre.
  Vec3 lo, hi;
  double yaw = 0, yawCos = 1, yawSin = 0;
  // Cylinder (vertical axis, capped): centre x/z, y range [lo.y, hi.y]; Sphere: centre.
  Vec3 center;
  double radius = 0;
  std::array<double, 3> color{0.7, 0.7, 0.7};
  // Bounding sphere for a cheap early rejection in ray casting (not for Room).
  Vec3 boundCenter;
  double boundRadius = 0;
};

struct Hit {
  double t = 0;  // ray parameter: point = origin + t * direction
  Vec3 normal;   // unit, facing the ray
  int primitive = -1;
};

class Scene {
 public:
  // Throws std::runtime_error naming the file (and the primitive) on bad input.
  static Scene load(const std::string& path);
  static Scene fromJson(const std::string& text, const std::string& origin);

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::string& name() const { return name_; }
  Vec3 light() const { return light_; }

  // Nearest intersection with t > tMin; `direction` need not be unit length. With `subset`,
  // only those primitives (indices) are tried.
  bool intersect(Vec3 origin, Vec3 direction, Hit& hit, double tMin = 1e-9,
                 const std::vector<int>* subset = nullptr) const;
  // Indices of the primitives whose bounding sphere meets the frustum through the pixel
  // rectangle [u0, u1] x [v0, v1] of a pinhole camera at `origin` with camera-to-world
  // rotation `rotation` (row-major). Used to cull per image tile.
  std::vector<int> visibleIn(Vec3 origin, const std::array<double, 9>& rotation, double fx,
                             double fy, double cx, double cy, double u0, double u1, double v0,
                             double v1) const;
  // Distance from p to the nearest surface of any primitive.
  double distance(Vec3 p) const;

 private:
  std::string name_;
  Vec3 light_{2.5, 1.3, 2.5};
  std::vector<Primitive> primitives_;
};

// Ray tests for one primitive, exposed for tests. Return false when there is no hit with t > tMin.
bool intersectPrimitive(const Primitive& p, Vec3 origin, Vec3 direction, double tMin, Hit& hit);
double distanceToPrimitive(const Primitive& p, Vec3 point);

}  // namespace kfusion
