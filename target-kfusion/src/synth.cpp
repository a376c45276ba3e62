#include "kfusion/synth.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kfusion {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Zero value and zero slope at both ends: keeps velocities continuous where a motion starts.
double smoothRamp(double t, double t0, double t1) {
  if (t <= t0) return 0;
  if (t >= t1) return 1;
  return 0.5 * (1 - std::cos(kPi * (t - t0) / (t1 - t0)));
}

double wave(double t, double period, double phase = 0) {
  return std::sin(2 * kPi * t / period + phase);
}

// Camera axes from a look direction (yaw about the vertical, pitch positive = looking down)
// and a roll about the look direction.
CameraPose poseFromAngles(Vec3 position, double yaw, double pitch, double roll) {
  const Vec3 f{std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
  const Vec3 down{0, 1, 0};
  Vec3 x = normalized(cross(down, f));
  Vec3 y = cross(f, x);
  const double c = std::cos(roll), s = std::sin(roll);
  const Vec3 xr = x * c + y * s, yr = y * c - x * s;
  CameraPose p;
  p.position = position;
  p.rotation = {xr.x, yr.x, f.x, xr.y, yr.y, f.y, xr.z, yr.z, f.z};
  return p;
}

CameraPose lookAt(Vec3 position, Vec3 target, double roll) {
  const Vec3 f = normalized(target - position);
  const double pitch = std::asin(std::clamp(f.y, -1.0, 1.0));
  const double yaw = std::atan2(f.x, f.z);
  return poseFromAngles(position, yaw, pitch, roll);
}

// SplitMix64: a tiny, fully specified generator, so the bytes do not depend on the
// standard library's distributions.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return ((next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  // Marsaglia's polar method (no trigonometry), both samples of each pair used.
  bool hasSpare = false;
  double spare = 0;
  double normal() {
    if (hasSpare) {
      hasSpare = false;
      return spare;
    }
    double x, y, r2;
    do {
      x = 2 * uniform() - 1;
      y = 2 * uniform() - 1;
      r2 = x * x + y * y;
    } while (r2 >= 1 || r2 == 0);
    const double f = std::sqrt(-2.0 * std::log(r2) / r2);
    spare = y * f;
    hasSpare = true;
    return x * f;
  }
};

}  // namespace

const std::vector<SequenceInfo>& syntheticSequences() {
  static const std::vector<SequenceInfo> list = {
      {"lr-kt0", 1510, "mostly turning on the spot near the TV, looking round the whole room"},
      {"lr-kt1", 967, "walking slowly along the room and back, facing the sofa"},
      {"lr-kt2", 882, "one loop around the table, looking at it"},
      {"lr-kt3", 1242, "the hardest: faster, larger rotations, close-ups over the table"},
  };
  return list;
}

const SequenceInfo& findSequence(const std::string& name) {
  for (const auto& s : syntheticSequences()) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("unknown sequence '" + name +
                           "' (known: lr-kt0, lr-kt1, lr-kt2, lr-kt3)");
}

CameraPose sequencePose(const std::string& sequence, int frame) {
  const double t = frame / kFrameRate;
  if (sequence == "lr-kt0") {
    const Vec3 p{2.5 + 0.08 * wave(t, 17), 2.3 + 0.03 * wave(t, 11), 1.7 + 0.1 * wave(t, 23)};
    const double yaw = 1.6 * wave(t, 25);
    const double pitch = 0.3 * 0.5 * (1 - std::cos(2 * kPi * t / 19));
    return poseFromAngles(p, yaw, pitch, 0.05 * wave(t, 13));
  }
  if (sequence == "lr-kt1") {
    const Vec3 p{2.5 - 1.3 * std::cos(2 * kPi * t / 32.2), 2.3 + 0.05 * wave(t, 7),
                 1.3 + 0.25 * wave(t, 13)};
    const double yaw = 0.6 * wave(t, 15);
    const double pitch = 0.35 * 0.5 * (1 - std::cos(2 * kPi * t / 12));
    return poseFromAngles(p, yaw, pitch, 0.04 * wave(t, 9));
  }
  if (sequence == "lr-kt2") {
    const double cx = 2.4, cz = 2.6, r = 1.25;
    const double theta = 2 * kPi * t / (882 / kFrameRate);
    const Vec3 p{cx - r * std::sin(theta), 2.3 + 0.05 * wave(t, 9), cz - r * std::cos(theta)};
    // Start looking level at the table's centre, then tilt down onto it.
    const Vec3 target{cx, p.y + smoothRamp(t, 0, 4) * (2.9 - p.y), cz};
    return lookAt(p, target, 0.03 * wave(t, 11));
  }
  if (sequence == "lr-kt3") {
    const double w = 2 * kPi / 22;
    const Vec3 p{2.5 + 1.4 * std::sin(w * t), 2.3 + 0.25 * std::sin(1.7 * w * t),
                 2.3 + 0.9 * std::sin(2 * w * t)};
    const double yaw = 1.3 * wave(t, 16) + 0.5 * wave(t, 6.5);
    const double pitch = 0.5 * 0.5 * (1 - std::cos(2 * kPi * t / 9));
    return poseFromAngles(p, yaw, pitch, 0.15 * wave(t, 7));
  }
  findSequence(sequence);  // throws with the list of names
  return {};
}

PinholeCamera iclCamera(unsigned width, unsigned height) {
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  cam.fx *= width / 640.0;
  cam.fy *= height / 480.0;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  return cam;
}

double trajectoryLength(const std::string& sequence, int frames) {
  double length = 0;
  Vec3 prev = sequencePose(sequence, 0).position;
  for (int i = 1; i < frames; ++i) {
    const Vec3 p = sequencePose(sequence, i).position;
    length += norm(p - prev);
    prev = p;
  }
  return length;
}

double kinectQuantisedDepth(double z, double n) {
  const double cm = std::round(100.0 * z);
  if (cm <= 0) return 0;
  const double disparity = std::floor(35130.0 / cm + n / 6.0 + 0.5);
  if (disparity <= 0) return 0;
  return 35130.0 / disparity / 100.0;
}

FrameImages renderFrame(const Scene& scene, const PinholeCamera& cam, const CameraPose& pose,
                        NoiseModel noise, std::uint64_t seed, int frame) {
  FrameImages out;
  const unsigned w = cam.width, h = cam.height;
  out.depthMetres.assign(static_cast<std::size_t>(w) * h, 0.0f);
  out.rgb.width = w;
  out.rgb.height = h;
  out.rgb.pixels.assign(static_cast<std::size_t>(w) * h * 3, 0);
  Rng rng{seed * 0x9E3779B97F4A7C15ull ^
          (static_cast<std::uint64_t>(frame) + 1) * 0xD1B54A32D192ED03ull};
  const auto& R = pose.rotation;
  // Per 16x16 tile, the primitives that can be hit; the lateral shift is clamped to
  // kMaxShift pixels (5 sigma) so the culling is exact.
  constexpr unsigned kTile = 16;
  constexpr double kMaxShift = 2.5;
  const unsigned tilesX = (w + kTile - 1) / kTile, tilesY = (h + kTile - 1) / kTile;
  std::vector<std::vector<int>> tiles(tilesX * tilesY);
  for (unsigned ty = 0; ty < tilesY; ++ty) {
    for (unsigned tx = 0; tx < tilesX; ++tx) {
      const double u0 = tx * kTile - kMaxShift, u1 = std::min(w, (tx + 1) * kTile) - 1 + kMaxShift;
      const double v0 = ty * kTile - kMaxShift, v1 = std::min(h, (ty + 1) * kTile) - 1 + kMaxShift;
      tiles[ty * tilesX + tx] =
          scene.visibleIn(pose.position, R, cam.fx, cam.fy, cam.cx, cam.cy, u0, u1, v0, v1);
    }
  }
  const double cosGrazing = std::cos(82.0 * kPi / 180.0);
  const Vec3 light = scene.light();
  for (unsigned v = 0; v < h; ++v) {
    for (unsigned u = 0; u < w; ++u) {
      double su = u, sv = v;
      if (noise == NoiseModel::Kinect) {
        su += std::clamp(0.5 * rng.normal(), -kMaxShift, kMaxShift);
        sv += std::clamp(0.5 * rng.normal(), -kMaxShift, kMaxShift);
      }
      const Vec3 dc{(su - cam.cx) / cam.fx, (sv - cam.cy) / cam.fy, 1.0};
      const Vec3 dw{R[0] * dc.x + R[1] * dc.y + R[2] * dc.z,
                    R[3] * dc.x + R[4] * dc.y + R[5] * dc.z,
                    R[6] * dc.x + R[7] * dc.y + R[8] * dc.z};
      const double depthNoise = noise == NoiseModel::Kinect ? rng.normal() : 0.0;
      Hit hit;
      if (!scene.intersect(pose.position, dw, hit, 1e-9, &tiles[(v / kTile) * tilesX + u / kTile]))
        continue;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      // The camera-space z of the hit is the ray parameter, because dc.z == 1.
      double z = hit.t;
      const Vec3 unitDir = normalized(dw);
      const double cosIncidence = std::fabs(dot(hit.normal, unitDir));
      if (noise == NoiseModel::Kinect) {
        z = kinectQuantisedDepth(z, depthNoise);
        if (cosIncidence < cosGrazing || z < 0.4 || z > 5.0) z = 0;
      }
      out.depthMetres[i] = static_cast<float>(z);

      // Shading for people to look at: a ceiling light, ambient, floor tiles.
      const Vec3 point = pose.position + dw * hit.t;
      const Primitive& prim = scene.primitives()[hit.primitive];
      const Vec3 toLight = light - point;
      const double dist = norm(toLight);
      const double lambert = std::max(0.0, dot(hit.normal, toLight * (1.0 / dist)));
      double shade = 0.25 + 0.75 * lambert * std::min(1.0, 2.0 / dist);
      if (prim.type == PrimitiveType::Room && hit.normal.y < -0.5) {
        const int tile = static_cast<int>(std::floor(point.x / 0.5) + std::floor(point.z / 0.5));
        shade *= (tile & 1) ? 0.85 : 1.0;
      }
      for (int c = 0; c < 3; ++c) {
        const double value = std::clamp(prim.color[c] * shade * 255.0, 0.0, 255.0);
        out.rgb.pixels[i * 3 + c] = static_cast<std::uint8_t>(value + 0.5);
      }
    }
  }
  return out;
}

DepthImage16 toDepthPng(const std::vector<float>& depthMetres, unsigned w, unsigned h,
                        double unitsPerMetre) {
  DepthImage16 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(depthMetres.size());
  for (std::size_t i = 0; i < depthMetres.size(); ++i) {
    const double units = std::round(depthMetres[i] * unitsPerMetre);
    img.pixels[i] = static_cast<std::uint16_t>(std::clamp(units, 0.0, 65535.0));
  }
  return img;
}

}  // namespace kfusion
