// Small vector and matrix types for the KinectFusion target. Plain structs with inline
// operators so the kernels stay readable and the optimiser sees everything.
#pragma once

#include <cmath>
#include <cstdint>

namespace kfusion {

struct float2 {
  float x, y;
};
struct float3 {
  float x, y, z;
};
struct float4 {
  float x, y, z, w;
};
struct int2 {
  int x, y;
};
struct uint2 {
  unsigned x, y;
};
struct uchar3 {
  std::uint8_t x, y, z;
};
struct uchar4 {
  std::uint8_t x, y, z, w;
};

inline float3 make_float3(float x, float y, float z) { return {x, y, z}; }
inline float4 make_float4(float x, float y, float z, float w) { return {x, y, z, w}; }
inline float3 operator+(float3 a, float3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline float3 operator-(float3 a, float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline float3 operator-(float3 a) { return {-a.x, -a.y, -a.z}; }
inline float3 operator*(float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator*(float s, float3 a) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator*(float3 a, float3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline float3 operator/(float3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
inline float3 operator/(float3 a, float3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
inline float3& operator+=(float3& a, float3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float3 cross(float3 a, float3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(float3 a) { return std::sqrt(dot(a, a)); }
inline float3 normalize(float3 a) { return a * (1.0f / std::sqrt(dot(a, a))); }
// Plain comparisons, as KinectFusion's CUDA helpers define them on the host: std::fmin and
// std::fmax honour NaN operands, which costs a library call per use without -ffast-math.
inline float minf(float a, float b) { return a < b ? a : b; }
inline float maxf(float a, float b) { return a > b ? a : b; }
inline float3 fminf(float3 a, float3 b) { return {minf(a.x, b.x), minf(a.y, b.y), minf(a.z, b.z)}; }
inline float3 fmaxf(float3 a, float3 b) { return {maxf(a.x, b.x), maxf(a.y, b.y), maxf(a.z, b.z)}; }
inline float fminf3(float3 a) { return minf(a.x, minf(a.y, a.z)); }
inline float fmaxf3(float3 a) { return maxf(a.x, maxf(a.y, a.z)); }
inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Row-major 4x4 rigid or projective transform.
struct Matrix4 {
  float4 data[4];
};

inline Matrix4 identity4() {
  Matrix4 m{};
  m.data[0] = {1, 0, 0, 0};
  m.data[1] = {0, 1, 0, 0};
  m.data[2] = {0, 0, 1, 0};
  m.data[3] = {0, 0, 0, 1};
  return m;
}

inline float dot4(float4 a, float4 b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

inline float4 col(const Matrix4& m, int c) {
  const float* r0 = &m.data[0].x;
  const float* r1 = &m.data[1].x;
  const float* r2 = &m.data[2].x;
  const float* r3 = &m.data[3].x;
  return {r0[c], r1[c], r2[c], r3[c]};
}

inline Matrix4 operator*(const Matrix4& a, const Matrix4& b) {
  Matrix4 r{};
  const float4 c0 = col(b, 0), c1 = col(b, 1), c2 = col(b, 2), c3 = col(b, 3);
  for (int i = 0; i < 4; ++i) {
    r.data[i] = {dot4(a.data[i], c0), dot4(a.data[i], c1), dot4(a.data[i], c2),
                 dot4(a.data[i], c3)};
  }
  return r;
}

// Rigid transform of a point (uses the top three rows).
inline float3 operator*(const Matrix4& m, float3 v) {
  return {m.data[0].x * v.x + m.data[0].y * v.y + m.data[0].z * v.z + m.data[0].w,
          m.data[1].x * v.x + m.data[1].y * v.y + m.data[1].z * v.z + m.data[1].w,
          m.data[2].x * v.x + m.data[2].y * v.y + m.data[2].z * v.z + m.data[2].w};
}

// Rotation only.
inline float3 rotate(const Matrix4& m, float3 v) {
  return {m.data[0].x * v.x + m.data[0].y * v.y + m.data[0].z * v.z,
          m.data[1].x * v.x + m.data[1].y * v.y + m.data[1].z * v.z,
          m.data[2].x * v.x + m.data[2].y * v.y + m.data[2].z * v.z};
}

inline float3 translation(const Matrix4& m) { return {m.data[0].w, m.data[1].w, m.data[2].w}; }

// Inverse of a rigid transform [R t; 0 1] = [R^T -R^T t; 0 1].
inline Matrix4 inverseRigid(const Matrix4& m) {
  Matrix4 r = identity4();
  const float3 t = translation(m);
  for (int i = 0; i < 3; ++i) {
    const float a = (&m.data[0].x)[i], b = (&m.data[1].x)[i], c = (&m.data[2].x)[i];
    float* row = &r.data[i].x;
    row[0] = a;
    row[1] = b;
    row[2] = c;
    row[3] = -(a * t.x + b * t.y + c * t.z);
  }
  return r;
}

// Pinhole intrinsics (fx, fy, cx, cy); fy may be negative (real ICL-NUIM).
inline Matrix4 cameraMatrix(float4 k) {
  Matrix4 m{};
  m.data[0] = {k.x, 0, k.z, 0};
  m.data[1] = {0, k.y, k.w, 0};
  m.data[2] = {0, 0, 1, 0};
  m.data[3] = {0, 0, 0, 1};
  return m;
}

inline Matrix4 inverseCameraMatrix(float4 k) {
  Matrix4 m{};
  m.data[0] = {1.0f / k.x, 0, -k.z / k.x, 0};
  m.data[1] = {0, 1.0f / k.y, -k.w / k.y, 0};
  m.data[2] = {0, 0, 1, 0};
  m.data[3] = {0, 0, 0, 1};
  return m;
}

}  // namespace kfusion
