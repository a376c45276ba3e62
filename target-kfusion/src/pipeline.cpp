#include "kfusion/pipeline.h"

#include <cmath>
#include <stdexcept>

namespace kfusion {

KFusion::KFusion(const KFusionConfig& c) : cfg_(c) {
  if (c.computeSizeRatio == 0 || c.inputSize.x % c.computeSizeRatio ||
      c.inputSize.y % c.computeSizeRatio) {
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
  // The ray-marching step: one voxel of the smallest volume side.
  step_ = std::fmin(c.volumeSize.x, std::fmin(c.volumeSize.y, c.volumeSize.z)) / c.volumeResolution;

  const std::size_t n = static_cast<std::size_t>(computeSize_.x) * computeSize_.y;
  rawDepth_.assign(n, 0);
  gaussian_.resize(2 * kBilateralRadius + 1);
  for (int i = 0; i < static_cast<int>(gaussian_.size()); ++i) {
    const int x = i - kBilateralRadius;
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

void KFusion::setKernelTimer(const Clock& clock,
                             std::vector<std::pair<std::string, double>>* sink) {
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

KFusion::FrameResult KFusion::processFrame(const std::uint16_t* depthMm, unsigned frame,
                                           std::array<double, 6>& seconds) {
  // The clock readings stay here, out of the mutated file: an edit can change what a pipeline
  // does, never how it is timed.
  FrameResult r;
  const double t0 = clock_();
  preprocessFrame(depthMm);
  const double t1 = clock_();
  seconds[kPreprocessing] += t1 - t0;
  r.tracked = trackFrame(frame);
  const double t2 = clock_();
  seconds[kTracking] += t2 - t1;
  r.integrated = integrateFrame(frame, r.tracked);
  const double t3 = clock_();
  seconds[kIntegration] += t3 - t2;
  raycastFrame(frame);
  const double t4 = clock_();
  seconds[kRaycasting] += t4 - t3;
  r.rendered = renderFrame(frame);
  seconds[kRendering] += clock_() - t4;
  return r;
}

}  // namespace kfusion
