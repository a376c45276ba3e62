#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "kfusion/image_io.h"
#include "kfusion/synth.h"

using namespace kfusion;

namespace {
Primitive box(Vec3 lo, Vec3 hi, double yaw = 0) {
  Primitive p;
  p.type = PrimitiveType::Box;
  p.lo = lo;
  p.hi = hi;
  p.yaw = yaw;
  p.yawCos = std::cos(yaw);
  p.yawSin = std::sin(yaw);
  return p;
}
Scene livingRoom() { return Scene::load(KFUSION_DATA_DIR "/living-room.json"); }
}  // namespace

TEST(SceneRayCast, BoxFrontFace) {
  Hit h;
  ASSERT_TRUE(intersectPrimitive(box({-1, -1, 2}, {1, 1, 3}), {0, 0, 0}, {0, 0, 1}, 1e-9, h));
  EXPECT_DOUBLE_EQ(h.t, 2.0);
  EXPECT_DOUBLE_EQ(h.normal.z, -1.0);
  // A non-unit direction scales t: z-depth stays the ray parameter when d.z == 1.
  ASSERT_TRUE(intersectPrimitive(box({-1, -1, 2}, {1, 1, 3}), {0, 0, 0}, {0.25, 0, 1}, 1e-9, h));
  EXPECT_DOUBLE_EQ(h.t, 2.0);
  EXPECT_FALSE(intersectPrimitive(box({-1, -1, 2}, {1, 1, 3}), {0, 0, 0}, {0, 0, -1}, 1e-9, h));
}

TEST(SceneRayCast, YawedBoxCorner) {
  // A unit cube turned 45 degrees about y presents an edge at distance 3 - sqrt(0.5).
  Hit h;
  ASSERT_TRUE(intersectPrimitive(box({-0.5, -0.5, 2.5}, {0.5, 0.5, 3.5}, M_PI / 4), {0, 0, 0},
                                 {0, 0, 1}, 1e-9, h));
  EXPECT_NEAR(h.t, 3.0 - std::sqrt(0.5), 1e-12);
}

TEST(SceneRayCast, RoomFromInside) {
  Primitive room = box({0, 0, 0}, {4, 3, 5});
  room.type = PrimitiveType::Room;
  Hit h;
  ASSERT_TRUE(intersectPrimitive(room, {1, 1, 1}, {1, 0, 0}, 1e-9, h));
  EXPECT_DOUBLE_EQ(h.t, 3.0);
  EXPECT_DOUBLE_EQ(h.normal.x, -1.0);
  ASSERT_TRUE(intersectPrimitive(room, {1, 1, 1}, {0, 1, 1}, 1e-9, h));  // floor first (y = 3)
  EXPECT_DOUBLE_EQ(h.t, 2.0);
}

TEST(SceneRayCast, CylinderSideAndCap) {
  Primitive c;
  c.type = PrimitiveType::Cylinder;
  c.center = {0, 0, 3};
  c.lo.y = -1;
  c.hi.y = 1;
  c.radius = 0.5;
  Hit h;
  ASSERT_TRUE(intersectPrimitive(c, {0, 0, 0}, {0, 0, 1}, 1e-9, h));
  EXPECT_NEAR(h.t, 2.5, 1e-12);
  EXPECT_NEAR(h.normal.z, -1.0, 1e-12);
  // From above (y = -3, y points down), straight down onto the top cap at y = -1.
  ASSERT_TRUE(intersectPrimitive(c, {0.2, -3, 3}, {0, 1, 0}, 1e-9, h));
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_NEAR(h.normal.y, -1.0, 1e-12);
  EXPECT_FALSE(intersectPrimitive(c, {0, 0, 0}, {1, 0, 0}, 1e-9, h));
}

TEST(SceneRayCast, Sphere) {
  Primitive s;
  s.type = PrimitiveType::Sphere;
  s.center = {0, 0, 5};
  s.radius = 1;
  Hit h;
  ASSERT_TRUE(intersectPrimitive(s, {0, 0, 0}, {0, 0, 1}, 1e-9, h));
  EXPECT_NEAR(h.t, 4.0, 1e-12);
  // Grazing at x = 0.6: depth 5 - 0.8.
  ASSERT_TRUE(intersectPrimitive(s, {0.6, 0, 0}, {0, 0, 1}, 1e-9, h));
  EXPECT_NEAR(h.t, 4.2, 1e-12);
}

TEST(SceneDistance, PrimitivesAndScene) {
  EXPECT_NEAR(distanceToPrimitive(box({0, 0, 0}, {1, 1, 1}), {0.5, 0.5, 1.25}), 0.25, 1e-12);
  EXPECT_NEAR(distanceToPrimitive(box({0, 0, 0}, {1, 1, 1}), {0.5, 0.5, 0.9}), 0.1, 1e-12);
  const Scene scene = livingRoom();
  EXPECT_GT(scene.primitives().size(), 30u);
  // 0.9 m below the ceiling (y = 1.1), far from the furniture: the ceiling is nearest.
  EXPECT_NEAR(scene.distance({2.5, 1.5, 2.5}), 0.4, 1e-9);
}

TEST(SceneFile, BadInputNamesThePrimitive) {
  try {
    Scene::fromJson(R"({"primitives": [{"name": "chair", "type": "cone"}]})", "x.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json: primitive 'chair': unknown type 'cone'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Scene::fromJson("{", "y.json"), std::runtime_error);
}

TEST(Synth, NoiselessFrameBackProjectsOntoTheScene) {
  const Scene scene = livingRoom();
  const PinholeCamera cam = iclCamera(160, 120);
  for (const char* seq : {"lr-kt0", "lr-kt2", "lr-kt3"}) {
    const CameraPose pose = sequencePose(seq, 200);
    const FrameImages img = renderFrame(scene, cam, pose, NoiseModel::None, 0, 200);
    // Through the PNG quantisation (0.2 mm), as a reader of the files would.
    const DepthImage16 png = toDepthPng(img.depthMetres, cam.width, cam.height, 5000.0);
    int valid = 0;
    double worst = 0;
    for (unsigned v = 0; v < cam.height; ++v) {
      for (unsigned u = 0; u < cam.width; ++u) {
        const double z = png.pixels[v * cam.width + u] / 5000.0;
        if (z == 0) continue;
        ++valid;
        const Vec3 c{(u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z};
        const auto& R = pose.rotation;
        const Vec3 w{pose.position.x + R[0] * c.x + R[1] * c.y + R[2] * c.z,
                     pose.position.y + R[3] * c.x + R[4] * c.y + R[5] * c.z,
                     pose.position.z + R[6] * c.x + R[7] * c.y + R[8] * c.z};
        worst = std::max(worst, scene.distance(w));
      }
    }
    EXPECT_EQ(valid, static_cast<int>(cam.width * cam.height)) << seq;  // a closed room
    EXPECT_LT(worst, 1e-3) << seq;
  }
}

TEST(Synth, KinectNoiseMatchesTheModel) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  auto stats = [&](double z0) {
    std::uniform_real_distribution<double> band(z0 - 0.05, z0 + 0.05);
    double sum = 0, sumSq = 0;
    const int count = 200000;
    for (int i = 0; i < count; ++i) {
      const double z = band(rng);
      const double e = kinectQuantisedDepth(z, n01(rng)) - z;
      sum += e;
      sumSq += e * e;
    }
    const double mean = sum / count;
    return std::make_pair(mean, std::sqrt(sumSq / count - mean * mean));
  };
  const auto [m1, s1] = stats(1.0);
  const auto [m2, s2] = stats(2.0);
  const auto [m4, s4] = stats(4.0);
  EXPECT_LT(std::fabs(m1), 0.2 * s1);
  EXPECT_LT(std::fabs(m4), 0.2 * s4);
  // Disparity quantisation: the spread grows with depth squared (quadrupling per doubling,
  // less at short range where the centimetre rounding adds a constant part).
  EXPECT_NEAR(s4 / s2, 4.0, 1.0);
  EXPECT_GT(s2 / s1, 1.3);
  // At 4 m one disparity step (1/8 px) is z^2 / 351.3 m; uniform quantisation plus a sixth
  // of a step of Gaussian noise gives a spread of step * sqrt(1/12 + 1/36).
  EXPECT_NEAR(s4, 16.0 / 351.3 * std::sqrt(1.0 / 12 + 1.0 / 36), 0.002);
}

TEST(Synth, SameSeedSameBytesOtherSeedOtherNoise) {
  const Scene scene = livingRoom();
  const PinholeCamera cam = iclCamera(64, 48);
  const CameraPose pose = sequencePose("lr-kt1", 10);
  const auto a = renderFrame(scene, cam, pose, NoiseModel::Kinect, 7, 10);
  const auto b = renderFrame(scene, cam, pose, NoiseModel::Kinect, 7, 10);
  const auto c = renderFrame(scene, cam, pose, NoiseModel::Kinect, 8, 10);
  EXPECT_EQ(a.depthMetres, b.depthMetres);
  EXPECT_NE(a.depthMetres, c.depthMetres);
}

TEST(Synth, TrajectoriesAreSmoothAndStartAtIdentity) {
  for (const auto& seq : syntheticSequences()) {
    const CameraPose p0 = sequencePose(seq.name, 0);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(p0.rotation[k], (k % 4 == 0) ? 1.0 : 0.0, 1e-12);
    double maxSpeedJump = 0, maxSpeed = 0;
    Vec3 prevVel{};
    for (int i = 1; i < seq.frames; ++i) {
      const Vec3 vel =
          (sequencePose(seq.name, i).position - sequencePose(seq.name, i - 1).position) *
          kFrameRate;
      if (i > 1) maxSpeedJump = std::max(maxSpeedJump, norm(vel - prevVel));
      maxSpeed = std::max(maxSpeed, norm(vel));
      prevVel = vel;
    }
    EXPECT_LT(maxSpeedJump, 0.05) << seq.name;  // m/s change per frame: no jumps
    EXPECT_LT(maxSpeed, 1.0) << seq.name;       // hand-held speeds
    const auto q = quaternionFromRotation(sequencePose(seq.name, seq.frames / 2).rotation);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
  }
  EXPECT_THROW(sequencePose("lr-kt9", 0), std::runtime_error);
}

// The image tests write their files in a scratch folder of their own, wherever they are run.
class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    home_ = std::filesystem::current_path();
    dir_ =
        std::filesystem::temp_directory_path() / ("kfusion-image-io-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
  }
  void TearDown() override {
    std::filesystem::current_path(home_);
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path home_, dir_;
};

TEST_F(ImageIo, DepthPngRoundTripsAndRefusesOtherKinds) {
  DepthImage16 img;
  img.width = 5;
  img.height = 3;
  for (int i = 0; i < 15; ++i) img.pixels.push_back(static_cast<std::uint16_t>(i * 4099));
  writeDepthPng("d.png", img);
  const DepthImage16 back = readDepthPng("d.png");
  EXPECT_EQ(back.width, 5u);
  EXPECT_EQ(back.pixels, img.pixels);
  RgbImage rgb;
  rgb.width = 2;
  rgb.height = 2;
  rgb.pixels.assign(12, 100);
  writeRgbPng("c.png", rgb);
  try {
    readDepthPng("c.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "c.png: expected a 16-bit greyscale depth PNG, got 8-bit colour"),
              std::string::npos)
        << e.what();
  }
  std::FILE* f = std::fopen("trunc.png", "wb");
  std::FILE* src = std::fopen("d.png", "rb");
  char buf[40];
  std::fwrite(buf, 1, std::fread(buf, 1, sizeof buf, src), f);
  std::fclose(src);
  std::fclose(f);
  EXPECT_THROW(readDepthPng("trunc.png"), std::runtime_error);
}

// Corrupt input is refused with everything freed (the sanitizer build's LeakSanitizer checks):
// a PNG cut inside its pixel data (libpng's longjmp used to skip the row buffer's destructor)
// and a .raw whose size is no whole number of frames (the constructor used to keep its FILE).
TEST_F(ImageIo, CorruptInputsAreRefusedWithoutLeaks) {
  DepthImage16 img;
  img.width = img.height = 128;
  std::mt19937 gen(3);
  for (int i = 0; i < 128 * 128; ++i) img.pixels.push_back(static_cast<std::uint16_t>(gen()));
  writeDepthPng("big.png", img);
  std::FILE* src = std::fopen("big.png", "rb");
  std::vector<char> bytes(1 << 16);
  bytes.resize(std::fread(bytes.data(), 1, bytes.size(), src));
  std::fclose(src);
  ASSERT_GT(bytes.size(), 20000u);
  std::FILE* f = std::fopen("cut.png", "wb");
  std::fwrite(bytes.data(), 1, bytes.size() * 3 / 4, f);
  std::fclose(f);
  try {
    readDepthPng("cut.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png: corrupt PNG"), std::string::npos) << e.what();
  }
  f = std::fopen("bad.raw", "wb");
  const std::uint32_t wh[2] = {4, 4};
  std::fwrite(wh, 4, 2, f);
  std::fwrite("xyz", 1, 3, f);
  std::fclose(f);
  EXPECT_THROW(RawReader("bad.raw"), std::runtime_error);
}
