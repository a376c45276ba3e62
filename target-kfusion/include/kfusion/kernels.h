// The 14 KinectFusion kernels (Newcombe et al. 2011, as SLAMBench 1 runs them), sequential.
// They are defined in src/kernels.cpp, the one translation unit that kfgi mutates; everything
// they need is declared here so that file includes nothing else of the target.
#pragma once

#include <cstdint>
#include <vector>

#include "kfusion/math.h"

namespace kfusion {

// A normal whose x is kInvalidNormal marks a pixel without a valid normal.
constexpr float kInvalidNormal = -2.0f;

struct short2 {
  std::int16_t x, y;  // x: tsdf * 32766, y: weight
};

// A TSDF volume of size.x * size.y * size.z voxels over dim metres, x fastest.
struct Volume {
  uint2 sizeXY{0, 0};
  unsigned sizeZ = 0;
  float3 dim{0, 0, 0};
  std::vector<short2> data;

  void init(unsigned resolution, float3 dimensions);
  void reset();  // tsdf 1, weight 0
};

// One pixel's ICP result: result 1 = inlier; -1 no input normal, -2 projects outside the
// reference, -3 no reference normal, -4 too far, -5 normals disagree.
struct TrackData {
  int result;
  float error;
  float J[6];
};

// Preprocessing.
void mm2metersKernel(float* out, uint2 outSize, const std::uint16_t* in, uint2 inSize);
void bilateralFilterKernel(float* out, const float* in, uint2 size, const float* gaussian,
                           float eDelta, int radius);
// Tracking.
void halfSampleRobustImageKernel(float* out, const float* in, uint2 inSize, float eDelta,
                                 int radius);
void depth2vertexKernel(float3* vertex, const float* depth, uint2 size, const Matrix4& invK);
void vertex2normalKernel(float3* normal, const float3* vertex, uint2 size);
void trackKernel(TrackData* output, const float3* inVertex, const float3* inNormal, uint2 inSize,
                 const float3* refVertex, const float3* refNormal, uint2 refSize,
                 const Matrix4& Ttrack, const Matrix4& view, float distThreshold,
                 float normalThreshold);
// Sums of the normal equations into out[32]: [0] error^2, [1..6] J^T e, [7..27] upper
// triangle of J^T J, [28] inliers, [29] too far, [30] wrong normal, [31] other failures.
void reduceKernel(float* out, const TrackData* J, uint2 Jsize, uint2 size);
bool updatePoseKernel(Matrix4& pose, const float* output, float icpThreshold);
bool checkPoseKernel(Matrix4& pose, const Matrix4& oldPose, const float* output, uint2 imageSize,
                     float trackThreshold);
// Integration.
void integrateKernel(Volume& vol, const float* depth, uint2 depthSize, const Matrix4& invTrack,
                     const Matrix4& K, float mu, float maxWeight);
// Raycasting.
void raycastKernel(float3* vertex, float3* normal, uint2 inputSize, const Volume& volume,
                   const Matrix4& view, float nearPlane, float farPlane, float step,
                   float largeStep);
// Rendering.
void renderDepthKernel(uchar4* out, const float* depth, uint2 depthSize, float nearPlane,
                       float farPlane);
void renderTrackKernel(uchar4* out, const TrackData* data, uint2 outSize);
void renderVolumeKernel(uchar4* out, uint2 depthSize, const Volume& volume, const Matrix4& view,
                        float nearPlane, float farPlane, float step, float largeStep, float3 light,
                        float3 ambient);

// Outside the mutated file (src/solve.cpp): the 6x6 solve of the normal equations and the
// exponential map of a twist (v, w) to a rigid transform.
void solveNormalEquations(const float* sums28, float x[6]);
Matrix4 exponentialMap(const float x[6]);

}  // namespace kfusion
