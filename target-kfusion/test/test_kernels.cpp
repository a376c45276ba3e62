#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kfusion/kernels.h"
#include "kfusion/pipeline.h"
#include "kfusion/reconstruction.h"
#include "kfusion/synth.h"

using namespace kfusion;

TEST(Kernels, Mm2MetersSubsamples) {
  std::vector<std::uint16_t> in(8 * 4);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<std::uint16_t>(1000 + i);
  std::vector<float> out(4 * 2);
  mm2metersKernel(out.data(), {4, 2}, in.data(), {8, 4});
  EXPECT_FLOAT_EQ(out[0], 1.000f);
  EXPECT_FLOAT_EQ(out[1], 1.002f);                            // in[2]
  EXPECT_FLOAT_EQ(out[4 + 3], (1000 + 2 * 8 + 6) / 1000.0f);  // in[x=6, y=2]
}

TEST(Kernels, BilateralKeepsConstantDepthAndHoles) {
  const uint2 size{16, 12};
  std::vector<float> in(16 * 12, 1.25f), out(16 * 12);
  in[5 + 5 * 16] = 0;  // a hole stays a hole and does not pull its neighbours
  float gaussian[5];
  for (int i = 0; i < 5; ++i) gaussian[i] = std::exp(-((i - 2) * (i - 2)) / (2 * 4.f * 4.f));
  bilateralFilterKernel(out.data(), in.data(), size, gaussian, 0.1f, 2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i == 5 + 5 * 16)
      EXPECT_EQ(out[i], 0.f);
    else
      EXPECT_NEAR(out[i], 1.25f, 1e-6) << i;
  }
}

TEST(Kernels, HalfSampleRejectsAnOutlier) {
  // 4x2 input: block 0 has an outlier beside its centre, block 1 has it at the centre.
  const float in[8] = {1.0f, 1.0f, 2.0f, 5.0f,  //
                       1.0f, 5.0f, 2.0f, 2.0f};
  float out[2];
  halfSampleRobustImageKernel(out, in, {4, 2}, 0.3f, 1);
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_FLOAT_EQ(out[1], 2.0f);
}

TEST(Kernels, VerticesAndNormalsOfAPlane) {
  const uint2 size{8, 6};
  const float4 k{10, 10, 3.5f, 2.5f};
  std::vector<float> depth(48, 2.0f);
  std::vector<float3> vertex(48), normal(48);
  depth2vertexKernel(vertex.data(), depth.data(), size, inverseCameraMatrix(k));
  EXPECT_NEAR(vertex[0].x, (0 - 3.5f) / 10 * 2, 1e-6);
  EXPECT_NEAR(vertex[0].y, (0 - 2.5f) / 10 * 2, 1e-6);
  EXPECT_NEAR(vertex[0].z, 2.0f, 1e-6);
  vertex2normalKernel(normal.data(), vertex.data(), size);
  for (const float3& n : normal) {
    EXPECT_NEAR(n.x, 0, 1e-6);
    EXPECT_NEAR(n.y, 0, 1e-6);
    EXPECT_NEAR(n.z, -1, 1e-6);  // towards the camera
  }
  depth[10] = 0;
  depth2vertexKernel(vertex.data(), depth.data(), size, inverseCameraMatrix(k));
  vertex2normalKernel(normal.data(), vertex.data(), size);
  EXPECT_EQ(normal[11].x, kInvalidNormal);  // a neighbour is missing
  EXPECT_EQ(normal[10 + 8].x, kInvalidNormal);
}

TEST(Kernels, ReduceMatchesABruteForceSum) {
  const uint2 size{20, 10};
  std::vector<TrackData> data(200);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (auto& d : data) {
    d.result = (rng() % 4 == 0) ? -static_cast<int>(1 + rng() % 5) : 1;
    d.error = u(rng);
    for (float& j : d.J) j = u(rng);
  }
  float out[32];
  reduceKernel(out, data.data(), size, size);
  double expect[32] = {};
  for (const auto& d : data) {
    if (d.result < 1) {
      expect[29] += d.result == -4;
      expect[30] += d.result == -5;
      expect[31] += d.result > -4;
      continue;
    }
    expect[0] += d.error * d.error;
    for (int i = 0; i < 6; ++i) expect[1 + i] += d.error * d.J[i];
    int k = 7;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) expect[k++] += d.J[i] * d.J[j];
    expect[28] += 1;
  }
  for (int i = 0; i < 32; ++i) EXPECT_NEAR(out[i], expect[i], 1e-4) << i;
}

TEST(Kernels, CheckPoseFallsBackWhenTooFewInliers) {
  Matrix4 pose = identity4(), old = identity4();
  pose.data[0].w = 0.3f;
  float sums[32] = {};
  sums[28] = 10;  // 10 inliers of 100 pixels, below the 15 % threshold
  EXPECT_FALSE(checkPoseKernel(pose, old, sums, {10, 10}, 0.15f));
  EXPECT_EQ(pose.data[0].w, 0.0f);
  pose.data[0].w = 0.3f;
  sums[28] = 80;
  sums[0] = 80 * 1e-6f;
  EXPECT_TRUE(checkPoseKernel(pose, old, sums, {10, 10}, 0.15f));
  EXPECT_EQ(pose.data[0].w, 0.3f);
}

TEST(Solve, NormalEquationsAndExponentialMap) {
  // C = diag(1..6) plus a coupling, b = C * x0.
  double C[6][6] = {};
  for (int i = 0; i < 6; ++i) C[i][i] = i + 1;
  C[0][1] = C[1][0] = 0.5;
  const double x0[6] = {0.1, -0.2, 0.3, 0.01, -0.02, 0.03};
  float sums[32] = {};
  for (int i = 0; i < 6; ++i) {
    double b = 0;
    for (int j = 0; j < 6; ++j) b += C[i][j] * x0[j];
    sums[1 + i] = static_cast<float>(b);
  }
  int k = 7;
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) sums[k++] = static_cast<float>(C[i][j]);
  float x[6];
  solveNormalEquations(sums, x);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(x[i], x0[i], 1e-5) << i;
  const float twist[6] = {0.1f, 0.2f, 0.3f, 0, 0, static_cast<float>(M_PI / 2)};
  const Matrix4 m = exponentialMap(twist);
  EXPECT_NEAR(m.data[0].x, 0, 1e-6);  // 90 degrees about z
  EXPECT_NEAR(m.data[1].x, 1, 1e-6);
  EXPECT_NEAR(m.data[2].w, 0.3f, 1e-6);
}

namespace {
// A camera at (1, 1, 0) of a 2 m volume (128^3) looking at a wall 1.5 m ahead, integrated 3 times.
const uint2 kWallImage{80, 60};
const float4 kWallCamera{60, 60, 39.5f, 29.5f};
Matrix4 wallPose() {
  Matrix4 pose = identity4();
  pose.data[0].w = 1;
  pose.data[1].w = 1;
  return pose;
}
Volume integratedWall() {
  Volume vol;
  vol.init(128, make_float3(2, 2, 2));
  std::vector<float> depth(kWallImage.x * kWallImage.y, 1.5f);
  for (int i = 0; i < 3; ++i) {
    integrateKernel(vol, depth.data(), kWallImage, inverseRigid(wallPose()),
                    cameraMatrix(kWallCamera), 0.1f, 100);
  }
  return vol;
}
}  // namespace

TEST(Kernels, IntegrateThenRaycastAPlane) {
  const Volume vol = integratedWall();
  const uint2 size = kWallImage;
  const float4 k = kWallCamera;
  const Matrix4 pose = wallPose();
  std::vector<float3> vertex(80 * 60), normal(80 * 60);
  raycastKernel(vertex.data(), normal.data(), size, vol, pose * inverseCameraMatrix(k), 0.4f, 4.0f,
                2.0f / 128, 0.075f);
  const float voxel = 2.0f / 128;
  for (unsigned y = 0; y < size.y; ++y) {
    for (unsigned x = 0; x < size.x; ++x) {
      const unsigned i = x + y * size.x;
      // At the frustum's edge, unobserved voxels beside the wall bend or miss it.
      if (x >= 4 && y >= 4 && x + 4 < size.x && y + 4 < size.y) {
        ASSERT_NEAR(vertex[i].z, 1.5f, voxel) << x << "," << y;
        ASSERT_NEAR(normal[i].z, -1.0f, 0.01f) << x << "," << y;
      }
    }
  }
}

TEST(Reconstruction, ZeroCrossingsOfAnIntegratedWallLieOnIt) {
  // The wall of IntegrateThenRaycastAPlane: every crossing is a point of the plane z = 1.5
  // (camera frame = volume frame shifted by (1, 1, 0)), placed to well under a voxel.
  const auto points = zeroCrossings(integratedWall(), 0.1);
  ASSERT_GT(points.size(), 1000u);
  std::size_t onWall = 0;
  for (const auto& p : points) onWall += std::fabs(p.z - 1.5) < 0.002;
  EXPECT_GT(onWall, points.size() * 9 / 10);
  // Nothing integrated, nothing to measure; a sign change no surface can make is a seam.
  Volume empty;
  empty.init(16, make_float3(1, 1, 1));
  EXPECT_TRUE(zeroCrossings(empty, 0.1).empty());
  empty.data[0] = {32766, 1};
  empty.data[1] = {-32766, 1};
  EXPECT_TRUE(zeroCrossings(empty, 0.1).empty());
  empty.data[1] = {-2000, 1};  // a step of 1.06: within the 1.25 a 1/16 m voxel allows at mu 0.1
  ASSERT_EQ(zeroCrossings(empty, 0.1).size(), 1u);
  EXPECT_NEAR(zeroCrossings(empty, 0.1)[0].x, (0.5 + 1 / 1.061) / 16, 1e-3);
}

TEST(Pipeline, IcpRecoversAKnownSmallMotion) {
  const Scene scene = Scene::load(KFUSION_DATA_DIR "/living-room.json");
  const PinholeCamera cam = iclCamera(160, 120);
  const CameraPose a = sequencePose("lr-kt1", 0);
  // b: 2 cm / -1 cm / 1.5 cm and 1.5 degrees about the vertical.
  CameraPose b = a;
  b.position = a.position + Vec3{0.02, -0.01, 0.015};
  const double th = 1.5 * M_PI / 180;
  b.rotation = {std::cos(th), 0, std::sin(th), 0, 1, 0, -std::sin(th), 0, std::cos(th)};
  auto depthMm = [&](const CameraPose& p) {
    const auto img = renderFrame(scene, cam, p, NoiseModel::None, 0, 0);
    std::vector<std::uint16_t> mm(img.depthMetres.size());
    for (std::size_t i = 0; i < mm.size(); ++i)
      mm[i] = static_cast<std::uint16_t>(std::lround(img.depthMetres[i] * 1000));
    return mm;
  };
  KFusionConfig cfg;
  cfg.inputSize = {160, 120};
  cfg.camera = {static_cast<float>(cam.fx), static_cast<float>(cam.fy), static_cast<float>(cam.cx),
                static_cast<float>(cam.cy)};
  cfg.volumeSize = make_float3(5, 5, 5);
  cfg.initialPoseFactor = make_float3(a.position.x / 5, a.position.y / 5, a.position.z / 5);
  KFusion kf(cfg);
  kf.setClock([] { return 0.0; });
  std::array<double, 6> t{};
  const auto first = depthMm(a);
  for (unsigned f = 0; f < 4; ++f) kf.processFrame(first.data(), f, t);
  const auto second = depthMm(b);
  const auto r = kf.processFrame(second.data(), 4, t);
  ASSERT_TRUE(r.tracked);
  const Matrix4& m = kf.pose();
  EXPECT_NEAR(m.data[0].w, b.position.x, 3e-3);
  EXPECT_NEAR(m.data[1].w, b.position.y, 3e-3);
  EXPECT_NEAR(m.data[2].w, b.position.z, 3e-3);
  EXPECT_NEAR(m.data[0].z, std::sin(th), 2e-3);  // R(0, 2)
  EXPECT_NEAR(m.data[2].x, -std::sin(th), 2e-3);
}
