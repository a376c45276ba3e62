// kfusion-ate: absolute trajectory error of any two TUM-format trajectories, as TUM's
// evaluate_ate.py.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "kfusion/ate.h"

int main(int argc, char** argv) try {
  CLI::App app{
      "kfusion-ate: absolute trajectory error between a ground truth and an estimated trajectory\n"
      "(TUM format 'timestamp tx ty tz qx qy qz qw'), with the semantics of TUM's evaluate_ate.py:\n"
      "greedy timestamp association, Horn alignment (rotation + translation), errors in metres."};
  std::string gtPath, estPath;
  double maxDiff = 0.02, offset = 0.0, scale = 1.0;
  bool json = false;
  app.add_option("GROUNDTRUTH", gtPath, "ground-truth trajectory")->required();
  app.add_option("ESTIMATE", estPath, "estimated trajectory")->required();
  app.add_option("--max-diff", maxDiff, "largest time difference of an associated pair (s)")
      ->capture_default_str();
  app.add_option("--offset", offset, "time offset added to the estimate's stamps (s)")
      ->capture_default_str();
  app.add_option("--scale", scale, "scaling factor applied to the estimate")->capture_default_str();
  auto finite = [&](const char* name, double v, bool positive) {
    if (!std::isfinite(v) || (positive && !(v > 0))) {
      throw CLI::ValidationError(name, std::to_string(v) + ": must be a finite number" +
                                           (positive ? std::string(" above 0") : std::string()));
    }
  };
  app.add_flag("--json", json, "print the result as one JSON object");
  try {
    app.parse(argc, argv);
    finite("--max-diff", maxDiff, true);
    finite("--offset", offset, false);
    finite("--scale", scale, true);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kfusion-ate: " << e.what() << " (see kfusion-ate --help)\n";
    return 2;
  }
  const auto gt = kfusion::readTumTrajectory(gtPath);
  const auto est = kfusion::readTumTrajectory(estPath);
  const auto r = kfusion::absoluteTrajectoryError(gt, est, offset, maxDiff, scale);
  if (!std::isfinite(r.rmse))
    throw std::runtime_error("the error is not finite (degenerate trajectories)");
  if (json) {
    std::printf(
        "{\"compared_pose_pairs\": %zu, \"rmse\": %.9g, \"mean\": %.9g, \"median\": %.9g, "
        "\"std\": %.9g, \"min\": %.9g, \"max\": %.9g}\n",
        r.pairs, r.rmse, r.mean, r.median, r.std, r.min, r.max);
  } else {
    std::printf("compared_pose_pairs %zu pairs\n", r.pairs);
    std::printf("absolute_translational_error.rmse %f m\n", r.rmse);
    std::printf("absolute_translational_error.mean %f m\n", r.mean);
    std::printf("absolute_translational_error.median %f m\n", r.median);
    std::printf("absolute_translational_error.std %f m\n", r.std);
    std::printf("absolute_translational_error.min %f m\n", r.min);
    std::printf("absolute_translational_error.max %f m\n", r.max);
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "kfusion-ate: " << e.what() << "\n";
  return 1;
}
