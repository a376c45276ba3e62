#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "kfusion/ate.h"

using kfusion::StampedPose;

namespace {
std::array<double, 3> rotateZ(double angle, std::array<double, 3> p) {
  return {std::cos(angle) * p[0] - std::sin(angle) * p[1],
          std::sin(angle) * p[0] + std::cos(angle) * p[1], p[2]};
}
}  // namespace

TEST(Ate, HornRecoversKnownRigidMotionExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<std::array<double, 3>> model, data;
  for (int i = 0; i < 50; ++i) {
    model.push_back({u(rng), u(rng), u(rng)});
    auto r = rotateZ(0.7, model.back());
    data.push_back({r[0] + 1.5, r[1] - 0.25, r[2] + 3.0});
  }
  const auto res = kfusion::alignAndMeasure(model, data);
  EXPECT_LT(res.rmse, 1e-9);
  EXPECT_NEAR(res.rotation[0], std::cos(0.7), 1e-9);
  EXPECT_NEAR(res.rotation[3], std::sin(0.7), 1e-9);
  EXPECT_NEAR(res.translation[0], 1.5, 1e-9);
  EXPECT_NEAR(res.translation[1], -0.25, 1e-9);
  EXPECT_NEAR(res.translation[2], 3.0, 1e-9);
}

TEST(Ate, RmseOfKnownOffsetsAfterAlignment) {
  // Four points on a square; two of them pushed out of the plane by +d and two by -d.
  // The best alignment cannot remove that, every residual is d.
  const double d = 0.03;
  std::vector<std::array<double, 3>> model = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<std::array<double, 3>> data = {{0, 0, d}, {1, 0, -d}, {1, 1, d}, {0, 1, -d}};
  const auto res = kfusion::alignAndMeasure(model, data);
  EXPECT_NEAR(res.rmse, d, 1e-9);
  EXPECT_NEAR(res.mean, d, 1e-9);
  EXPECT_NEAR(res.max, d, 1e-9);
  EXPECT_NEAR(res.std, 0, 1e-6);
}

TEST(Ate, AssociationIsGreedyAndOneToOne) {
  std::vector<StampedPose> a(3), b(3);
  a[0].stamp = 1.00;
  a[1].stamp = 1.01;
  a[2].stamp = 2.0;
  b[0].stamp = 1.004;
  b[1].stamp = 1.5;
  b[2].stamp = 2.019;
  const auto m = kfusion::associate(a, b, 0.0, 0.02);
  ASSERT_EQ(m.size(), 2u);
  // 1.004 is nearer to 1.00 (0.004) than to 1.01 (0.006): 1.01 stays unmatched.
  EXPECT_EQ(m[0].first, 0u);
  EXPECT_EQ(m[0].second, 0u);
  EXPECT_EQ(m[1].first, 2u);
  EXPECT_EQ(m[1].second, 2u);
}

TEST(Ate, ReaderSortsAndNamesBadLines) {
  // In a folder of its own: the test must not write over files where it is run from.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("kfusion-test-ate-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string traj = (dir / "traj.txt").string(), bad = (dir / "bad.txt").string();
  {
    std::ofstream f(traj);
    f << "# c\n\n2 1 1 1 0 0 0 1\n1,0,0,0\n";
  }
  const auto t = kfusion::readTumTrajectory(traj);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1);
  EXPECT_EQ(t[1].t[0], 1);
  {
    std::ofstream f(bad);
    f << "1 0 0 0\n2 0 0\n";
  }
  try {
    kfusion::readTumTrajectory(bad);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:2:"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Ate, LargeFilesAssociateQuickly) {
  std::vector<StampedPose> gt(20000), est(20000);
  for (int i = 0; i < 20000; ++i) {
    gt[i].stamp = i / 30.0;
    gt[i].t = {std::sin(i * 0.01), std::cos(i * 0.01), i * 1e-4};
    est[i] = gt[i];
    est[i].stamp += 0.001;
  }
  const auto r = kfusion::absoluteTrajectoryError(gt, est);
  EXPECT_EQ(r.pairs, 20000u);
  EXPECT_LT(r.rmse, 1e-9);
}
