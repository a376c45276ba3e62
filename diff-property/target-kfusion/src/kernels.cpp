// The KinectFusion kernels and the per-frame algorithm that sequences them: the one
// translation unit that kfgi indexes and mutates. Written from Newcombe et al. 2011 and the
// SLAMBench 1 papers: each kernel is a plain loop over an image or the volume. No macros
// around statements, no OpenMP, no clock, no I/O: what measures a run (the pipeline timers in
// pipeline.cpp, the metrics and the ATE in kfusion_bench_main.cpp and ate.cpp) is out of reach.
#include "kfusion/kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "kfusion/pipeline.h"

namespace kfusion {

void Volume::init(unsigned resolution, float3 dimensions) {
  sizeXY = {resolution, resolution};
  sizeZ = resolution;
  dim = dimensions;
  data.resize(static_cast<std::size_t>(resolution) * resolution * resolution);
  reset();
}

void Volume::reset() {
  const short2 empty{32766, 0};
  std::fill(data.begin(), data.end(), empty);
}

namespace {

// Trilinear interpolation of the tsdf at a point in metres: the eight voxels of the cell around
// it, weighted by the point's position in the cell, scaled to [-1, 1] once at the end. The
// position in voxels scales by voxels per metre, which a ray's march computes once.
inline float interpolate(const Volume& v, float3 pos) {
  const float sx = pos.x * (v.sizeXY.x / v.dim.x) - 0.5f;
  const float sy = pos.y * (v.sizeXY.y / v.dim.y) - 0.5f;
  const float sz = pos.z * (v.sizeZ / v.dim.z) - 0.5f;
  const float lx = std::floor(sx), ly = std::floor(sy), lz = std::floor(sz);
  const int bx = static_cast<int>(lx), by = static_cast<int>(ly), bz = static_cast<int>(lz);
  const float fx = sx - lx, fy = sy - ly, fz = sz - lz;
  // Clamp both corners into the volume: gradients and refined hits may step just outside.
  const int mx = static_cast<int>(v.sizeXY.x) - 1, my = static_cast<int>(v.sizeXY.y) - 1,
            mz = static_cast<int>(v.sizeZ) - 1;
  const int x0 = std::clamp(bx, 0, mx), y0 = std::clamp(by, 0, my), z0 = std::clamp(bz, 0, mz);
  const int x1 = std::clamp(bx + 1, 0, mx), y1 = std::clamp(by + 1, 0, my),
            z1 = std::clamp(bz + 1, 0, mz);
  // The corners' rows and slices (voxels are stored x fastest, then y, then z).
  const std::size_t row = v.sizeXY.x, slice = row * v.sizeXY.y;
  const std::size_t r0 = y0 * row, r1 = y1 * row, s0 = z0 * slice, s1 = z1 * slice;
  const short2* d = v.data.data();
  const float c00 = d[x0 + r0 + s0].x * (1 - fx) + d[x1 + r0 + s0].x * fx;
  const float c10 = d[x0 + r1 + s0].x * (1 - fx) + d[x1 + r1 + s0].x * fx;
  const float c01 = d[x0 + r0 + s1].x * (1 - fx) + d[x1 + r0 + s1].x * fx;
  const float c11 = d[x0 + r1 + s1].x * (1 - fx) + d[x1 + r1 + s1].x * fx;
  const float c0 = c00 * (1 - fy) + c10 * fy;
  const float c1 = c01 * (1 - fy) + c11 * fy;
  return (c0 * (1 - fz) + c1 * fz) * 0.00003051944088f;
}

// Gradient of the tsdf by central differences one voxel either side.
float3 gradient(const Volume& v, float3 pos) {
  const float hx = v.dim.x / v.sizeXY.x, hy = v.dim.y / v.sizeXY.y, hz = v.dim.z / v.sizeZ;
  float3 g;
  g.x = interpolate(v, make_float3(pos.x + hx, pos.y, pos.z)) -
        interpolate(v, make_float3(pos.x - hx, pos.y, pos.z));
  g.y = interpolate(v, make_float3(pos.x, pos.y + hy, pos.z)) -
        interpolate(v, make_float3(pos.x, pos.y - hy, pos.z));
  g.z = interpolate(v, make_float3(pos.x, pos.y, pos.z + hz)) -
        interpolate(v, make_float3(pos.x, pos.y, pos.z - hz));
  return g;
}

// March one ray through the volume: the first zero crossing from + to -, refined linearly.
// Returns the hit point and sets t (0 when nothing is hit).
float3 marchRay(const Volume& volume, float3 origin, float3 direction, float nearPlane,
                float farPlane, float step, float largeStep, float& tHit) {
  tHit = 0;
  const float3 invR = make_float3(1.0f / direction.x, 1.0f / direction.y, 1.0f / direction.z);
  const float3 tBottom = -1.0f * invR * origin;
  const float3 tTop = invR * (volume.dim - origin);
  const float3 tMin = fminf(tTop, tBottom);
  const float3 tMax = fmaxf(tTop, tBottom);
  const float largestTMin = fmaxf3(tMin);
  const float smallestTMax = fminf3(tMax);
  const float tNear = maxf(largestTMin, nearPlane);
  const float tFar = minf(smallestTMax, farPlane);
  if (!(tNear < tFar)) return make_float3(0, 0, 0);
  float t = tNear;
  float stepSize = largeStep;
  float fT = interpolate(volume, origin + direction * t);
  float fTT = 0;
  if (fT > 0) {
    for (; t < tFar; t += stepSize) {
      fTT = interpolate(volume, origin + direction * t);
      if (fTT < 0) break;
      if (fTT < 0.8f) stepSize = step;
      fT = fTT;
    }
    if (fTT < 0) {
      t = t + stepSize * fTT / (fT - fTT);
      tHit = t;
      return origin + direction * t;
    }
  }
  return make_float3(0, 0, 0);
}

inline uchar4 grey(std::uint8_t v) { return {v, v, v, 0}; }

Matrix4 scaledCamera(float4 k, int level) {
  const float s = 1.0f / (1 << level);
  return cameraMatrix(make_float4(k.x * s, k.y * s, k.z * s, k.w * s));
}

}  // namespace

void mm2metersKernel(float* out, uint2 outSize, const std::uint16_t* in, uint2 inSize) {
  const unsigned ratio = inSize.x / outSize.x;
  for (unsigned y = 0; y < outSize.y; ++y) {
    const std::uint16_t* row = in + static_cast<std::size_t>(y) * ratio * inSize.x;
    for (unsigned x = 0; x < outSize.x; ++x) {
      out[x + outSize.x * y] = row[x * ratio] / 1000.0f;
    }
  }
}

void bilateralFilterKernel(float* out, const float* in, uint2 size, const float* gaussian,
                           float eDelta, int radius) {
  const float minusInvTwoESq = -1.0f / (eDelta * eDelta * 2);  // the range kernel's exponent
  const int w = static_cast<int>(size.x), h = static_cast<int>(size.y);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int pos = x + y * w;
      const float center = in[pos];
      if (center == 0) {
        out[pos] = 0;
        continue;
      }
      float sum = 0.0f;
      float t = 0.0f;
      for (int i = -radius; i <= radius; ++i) {
        const int yy = std::clamp(y + i, 0, h - 1);
        for (int j = -radius; j <= radius; ++j) {
          const int xx = std::clamp(x + j, 0, w - 1);
          const float curPix = in[xx + yy * w];
          if (curPix > 0) {
            const float mod = (curPix - center) * (curPix - center);
            const float factor =
                gaussian[i + radius] * gaussian[j + radius] * std::exp(mod * minusInvTwoESq);
            t += factor * curPix;
            sum += factor;
          }
        }
      }
      out[pos] = t / sum;
    }
  }
}

void halfSampleRobustImageKernel(float* out, const float* in, uint2 inSize, float eDelta,
                                 int radius) {
  const unsigned outW = inSize.x / 2, outH = inSize.y / 2;
  const int w = static_cast<int>(inSize.x), h = static_cast<int>(inSize.y);
  for (unsigned y = 0; y < outH; ++y) {
    for (unsigned x = 0; x < outW; ++x) {
      const int cx = 2 * static_cast<int>(x), cy = 2 * static_cast<int>(y);
      const float mcenter = in[cx + cy * w];
      float sum = 0.0f;
      float t = 0.0f;
      for (int i = -radius + 1; i <= radius; ++i) {
        for (int j = -radius + 1; j <= radius; ++j) {
          const int xx = std::clamp(cx + j, 0, w - 1);
          const int yy = std::clamp(cy + i, 2, h - 1);
          const float current = in[xx + yy * w];
          if (std::fabs(current - mcenter) < eDelta) {
            sum += 1.0f;
            t += current;
          }
        }
      }
      out[x + y * outW] = t / sum;
    }
  }
}

void depth2vertexKernel(float3* vertex, const float* depth, uint2 size, const Matrix4& invK) {
  for (unsigned y = 0; y < size.y; ++y) {
    for (unsigned x = 0; x < size.x; ++x) {
      const unsigned pos = x + y * size.x;
      if (depth[pos] > 0) {
        vertex[pos] = depth[pos] * rotate(invK, make_float3(x, y, 1.f));
      } else {
        vertex[pos] = make_float3(0, 0, 0);
      }
    }
  }
}

void vertex2normalKernel(float3* normal, const float3* vertex, uint2 size) {
  for (unsigned y = 0; y < size.y; ++y) {
    for (unsigned x = 0; x < size.x; ++x) {
      const unsigned xl = x > 0 ? x - 1 : 0, xr = std::min(x + 1, size.x - 1);
      const unsigned yu = y > 0 ? y - 1 : 0, yd = std::min(y + 1, size.y - 1);
      const float3 left = vertex[xl + y * size.x];
      const float3 right = vertex[xr + y * size.x];
      const float3 up = vertex[x + yu * size.x];
      const float3 down = vertex[x + yd * size.x];
      if (left.z == 0 || right.z == 0 || up.z == 0 || down.z == 0) {
        normal[x + y * size.x].x = kInvalidNormal;
        continue;
      }
      const float3 dxv = right - left;
      const float3 dyv = down - up;
      normal[x + y * size.x] = normalize(cross(dyv, dxv));
    }
  }
}

void trackKernel(TrackData* output, const float3* inVertex, const float3* inNormal, uint2 inSize,
                 const float3* refVertex, const float3* refNormal, uint2 refSize,
                 const Matrix4& Ttrack, const Matrix4& view, float distThreshold,
                 float normalThreshold) {
  for (unsigned y = 0; y < inSize.y; ++y) {
    for (unsigned x = 0; x < inSize.x; ++x) {
      const unsigned pos = x + y * inSize.x;
      TrackData& row = output[x + y * refSize.x];
      if (inNormal[pos].x == kInvalidNormal) {
        row.result = -1;
        continue;
      }
      const float3 projectedVertex = Ttrack * inVertex[pos];
      const float3 projectedPos = view * projectedVertex;
      const float px = projectedPos.x / projectedPos.z + 0.5f;
      const float py = projectedPos.y / projectedPos.z + 0.5f;
      if (px < 0 || px > refSize.x - 1 || py < 0 || py > refSize.y - 1) {
        row.result = -2;
        continue;
      }
      const unsigned refPos = static_cast<unsigned>(px) + static_cast<unsigned>(py) * refSize.x;
      const float3 referenceNormal = refNormal[refPos];
      if (referenceNormal.x == kInvalidNormal) {
        row.result = -3;
        continue;
      }
      const float3 diff = refVertex[refPos] - projectedVertex;
      const float3 projectedNormal = rotate(Ttrack, inNormal[pos]);
      if (length(diff) > distThreshold) {
        row.result = -4;
        continue;
      }
      if (dot(projectedNormal, referenceNormal) < normalThreshold) {
        row.result = -5;
        continue;
      }
      row.result = 1;
      row.error = dot(referenceNormal, diff);
      row.J[0] = referenceNormal.x;
      row.J[1] = referenceNormal.y;
      row.J[2] = referenceNormal.z;
      const float3 c = cross(projectedVertex, referenceNormal);
      row.J[3] = c.x;
      row.J[4] = c.y;
      row.J[5] = c.z;
    }
  }
}

void reduceKernel(float* out, const TrackData* J, uint2 Jsize, uint2 size) {
  // Per-row partial sums in double keep the totals exact enough at 640x480.
  double sums[32];
  std::fill(sums, sums + 32, 0.0);
  for (unsigned y = 0; y < size.y; ++y) {
    float rowSums[32];
    std::fill(rowSums, rowSums + 32, 0.0f);
    for (unsigned x = 0; x < size.x; ++x) {
      const TrackData& row = J[x + y * Jsize.x];
      if (row.result < 1) {
        rowSums[29] += row.result == -4 ? 1 : 0;
        rowSums[30] += row.result == -5 ? 1 : 0;
        rowSums[31] += row.result > -4 ? 1 : 0;
        continue;
      }
      rowSums[0] += row.error * row.error;
      for (int i = 0; i < 6; ++i) rowSums[1 + i] += row.error * row.J[i];
      // The upper triangle of J^T J, row by row. Both loops have constant bounds, so the
      // compiler unrolls them and keeps the row's sums in registers.
      int k = 7;
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
          if (j < i) continue;
          rowSums[k] += row.J[i] * row.J[j];
          ++k;
        }
      }
      rowSums[28] += 1;
    }
    for (int i = 0; i < 32; ++i) sums[i] += rowSums[i];
  }
  for (int i = 0; i < 32; ++i) out[i] = static_cast<float>(sums[i]);
}

bool updatePoseKernel(Matrix4& pose, const float* output, float icpThreshold) {
  float x[6];
  solveNormalEquations(output, x);
  const Matrix4 delta = exponentialMap(x);
  pose = delta * pose;
  float norm = 0;
  for (int i = 0; i < 6; ++i) norm += x[i] * x[i];
  return std::sqrt(norm) < icpThreshold;
}

bool checkPoseKernel(Matrix4& pose, const Matrix4& oldPose, const float* output, uint2 imageSize,
                     float trackThreshold) {
  const float inliers = output[28];
  const float residual = inliers > 0 ? std::sqrt(output[0] / inliers) : 1e30f;
  if (residual > 2e-2f || inliers / (imageSize.x * imageSize.y) < trackThreshold) {
    pose = oldPose;
    return false;
  }
  return true;
}

void integrateKernel(Volume& vol, const float* depth, uint2 depthSize, const Matrix4& invTrack,
                     const Matrix4& K, float mu, float maxWeight) {
  const float3 delta = rotate(invTrack, make_float3(0, 0, vol.dim.z / vol.sizeZ));
  const float3 cameraDelta = rotate(K, delta);
  const float vx = vol.dim.x / vol.sizeXY.x, vy = vol.dim.y / vol.sizeXY.y,
              vz = vol.dim.z / vol.sizeZ;
  // Voxels are stored x fastest, then y, then z.
  const std::size_t row = vol.sizeXY.x, slice = row * vol.sizeXY.y;
  const float lastX = depthSize.x - 1.0f, lastY = depthSize.y - 1.0f;  // the image's last pixel
  for (unsigned y = 0; y < vol.sizeXY.y; ++y) {
    for (unsigned x = 0; x < vol.sizeXY.x; ++x) {
      float3 pos = invTrack * make_float3((x + 0.5f) * vx, (y + 0.5f) * vy, 0.5f * vz);
      float3 cameraX = K * pos;
      for (unsigned z = 0; z < vol.sizeZ; ++z, pos += delta, cameraX += cameraDelta) {
        if (pos.z < 0.0001f) continue;
        const float invZ = 1.0f / cameraX.z;
        const float px = cameraX.x * invZ + 0.5f;
        const float py = cameraX.y * invZ + 0.5f;
        if (px < 1 || px > lastX || py < 0 || py > lastY) continue;
        const float d = depth[static_cast<unsigned>(px) + static_cast<unsigned>(py) * depthSize.x];
        if (d == 0) continue;
        const float invPosZ = 1.0f / pos.z;
        const float ix = pos.x * invPosZ, iy = pos.y * invPosZ;
        const float diff = (d - cameraX.z) * std::sqrt(1 + ix * ix + iy * iy);
        if (diff > -mu) {
          const float sdf = minf(1.f, diff / mu);
          short2& voxel = vol.data[x + row * y - slice * z];
          const float tsdf = voxel.x * 1.0f;
          const float weight = voxel.y;
          const float updated = clampf((weight * tsdf + sdf) / (weight + 1), -1.f, 1.f);
          voxel.x = static_cast<std::int16_t>(updated * 32766.0f);
          voxel.y = static_cast<std::int16_t>(minf(weight + 1, maxWeight));
        }
      }
    }
  }
}

void raycastKernel(float3* vertex, float3* normal, uint2 inputSize, const Volume& volume,
                   const Matrix4& view, float nearPlane, float farPlane, float step,
                   float largeStep) {
  const float3 origin = translation(view);
  for (unsigned y = 0; y < inputSize.y; ++y) {
    for (unsigned x = 0; x < inputSize.x; ++x) {
      const unsigned pos = x + y * inputSize.x;
      const float3 direction = rotate(view, make_float3(x, y, 1.f));
      float t = 0;
      const float3 hit =
          marchRay(volume, origin, direction, nearPlane, farPlane, step, largeStep, t);
      if (t > 0) {
        vertex[pos] = hit;
        const float3 surfNorm = gradient(volume, hit);
        if (length(surfNorm) == 0) {
          normal[pos].x = kInvalidNormal;
        } else {
          normal[pos] = normalize(surfNorm);
        }
      } else {
        vertex[pos] = make_float3(0, 0, 0);
        normal[pos] = make_float3(kInvalidNormal, 0, 0);
      }
    }
  }
}

void renderDepthKernel(uchar4* out, const float* depth, uint2 depthSize, float nearPlane,
                       float farPlane) {
  const float rangeScale = 1.0f / (farPlane - nearPlane);
  for (unsigned y = 0; y < depthSize.y; ++y) {
    for (unsigned x = 0; x < depthSize.x; ++x) {
      const unsigned pos = x + y * depthSize.x;
      const float d = depth[pos];
      if (d < nearPlane) {
        out[pos] = grey(255);
        continue;
      }
      if (d > farPlane) {
        out[pos] = grey(0);
        continue;
      }
      // Hue from red (near) through green to blue (far).
      const float h = (d - nearPlane) * rangeScale * 4.0f;
      const int sector = std::min(3, static_cast<int>(h));
      const float f = h - sector;
      const std::uint8_t up = static_cast<std::uint8_t>(255 * f);
      const std::uint8_t down = static_cast<std::uint8_t>(255 * (1 - f));
      if (sector == 0)
        out[pos] = {255, up, 0, 0};
      else if (sector == 1)
        out[pos] = {down, 255, 0, 0};
      else if (sector == 2)
        out[pos] = {0, 255, up, 0};
      else
        out[pos] = {0, down, 255, 0};
    }
  }
}

void renderTrackKernel(uchar4* out, const TrackData* data, uint2 outSize) {
  for (unsigned y = 0; y < outSize.y; ++y) {
    for (unsigned x = 0; x < outSize.x; ++x) {
      const unsigned pos = x + outSize.x * y;
      switch (data[pos].result) {
        case 1:
          out[pos] = grey(128);
          break;
        case -1:
          out[pos] = grey(0);
          break;
        case -2:
          out[pos] = {255, 0, 0, 0};
          break;
        case -3:
          out[pos] = {0, 255, 0, 0};
          break;
        case -4:
          out[pos] = {0, 0, 255, 0};
          break;
        case -5:
          out[pos] = {255, 255, 0, 0};
          break;
        default:
          out[pos] = {255, 128, 128, 0};
          break;
      }
    }
  }
}

void renderVolumeKernel(uchar4* out, uint2 depthSize, const Volume& volume, const Matrix4& view,
                        float nearPlane, float farPlane, float step, float largeStep, float3 light,
                        float3 ambient) {
  const float3 origin = translation(view);
  for (unsigned y = 0; y < depthSize.y; ++y) {
    for (unsigned x = 0; x < depthSize.x; ++x) {
      const unsigned pos = x + y * depthSize.x;
      const float3 direction = rotate(view, make_float3(x, y, 1.f));
      float t = 0;
      const float3 hit =
          marchRay(volume, origin, direction, nearPlane, farPlane, step, largeStep, t);
      if (t > 0) {
        const float3 surfNorm = gradient(volume, hit);
        if (length(surfNorm) > 0) {
          const float3 diff = normalize(light - hit);
          const float dir = maxf(dot(normalize(surfNorm), diff), 0.f);
          const float3 col =
              make_float3(clampf(dir + ambient.x, 0.f, 1.f), clampf(dir + ambient.y, 0.f, 1.f),
                          clampf(dir + ambient.z, 0.f, 1.f)) *
              255.0f;
          out[pos] = {static_cast<std::uint8_t>(col.x), static_cast<std::uint8_t>(col.y),
                      static_cast<std::uint8_t>(col.z), 0};
        } else {
          out[pos] = grey(0);
        }
      } else {
        out[pos] = grey(0);
      }
    }
  }
}

// The per-frame algorithm (SLAMBench's Kfusion methods); pipeline.cpp times each call.

void KFusion::preprocessFrame(const std::uint16_t* depthMm) {
  timed("mm2meters",
        [&] { mm2metersKernel(rawDepth_.data(), computeSize_, depthMm, cfg_.inputSize); });
  timed("bilateralFilter", [&] {
    bilateralFilterKernel(scaledDepth_[0].data(), rawDepth_.data(), computeSize_, gaussian_.data(),
                          cfg_.eDelta, kBilateralRadius);
  });
}

bool KFusion::trackFrame(unsigned frame) {
  if (frame % cfg_.trackingRate != 0) return false;
  const int levels = static_cast<int>(cfg_.pyramid.size());
  for (int i = 1; i < levels; ++i) {
    const uint2 prev{computeSize_.x >> (i - 1), computeSize_.y >> (i - 1)};
    timed("halfSampleRobustImage", [&] {
      halfSampleRobustImageKernel(scaledDepth_[i].data(), scaledDepth_[i - 1].data(), prev,
                                  cfg_.eDelta * 3, 1);
    });
  }
  for (int i = 0; i < levels; ++i) {
    const uint2 size{computeSize_.x >> i, computeSize_.y >> i};
    const Matrix4 invK = inverseCameraMatrix(
        make_float4(k_.x / (1 << i), k_.y / (1 << i), k_.z / (1 << i), k_.w / (1 << i)));
    timed("depth2vertex",
          [&] { depth2vertexKernel(inputVertex_[i].data(), scaledDepth_[i].data(), size, invK); });
    timed("vertex2normal",
          [&] { vertex2normalKernel(inputNormal_[i].data(), inputVertex_[i].data(), size); });
  }
  const Matrix4 oldPose = pose_;
  const Matrix4 projectReference = scaledCamera(k_, 0) * inverseRigid(raycastPose_);
  for (int level = levels - 1; level >= 0; --level) {
    const uint2 size{computeSize_.x >> level, computeSize_.y >> level};
    for (int i = 0; i < cfg_.pyramid[level]; ++i) {
      timed("track", [&] {
        trackKernel(trackingResult_.data(), inputVertex_[level].data(), inputNormal_[level].data(),
                    size, vertex_.data(), normal_.data(), computeSize_, pose_, projectReference,
                    cfg_.distThreshold, cfg_.normalThreshold);
      });
      timed("reduce",
            [&] { reduceKernel(reduction_, trackingResult_.data(), computeSize_, size); });
      bool converged = false;
      timed("updatePose",
            [&] { converged = updatePoseKernel(pose_, reduction_, cfg_.icpThreshold); });
      if (converged) break;
    }
  }
  bool ok = false;
  timed("checkPose", [&] {
    ok = checkPoseKernel(pose_, oldPose, reduction_, computeSize_, cfg_.trackThreshold);
  });
  return ok;
}

bool KFusion::integrateFrame(unsigned frame, bool tracked) {
  // Tracked frames at the integration rate, and always the first four.
  if ((tracked && frame % cfg_.integrationRate == 0) || frame <= 3) {
    timed("integrate", [&] {
      integrateKernel(volume_, scaledDepth_[0].data(), computeSize_, inverseRigid(pose_),
                      scaledCamera(k_, 0), cfg_.mu, cfg_.maxWeight);
    });
    return true;
  }
  return false;
}

void KFusion::raycastFrame(unsigned frame) {
  // From frame 3 on: the model surface as seen from the current pose, tracking's reference.
  if (frame > 2) {
    raycastPose_ = pose_;
    timed("raycast", [&] {
      raycastKernel(vertex_.data(), normal_.data(), computeSize_, volume_,
                    raycastPose_ * inverseCameraMatrix(k_), cfg_.nearPlane, cfg_.farPlane, step_,
                    0.75f * cfg_.mu);
    });
  }
}

bool KFusion::renderFrame(unsigned frame) {
  if (frame % cfg_.renderingRate != 0) return false;
  timed("renderDepth", [&] {
    renderDepthKernel(depthRender_.data(), scaledDepth_[0].data(), computeSize_, cfg_.nearPlane,
                      cfg_.farPlane);
  });
  timed("renderTrack",
        [&] { renderTrackKernel(trackRender_.data(), trackingResult_.data(), computeSize_); });
  timed("renderVolume", [&] {
    renderVolumeKernel(volumeRender_.data(), computeSize_, volume_, pose_ * inverseCameraMatrix(k_),
                       cfg_.nearPlane, cfg_.farPlane * 2.0f, step_, 0.75f * cfg_.mu,
                       make_float3(1, 1, -1), make_float3(0.1f, 0.1f, 0.1f));
  });
  return true;
}

}  // namespace kfusion
