// Trajectories in TUM format and the absolute trajectory error, with the semantics of the
// TUM RGB-D benchmark's evaluate_ate.py: greedy timestamp association, Horn (rotation +
// translation) alignment, statistics of the position residuals in metres.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace kfusion {

struct StampedPose {
  double stamp = 0;
  std::array<double, 3> t{};            // tx ty tz
  std::array<double, 4> q{0, 0, 0, 1};  // qx qy qz qw
};

// Unit quaternion (qx, qy, qz, qw), qw >= 0, of a row-major rotation matrix.
std::array<double, 4> quaternionFromRotation(const std::array<double, 9>& rotation);
// The row-major rotation of a pose's quaternion (normalised; identity for a zero quaternion).
std::array<double, 9> rotationOf(const StampedPose& pose);

// Reads "timestamp tx ty tz [qx qy qz qw]" lines; '#' comments, blank lines, commas and tabs
// are accepted; lines may be unsorted (the result is sorted by time; a repeated stamp keeps
// the last line, as a Python dict would). Throws std::runtime_error naming file:line.
std::vector<StampedPose> readTumTrajectory(const std::string& path);
void writeTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses);

// Pairs (index in first, index in second) with |a - (b + offset)| < maxDifference, chosen
// greedily by smallest difference, each pose used at most once, sorted by first's time.
std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<StampedPose>& first,
                                                           const std::vector<StampedPose>& second,
                                                           double offset, double maxDifference);

struct AteResult {
  std::size_t pairs = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, estimate -> truth
  std::array<double, 3> translation{};
};

// Horn alignment of `model` onto `data` (rotation + translation, no scale), residual stats.
AteResult alignAndMeasure(const std::vector<std::array<double, 3>>& model,
                          const std::vector<std::array<double, 3>>& data);

// evaluate_ate.py: ground truth first, estimate second; scale multiplies the estimate.
AteResult absoluteTrajectoryError(const std::vector<StampedPose>& groundTruth,
                                  const std::vector<StampedPose>& estimate, double offset = 0.0,
                                  double maxDifference = 0.02, double scale = 1.0);

// SLAMBench's own measure: no rotation alignment; both trajectories are expressed relative to
// their first associated pose, then the mean and max position error.
struct UnalignedError {
  std::size_t pairs = 0;
  double mean = 0, max = 0;
};
UnalignedError unalignedError(const std::vector<StampedPose>& groundTruth,
                              const std::vector<StampedPose>& estimate,
                              double maxDifference = 0.02);

}  // namespace kfusion
