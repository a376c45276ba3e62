#include "kfusion/scene.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace kfusion {

namespace {

using nlohmann::json;

Vec3 toBoxFrame(const Primitive& p, Vec3 v, bool isPoint) {
  if (p.yaw == 0) return v;
  const Vec3 c = (p.lo + p.hi) * 0.5;
  const Vec3 d = isPoint ? v - c : v;
  const double cs = p.yawCos, sn = -p.yawSin;
  Vec3 r{cs * d.x + sn * d.z, d.y, -sn * d.x + cs * d.z};
  return isPoint ? r + c : r;
}

Vec3 fromBoxFrameDir(const Primitive& p, Vec3 d) {
  if (p.yaw == 0) return d;
  const double cs = p.yawCos, sn = p.yawSin;
  return {cs * d.x + sn * d.z, d.y, -sn * d.x + cs * d.z};
}

// Slab test; entering and leaving parameters and the axis of each.
bool slabs(Vec3 lo, Vec3 hi, Vec3 o, Vec3 d, double& tEnter, double& tExit, int& axisEnter,
           int& axisExit) {
  tEnter = -std::numeric_limits<double>::infinity();
  tExit = std::numeric_limits<double>::infinity();
  const double os[3] = {o.x, o.y, o.z}, ds[3] = {d.x, d.y, d.z};
  const double los[3] = {lo.x, lo.y, lo.z}, his[3] = {hi.x, hi.y, hi.z};
  for (int a = 0; a < 3; ++a) {
    if (ds[a] == 0) {
      if (os[a] < los[a] || os[a] > his[a]) return false;
      continue;
    }
    double t0 = (los[a] - os[a]) / ds[a], t1 = (his[a] - os[a]) / ds[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tEnter) {
      tEnter = t0;
      axisEnter = a;
    }
    if (t1 < tExit) {
      tExit = t1;
      axisExit = a;
    }
  }
  return tEnter <= tExit;
}

Vec3 axisNormal(int axis, double sign) {
  Vec3 n;
  (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = sign;
  return n;
}

double component(Vec3 v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

Vec3 readVec3(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
    throw std::runtime_error(where + ": '" + key + "' must be an array of 3 numbers");
  }
  return {j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>()};
}

}  // namespace

bool intersectPrimitive(const Primitive& p, Vec3 o, Vec3 d, double tMin, Hit& hit) {
  switch (p.type) {
    case PrimitiveType::Room: {
      double tEnter, tExit;
      int aEnter = 0, aExit = 0;
      if (!slabs(p.lo, p.hi, o, d, tEnter, tExit, aEnter, aExit) || tExit <= tMin) return false;
      hit.t = tExit;
      hit.normal = axisNormal(aExit, component(d, aExit) > 0 ? -1 : 1);
      return true;
    }
    case PrimitiveType::Box: {
      const Vec3 lo = toBoxFrame(p, o, true), ld = toBoxFrame(p, d, false);
      double tEnter, tExit;
      int aEnter = 0, aExit = 0;
      if (!slabs(p.lo, p.hi, lo, ld, tEnter, tExit, aEnter, aExit)) return false;
      if (tEnter > tMin) {
        hit.t = tEnter;
        hit.normal = fromBoxFrameDir(p, axisNormal(aEnter, component(ld, aEnter) > 0 ? -1 : 1));
        return true;
      }
      return false;  // the camera is never inside furniture
    }
    case PrimitiveType::Cylinder: {
      double best = std::numeric_limits<double>::infinity();
      Vec3 n;
      const double ox = o.x - p.center.x, oz = o.z - p.center.z;
      const double a = d.x * d.x + d.z * d.z;
      if (a > 0) {
        const double b = ox * d.x + oz * d.z, c = ox * ox + oz * oz - p.radius * p.radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / a;
          const double y = o.y + t * d.y;
          if (t > tMin && y >= p.lo.y && y <= p.hi.y) {
            best = t;
            n = normalized(Vec3{ox + t * d.x, 0, oz + t * d.z});
          }
        }
      }
      if (d.y != 0) {
        for (double yc : {p.lo.y, p.hi.y}) {
          const double t = (yc - o.y) / d.y;
          if (t <= tMin || t >= best) continue;
          const double x = ox + t * d.x, z = oz + t * d.z;
          if (x * x + z * z <= p.radius * p.radius) {
            best = t;
            n = Vec3{0, d.y > 0 ? -1.0 : 1.0, 0};
          }
        }
      }
      if (best == std::numeric_limits<double>::infinity()) return false;
      hit.t = best;
      hit.normal = n;
      return true;
    }
    case PrimitiveType::Sphere: {
      const Vec3 oc = o - p.center;
      const double a = dot(d, d), b = dot(oc, d), c = dot(oc, oc) - p.radius * p.radius;
      const double disc = b * b - a * c;
      if (disc < 0) return false;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t <= tMin) return false;
      hit.t = t;
      hit.normal = normalized(oc + d * t);
      return true;
    }
  }
  return false;
}

double distanceToPrimitive(const Primitive& p, Vec3 q) {
  switch (p.type) {
    case PrimitiveType::Room: {
      const double ds[6] = {q.x - p.lo.x, p.hi.x - q.x, q.y - p.lo.y,
                            p.hi.y - q.y, q.z - p.lo.z, p.hi.z - q.z};
      double inside = *std::min_element(ds, ds + 6);
      if (inside >= 0) return inside;
      // Outside the room: distance to the box surface.
      const Vec3 c = (p.lo + p.hi) * 0.5, h = (p.hi - p.lo) * 0.5;
      const Vec3 e{std::max(std::fabs(q.x - c.x) - h.x, 0.0),
                   std::max(std::fabs(q.y - c.y) - h.y, 0.0),
                   std::max(std::fabs(q.z - c.z) - h.z, 0.0)};
      return norm(e);
    }
    case PrimitiveType::Box: {
      const Vec3 l = toBoxFrame(p, q, true);
      const Vec3 c = (p.lo + p.hi) * 0.5, h = (p.hi - p.lo) * 0.5;
      const Vec3 a{std::fabs(l.x - c.x) - h.x, std::fabs(l.y - c.y) - h.y,
                   std::fabs(l.z - c.z) - h.z};
      const Vec3 outside{std::max(a.x, 0.0), std::max(a.y, 0.0), std::max(a.z, 0.0)};
      const double in = std::min(std::max(a.x, std::max(a.y, a.z)), 0.0);
      return std::fabs(norm(outside) + in);
    }
    case PrimitiveType::Cylinder: {
      const double r = std::hypot(q.x - p.center.x, q.z - p.center.z) - p.radius;
      const double yc = 0.5 * (p.lo.y + p.hi.y), hh = 0.5 * (p.hi.y - p.lo.y);
      const double dy = std::fabs(q.y - yc) - hh;
      const double out = std::hypot(std::max(r, 0.0), std::max(dy, 0.0));
      return std::fabs(out + std::min(std::max(r, dy), 0.0));
    }
    case PrimitiveType::Sphere:
      return std::fabs(norm(q - p.center) - p.radius);
  }
  return std::numeric_limits<double>::infinity();
}

Scene Scene::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return fromJson(ss.str(), path);
}

Scene Scene::fromJson(const std::string& text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(origin + ": not valid JSON: " + e.what());
  }
  Scene s;
  try {
    s.name_ = j.value("name", "scene");
    if (j.contains("light")) s.light_ = readVec3(j, "light", origin);
    if (!j.contains("primitives") || !j["primitives"].is_array() || j["primitives"].empty()) {
      throw std::runtime_error(origin + ": needs a non-empty 'primitives' array");
    }
    int index = 0;
    for (const auto& pj : j["primitives"]) {
      Primitive p;
      p.name = pj.value("name", "primitive " + std::to_string(index));
      const std::string where = origin + ": primitive '" + p.name + "'";
      const std::string type = pj.value("type", "");
      if (pj.contains("color")) {
        const Vec3 c = readVec3(pj, "color", where);
        p.color = {c.x, c.y, c.z};
      }
      if (type == "room" || type == "box") {
        p.type = type == "room" ? PrimitiveType::Room : PrimitiveType::Box;
        p.lo = readVec3(pj, "min", where);
        p.hi = readVec3(pj, "max", where);
        p.yaw = pj.value("yaw", 0.0);
        p.yawCos = std::cos(p.yaw);
        p.yawSin = std::sin(p.yaw);
        if (!(p.lo.x < p.hi.x && p.lo.y < p.hi.y && p.lo.z < p.hi.z)) {
          throw std::runtime_error(where + ": 'min' must be below 'max' on every axis");
        }
        p.boundCenter = (p.lo + p.hi) * 0.5;
        p.boundRadius = norm(p.hi - p.lo) * 0.5;
      } else if (type == "cylinder") {
        p.type = PrimitiveType::Cylinder;
        if (!pj.contains("center") || pj["center"].size() != 2 || !pj.contains("y") ||
            pj["y"].size() != 2) {
          throw std::runtime_error(where +
                                   ": a cylinder needs 'center': [x, z] and 'y': [min, max]");
        }
        p.center = {pj["center"][0].get<double>(), 0, pj["center"][1].get<double>()};
        p.lo.y = pj["y"][0].get<double>();
        p.hi.y = pj["y"][1].get<double>();
        p.radius = pj.value("radius", 0.0);
        if (p.radius <= 0 || p.lo.y >= p.hi.y) {
          throw std::runtime_error(where + ": needs a positive 'radius' and y[0] < y[1]");
        }
        const double hh = 0.5 * (p.hi.y - p.lo.y);
        p.boundCenter = {p.center.x, p.lo.y + hh, p.center.z};
        p.boundRadius = std::hypot(hh, p.radius);
      } else if (type == "sphere") {
        p.type = PrimitiveType::Sphere;
        p.center = readVec3(pj, "center", where);
        p.radius = pj.value("radius", 0.0);
        if (p.radius <= 0) throw std::runtime_error(where + ": needs a positive 'radius'");
        p.boundCenter = p.center;
        p.boundRadius = p.radius;
      } else {
        throw std::runtime_error(where + ": unknown type '" + type +
                                 "' (expected room, box, cylinder or sphere)");
      }
      s.primitives_.push_back(p);
      ++index;
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(origin + ": " + e.what());
  }
  return s;
}

bool Scene::intersect(Vec3 o, Vec3 d, Hit& hit, double tMin, const std::vector<int>* subset) const {
  hit.t = std::numeric_limits<double>::infinity();
  hit.primitive = -1;
  const double dd = dot(d, d);
  Hit h;
  const std::size_t n = subset ? subset->size() : primitives_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = subset ? static_cast<std::size_t>((*subset)[k]) : k;
    const Primitive& p = primitives_[i];
    if (p.type != PrimitiveType::Room) {
      // Bounding-sphere rejection: no hit, or every hit farther than the best so far.
      const Vec3 oc = o - p.boundCenter;
      const double b = dot(oc, d), c = dot(oc, oc) - p.boundRadius * p.boundRadius;
      const double disc = b * b - dd * c;
      if (disc < 0) continue;
      const double tNear = (-b - std::sqrt(disc)) / dd;
      if (tNear > hit.t) continue;
    }
    if (intersectPrimitive(p, o, d, tMin, h) && h.t < hit.t) {
      hit = h;
      hit.primitive = static_cast<int>(i);
    }
  }
  return hit.primitive >= 0;
}

std::vector<int> Scene::visibleIn(Vec3 origin, const std::array<double, 9>& R, double fx, double fy,
                                  double cx, double cy, double u0, double u1, double v0,
                                  double v1) const {
  double ul = (u0 - cx) / fx, ur = (u1 - cx) / fx, vt = (v0 - cy) / fy, vb = (v1 - cy) / fy;
  if (ul > ur) std::swap(ul, ur);
  if (vt > vb) std::swap(vt, vb);
  // Inward normals, in camera coordinates, of the planes x = ul z, x = ur z, y = vt z, y = vb z.
  const Vec3 normalsCam[4] = {normalized({1, 0, -ul}), normalized({-1, 0, ur}),
                              normalized({0, 1, -vt}), normalized({0, -1, vb})};
  std::vector<int> out;
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    bool inside = true;
    if (p.type != PrimitiveType::Room) {
      const Vec3 d = p.boundCenter - origin;
      const Vec3 c{R[0] * d.x + R[3] * d.y + R[6] * d.z, R[1] * d.x + R[4] * d.y + R[7] * d.z,
                   R[2] * d.x + R[5] * d.y + R[8] * d.z};  // R^T d
      if (c.z < -p.boundRadius) inside = false;
      for (const Vec3& n : normalsCam) {
        if (dot(n, c) < -p.boundRadius) inside = false;
      }
    }
    if (inside) out.push_back(static_cast<int>(i));
  }
  return out;
}

double Scene::distance(Vec3 p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& prim : primitives_) best = std::min(best, distanceToPrimitive(prim, p));
  return best;
}

}  // namespace kfusion
