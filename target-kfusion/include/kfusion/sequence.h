// Depth input of kfusion-bench: an ICL-NUIM/TUM folder (depth.txt + 16-bit PNGs) or a
// SLAMBench 1 `.raw` file. Depth comes out in millimetres, as SLAMBench's kernels take it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kfusion/image_io.h"

namespace kfusion {

// What a camera.yaml beside the input (as kfusion-synth writes it) says.
struct CameraFile {
  std::optional<double> fx, fy, cx, cy, depthScale, volumeSize;
  std::optional<std::array<double, 3>> initialPoseFactor;
  std::string sequence;
  std::string scene;  // the analytic scene the sequence was rendered from (kfusion-synth), if any
};
// Throws naming the file and key on malformed content.
CameraFile readCameraFile(const std::string& path);

class DepthSequence {
 public:
  virtual ~DepthSequence() = default;
  virtual std::size_t frames() const = 0;
  virtual unsigned width() const = 0;
  virtual unsigned height() const = 0;
  virtual double stamp(std::size_t frame) const = 0;
  // Depth of one frame in millimetres; throws naming the file on any problem.
  virtual void read(std::size_t frame, std::vector<std::uint16_t>& mm) = 0;
  // The ground truth found beside the input, or "".
  virtual std::string groundTruthBeside() const = 0;
  virtual std::string name() const = 0;
};

// `path`: a folder with depth.txt, or a .raw file. `depthScale`: PNG units per metre.
std::unique_ptr<DepthSequence> openDepthSequence(const std::string& path, double depthScale);

}  // namespace kfusion
