// The per-frame driver: SLAMBench 1's order of pipelines and its rules (integration rate,
// rendering rate, the first frames always integrated, raycast from frame 3, pose check and
// fallback). processFrame is here; the per-frame algorithm it times is in kernels.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kfusion/kernels.h"

namespace kfusion {

struct KFusionConfig {
  uint2 inputSize{640, 480};
  unsigned computeSizeRatio = 1;               // -c
  unsigned volumeResolution = 256;             // -v
  float3 volumeSize{2.f, 2.f, 2.f};            // -s
  float3 initialPoseFactor{0.5f, 0.5f, 0.f};   // -p
  float mu = 0.1f;                             // -m
  float icpThreshold = 1e-5f;                  // -l
  std::vector<int> pyramid{10, 5, 4};          // -y, finest level first
  unsigned integrationRate = 2;                // -r
  unsigned trackingRate = 1;                   // -t
  unsigned renderingRate = 4;                  // -z
  float4 camera{481.2f, 480.f, 320.f, 240.f};  // -k: fx fy cx cy at input resolution, fy > 0
  // SLAMBench's constants (the bilateral filter's radius is kBilateralRadius).
  float bilateralDelta = 4.0f;
  float eDelta = 0.1f;
  float distThreshold = 0.1f;
  float normalThreshold = 0.8f;
  float trackThreshold = 0.15f;
  float maxWeight = 100.f;
  float nearPlane = 0.4f;
  float farPlane = 4.0f;
};

// The names of the six pipelines, in the order of the SLAMBench log.
// SLAMBench's bilateral filter radius, a compile-time constant as in SLAMBench: the filter's
// 5x5 window is then unrolled.
inline constexpr int kBilateralRadius = 2;

inline const std::array<const char*, 6> kPipelines = {"acquisition", "preprocessing", "tracking",
                                                      "integration", "raycasting",    "rendering"};
enum Pipeline { kAcquisition, kPreprocessing, kTracking, kIntegration, kRaycasting, kRendering };

// Times every kernel call when asked (kernel name -> seconds); the driver is not mutated.
using Clock = std::function<double()>;

class KFusion {
 public:
  explicit KFusion(const KFusionConfig& config);

  uint2 computeSize() const { return computeSize_; }
  // One frame of depth in millimetres at the input size; returns {tracked, integrated} and
  // adds each pipeline's time to `pipelineSeconds` (preprocessing..rendering).
  struct FrameResult {
    bool tracked = false, integrated = false, rendered = false;
  };
  FrameResult processFrame(const std::uint16_t* depthMm, unsigned frame,
                           std::array<double, 6>& pipelineSeconds);

  const Matrix4& pose() const { return pose_; }
  void setKernelTimer(const Clock& clock, std::vector<std::pair<std::string, double>>* sink);

  // The three rendered images of the last rendered frame (RGBA, compute size).
  const std::vector<uchar4>& depthRender() const { return depthRender_; }
  const std::vector<uchar4>& trackRender() const { return trackRender_; }
  const std::vector<uchar4>& volumeRender() const { return volumeRender_; }
  const Volume& volume() const { return volume_; }

  void setClock(const Clock& clock) { clock_ = clock; }

 private:
  // One frame's pipelines, in the mutated translation unit (kernels.cpp, as SLAMBench's
  // kernels.cpp holds its Kfusion methods): the order of the kernels, the ICP loops, the
  // integration and rendering rules. processFrame times them from pipeline.cpp.
  void preprocessFrame(const std::uint16_t* depthMm);
  bool trackFrame(unsigned frame);                    // the pose check's verdict
  bool integrateFrame(unsigned frame, bool tracked);  // whether the volume was updated
  void raycastFrame(unsigned frame);
  bool renderFrame(unsigned frame);  // whether the images were rendered
  // Times one kernel call when a kernel timer is set (not mutated).
  void timed(const char* kernel, const std::function<void()>& call);

  KFusionConfig cfg_;
  uint2 computeSize_;
  float4 k_;        // intrinsics at compute size
  float step_ = 0;  // ray-marching step (one voxel)
  Matrix4 pose_, raycastPose_;
  Volume volume_;
  std::vector<float> rawDepth_, gaussian_;
  // The filtered depth pyramid; level 0 is the frame's filtered depth at compute size.
  std::vector<std::vector<float>> scaledDepth_;
  std::vector<std::vector<float3>> inputVertex_, inputNormal_;
  std::vector<float3> vertex_, normal_;
  std::vector<TrackData> trackingResult_;
  float reduction_[32] = {};
  std::vector<uchar4> depthRender_, trackRender_, volumeRender_;
  Clock clock_;
  Clock kernelClock_;
  std::vector<std::pair<std::string, double>>* kernelSink_ = nullptr;
};

}  // namespace kfusion
