// TUM trajectories: any file gives poses or a std::runtime_error, and the ATE of the poses
// against themselves is computed or refused (too few matches), never a crash.
#include <cstdint>
#include <stdexcept>

#include "fuzz_input.h"
#include "kfusion/ate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto poses = kfusion::readTumTrajectory(fuzz::asFile(data, size, "trajectory.txt"));
    kfusion::absoluteTrajectoryError(poses, poses, 0.0, 0.02, 1.0);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
