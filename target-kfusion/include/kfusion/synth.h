// kfusion-synth's model: four ICL-NUIM-like living-room camera trajectories at 30 Hz, a pinhole
// camera and the Kinect-like noise of Handa et al. 2014 (after Barron & Malik).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kfusion/ate.h"
#include "kfusion/image_io.h"
#include "kfusion/scene.h"

namespace kfusion {

struct SequenceInfo {
  std::string name;
  int frames;  // full length
  std::string description;
};

const std::vector<SequenceInfo>& syntheticSequences();
// Throws std::runtime_error listing the known names when `name` is not one.
const SequenceInfo& findSequence(const std::string& name);

constexpr double kFrameRate = 30.0;

// Camera-to-world pose; the camera looks along +z with y down and x right.
struct CameraPose {
  Vec3 position;
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major; columns = camera axes
};

// The pose of `sequence` at frame `frame` (time frame / 30 s). Frame 0 of every sequence has
// the identity rotation, so the world frame is the KinectFusion volume frame.
CameraPose sequencePose(const std::string& sequence, int frame);
double trajectoryLength(const std::string& sequence, int frames);  // metres

struct PinholeCamera {
  unsigned width = 640, height = 480;
  double fx = 481.2, fy = 480.0, cx = 319.5, cy = 239.5;
};

// ICL-NUIM's camera (640x480, fx 481.2, fy 480) resampled to width x height: focal lengths scale
// with the size, the principal point stays at the image centre.
PinholeCamera iclCamera(unsigned width, unsigned height);

enum class NoiseModel { None, Kinect };

struct FrameImages {
  std::vector<float> depthMetres;  // 0 = missing
  RgbImage rgb;
};

// Ray casts one frame. With NoiseModel::Kinect the noise comes from (seed, frame) alone, so
// any prefix of a sequence is identical whatever its length.
FrameImages renderFrame(const Scene& scene, const PinholeCamera& camera, const CameraPose& pose,
                        NoiseModel noise, std::uint64_t seed, int frame);

// The quantised disparity model of ICL-NUIM's noise: z' from z (metres) and a standard
// normal sample n.
double kinectQuantisedDepth(double z, double n);

DepthImage16 toDepthPng(const std::vector<float>& depthMetres, unsigned w, unsigned h,
                        double unitsPerMetre);

}  // namespace kfusion
