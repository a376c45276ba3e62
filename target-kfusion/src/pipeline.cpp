#include "kfusion/pipeline.h"

#include <cmath>
#include <stdexcept>

namespace kfusion {

namespace {
Matrix4 scaledCamera(float4 k, int level) {
  const float s = 1.0f / (1 << level);
  return cameraMatrix(make_float4(k.x * s, k.y * s, k.z * s, k.w * s));
}
}  // namespace

KFusion::KFusion(const KFusionConfig& c) : cfg_(c) {
  if (c.computeSizeRatio == 0 || c.inputSize.x % c.computeSizeRatio || c.inputSize.y % c.computeSizeRatio) {
    throw std::runtime_error("compute-size ratio " + std::to_string(c.computeSizeRatio) +
                             " does not divide the input size " + std::to_string(c.inputSize.x) +
                             "x" + std::to_string(c.inputSize.y));
  }
  if (c.pyramid.empty()) throw std::runtime_error("the pyramid needs at least one level");
  computeSize_ = {c.inputSize.x / c.computeSizeRatio, c.inputSize.y / c.computeSizeRatio};
  const float r = static_cast<float>(c.computeSizeRatio);
  k_ = {c.camera.x / r, c.camera.y / r, c.camera.z / r, c.camera.w / r};
  pose_ = identity4();
  pose_.data[0].w = c.initialPoseFactor.x * c.volumeSize.x;
  pose_.data[1].w = c.initialPoseFactor.y * c.volumeSize.y;
  pose_.data[2].w = c.initialPoseFactor.z * c.volumeSize.z;
  raycastPose_ = pose_;
  volume_.init(c.volumeResolution, c.volumeSize);

  const std::size_t n = static_cast<std::size_t>(computeSize_.x) * computeSize_.y;
  rawDepth_.assign(n, 0);
  gaussian_.resize(2 * c.bilateralRadius + 1);
  for (int i = 0; i < static_cast<int>(gaussian_.size()); ++i) {
    const int x = i - c.bilateralRadius;
    gaussian_[i] = std::exp(-(x * x) / (2 * c.bilateralDelta * c.bilateralDelta));
  }
  const std::size_t levels = c.pyramid.size();
  scaledDepth_.resize(levels);
  inputVertex_.resize(levels);
  inputNormal_.resize(levels);
  for (std::size_t i = 0; i < levels; ++i) {
    const std::size_t m = n >> (2 * i);
    scaledDepth_[i].assign(m, 0);
    inputVertex_[i].assign(m, {0, 0, 0});
    inputNormal_[i].assign(m, {0, 0, 0});
  }
  vertex_.assign(n, {0, 0, 0});
  normal_.assign(n, {kInvalidNormal, 0, 0});
  trackingResult_.assign(n, TrackData{});
  depthRender_.assign(n, {0, 0, 0, 0});
  trackRender_.assign(n, {0, 0, 0, 0});
  volumeRender_.assign(n, {0, 0, 0, 0});
}

void KFusion::setKernelTimer(const Clock& clock, std::vector<std::pair<std::string, double>>* sink) {
  kernelClock_ = clock;
  kernelSink_ = sink;
}

void KFusion::timed(const char* kernel, const std::function<void()>& call) {
  if (!kernelSink_) {
    call();
    return;
  }
  const double t0 = kernelClock_();
  call();
  const double dt = kernelClock_() - t0;
  for (auto& [name, seconds] : *kernelSink_) {
    if (name == kernel) {
      seconds += dt;
      return;
    }
  }
  kernelSink_->emplace_back(kernel, dt);
}

bool KFusion::tracking(unsigned frame) {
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
    const Matrix4 invK = inverseCameraMatrix(make_float4(k_.x / (1 << i), k_.y / (1 << i),
                                                         k_.z / (1 << i), k_.w / (1 << i)));
    timed("depth2vertex", [&] {
      depth2vertexKernel(inputVertex_[i].data(), scaledDepth_[i].data(), size, invK);
    });
    timed("vertex2normal", [&] {
      vertex2normalKernel(inputNormal_[i].data(), inputVertex_[i].data(), size);
    });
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
      timed("reduce", [&] { reduceKernel(reduction_, trackingResult_.data(), computeSize_, size); });
      bool converged = false;
      timed("updatePose", [&] { converged = updatePoseKernel(pose_, reduction_, cfg_.icpThreshold); });
      if (converged) break;
    }
  }
  bool ok = false;
  timed("checkPose", [&] {
    ok = checkPoseKernel(pose_, oldPose, reduction_, computeSize_, cfg_.trackThreshold);
  });
  return ok;
}

KFusion::FrameResult KFusion::processFrame(const std::uint16_t* depthMm, unsigned frame,
                                           std::array<double, 6>& seconds) {
  FrameResult r;
  double t0 = clock_();
  // Preprocessing.
  timed("mm2meters", [&] { mm2metersKernel(rawDepth_.data(), computeSize_, depthMm, cfg_.inputSize); });
  timed("bilateralFilter", [&] {
    bilateralFilterKernel(scaledDepth_[0].data(), rawDepth_.data(), computeSize_, gaussian_.data(),
                          cfg_.eDelta, cfg_.bilateralRadius);
  });
  double t1 = clock_();
  seconds[kPreprocessing] += t1 - t0;
  // Tracking.
  r.tracked = tracking(frame);
  double t2 = clock_();
  seconds[kTracking] += t2 - t1;
  // Integration: tracked frames at the integration rate, and always the first four.
  if ((r.tracked && frame % cfg_.integrationRate == 0) || frame <= 3) {
    timed("integrate", [&] {
      integrateKernel(volume_, scaledDepth_[0].data(), computeSize_, inverseRigid(pose_),
                      scaledCamera(k_, 0), cfg_.mu, cfg_.maxWeight);
    });
    r.integrated = true;
  }
  double t3 = clock_();
  seconds[kIntegration] += t3 - t2;
  // Raycasting: from frame 3 on, the model surface as seen from the current pose.
  const float step = std::fmin(cfg_.volumeSize.x, std::fmin(cfg_.volumeSize.y, cfg_.volumeSize.z)) /
                     cfg_.volumeResolution;
  if (frame > 2) {
    raycastPose_ = pose_;
    timed("raycast", [&] {
      raycastKernel(vertex_.data(), normal_.data(), computeSize_, volume_,
                    raycastPose_ * inverseCameraMatrix(k_), cfg_.nearPlane, cfg_.farPlane, step,
                    0.75f * cfg_.mu);
    });
  }
  double t4 = clock_();
  seconds[kRaycasting] += t4 - t3;
  // Rendering.
  if (frame % cfg_.renderingRate == 0) {
    timed("renderDepth", [&] {
      renderDepthKernel(depthRender_.data(), scaledDepth_[0].data(), computeSize_, cfg_.nearPlane,
                        cfg_.farPlane);
    });
    timed("renderTrack", [&] { renderTrackKernel(trackRender_.data(), trackingResult_.data(), computeSize_); });
    timed("renderVolume", [&] {
      renderVolumeKernel(volumeRender_.data(), computeSize_, volume_, pose_ * inverseCameraMatrix(k_),
                         cfg_.nearPlane, cfg_.farPlane * 2.0f, step, 0.75f * cfg_.mu,
                         make_float3(1, 1, -1), make_float3(0.1f, 0.1f, 0.1f));
    });
    r.rendered = true;
  }
  seconds[kRendering] += clock_() - t4;
  return r;
}

}  // namespace kfusion
