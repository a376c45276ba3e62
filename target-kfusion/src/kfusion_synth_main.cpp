// kfusion-synth: ICL-NUIM-like living-room sequences with exact ground truth.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "kfusion/synth.h"

namespace fs = std::filesystem;
using namespace kfusion;

#ifndef KFUSION_DATA_DIR
#define KFUSION_DATA_DIR "."
#endif

namespace {

std::string defaultScene() {
  if (const char* env = std::getenv("KFUSION_DATA_DIR"))
    return std::string(env) + "/living-room.json";
  return std::string(KFUSION_DATA_DIR) + "/living-room.json";
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void flipRows(FrameImages& img, unsigned w, unsigned h) {
  for (unsigned y = 0; y < h / 2; ++y) {
    std::swap_ranges(img.depthMetres.begin() + y * w, img.depthMetres.begin() + (y + 1) * w,
                     img.depthMetres.begin() + (h - 1 - y) * w);
    std::swap_ranges(img.rgb.pixels.begin() + y * w * 3, img.rgb.pixels.begin() + (y + 1) * w * 3,
                     img.rgb.pixels.begin() + (h - 1 - y) * w * 3);
  }
}

struct Settings {
  std::string sequence, out, format = "icl", noise = "kinect", scene;
  int frames = 0;
  int step = 1;  // every step-th frame of the sequence: the camera moves step times as fast
  std::uint64_t seed = 1;
  unsigned width = 640, height = 480;
  bool force = false;
  bool negativeFy = false;
};

// camera.yaml: the intrinsics, depth units and conventions of the sequence, and the volume
// settings kfusion-bench takes as its defaults for it.
std::string cameraYaml(const Settings& s, const SequenceInfo& info, int frames,
                       const PinholeCamera& cam) {
  const CameraPose first = sequencePose(info.name, 0);
  const double fyOut = s.negativeFy ? -cam.fy : cam.fy;
  const double cyOut = s.negativeFy ? (cam.height - 1) - cam.cy : cam.cy;
  const double volumeSize = 5.0;
  char yaml[2048];
  std::snprintf(
      yaml, sizeof yaml,
      "# Written by kfusion-synth. Read by kfusion-bench as its defaults for this folder.\n"
      "sequence: %s\nframes: %d\nstep: %d\nrate_hz: %g\nwidth: %u\nheight: %u\n"
      "fx: %.6f\nfy: %.6f\ncx: %.6f\ncy: %.6f\n"
      "# fy > 0: image rows go down with the camera's y axis; fy < 0 (--negative-fy, as "
      "real ICL-NUIM): rows are stored bottom-up.\n"
      "depth_scale: 5000      # depth PNG units per metre, 0 = missing\n"
      "depth_kind: z          # z-depth, not range along the ray\n"
      "raw_depth_scale: 1000  # .raw depth is in millimetres\n"
      "convention: camera x right, y down, z forward; world = KinectFusion volume "
      "frame (frame 0 has the identity rotation); poses camera-to-world\n"
      "noise: %s\nseed: %llu\nscene: %s\n"
      "kfusion:\n  volume_size: %.3f\n  initial_pose_factor: [%.6f, %.6f, %.6f]\n",
      info.name.c_str(), frames, s.step, 30.0 / s.step, cam.width, cam.height, cam.fx, fyOut,
      cam.cx, cyOut, s.noise.c_str(), static_cast<unsigned long long>(s.seed),
      fs::absolute(s.scene).lexically_normal().string().c_str(), volumeSize,
      first.position.x / volumeSize, first.position.y / volumeSize, first.position.z / volumeSize);
  return yaml;
}

void generate(const Settings& s) {
  const SequenceInfo& info = findSequence(s.sequence);
  const int available = (info.frames - 1) / s.step + 1;  // frames 0, step, 2 step, ...
  const int frames = s.frames > 0 ? s.frames : available;
  if (frames > available) {
    throw std::runtime_error(
        "--frames " + std::to_string(frames) + ": " + info.name + " has only " +
        std::to_string(info.frames) + " frames" +
        (s.step > 1 ? ", " + std::to_string(available) + " at --step " + std::to_string(s.step)
                    : std::string()));
  }
  const Scene scene = Scene::load(s.scene);
  const PinholeCamera cam = iclCamera(s.width, s.height);
  const NoiseModel noise = s.noise == "none" ? NoiseModel::None : NoiseModel::Kinect;
  const bool icl = s.format == "icl" || s.format == "both";
  const bool raw = s.format == "raw" || s.format == "both";

  const fs::path outDir(s.out);
  if (fs::exists(outDir) && !fs::is_empty(outDir) && !s.force) {
    throw std::runtime_error(s.out +
                             ": folder exists and is not empty (use --force to replace it)");
  }
  // Everything is written beside the destination and renamed at the end: an interrupted run
  // leaves no half-written sequence behind.
  const fs::path tmp = outDir.string() + ".partial-" + std::to_string(getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    if (icl) {
      fs::create_directories(tmp / "depth");
      fs::create_directories(tmp / "rgb");
    }
    std::unique_ptr<RawWriter> rawWriter;
    if (raw) rawWriter = std::make_unique<RawWriter>((tmp / (info.name + ".raw")).string());
    std::ofstream depthTxt, rgbTxt, gt(tmp / "groundtruth.txt");
    if (icl) {
      depthTxt.open(tmp / "depth.txt");
      rgbTxt.open(tmp / "rgb.txt");
      depthTxt << "# depth maps\n# file: '" << info.name
               << "' (kfusion-synth)\n# timestamp filename\n";
      rgbTxt << "# color images\n# file: '" << info.name
             << "' (kfusion-synth)\n# timestamp filename\n";
    }
    gt << "# ground truth trajectory\n# file: '" << info.name
       << "' (kfusion-synth)\n# timestamp tx ty tz qx qy qz qw\n";
    char buf[256];
    for (int i = 0; i < frames; ++i) {
      const int source = i * s.step;  // the sequence's own frame, its pose, noise and time
      const CameraPose pose = sequencePose(info.name, source);
      FrameImages img = renderFrame(scene, cam, pose, noise, s.seed, source);
      if (s.negativeFy) flipRows(img, cam.width, cam.height);
      std::snprintf(buf, sizeof buf, "%.6f", source / kFrameRate);
      const std::string stamp = buf;
      std::snprintf(buf, sizeof buf, "%04d.png", i);
      const std::string file = buf;
      if (icl) {
        writeDepthPng((tmp / "depth" / file).string(),
                      toDepthPng(img.depthMetres, cam.width, cam.height, 5000.0));
        writeRgbPng((tmp / "rgb" / file).string(), img.rgb);
        depthTxt << stamp << " depth/" << file << "\n";
        rgbTxt << stamp << " rgb/" << file << "\n";
      }
      if (rawWriter)
        rawWriter->write(toDepthPng(img.depthMetres, cam.width, cam.height, 1000.0), img.rgb);
      const auto q = quaternionFromRotation(pose.rotation);
      std::snprintf(buf, sizeof buf, "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", stamp.c_str(),
                    pose.position.x, pose.position.y, pose.position.z, q[0], q[1], q[2], q[3]);
      gt << buf;
    }
    if (rawWriter) rawWriter->close();
    if (!gt || (icl && (!depthTxt || !rgbTxt))) throw std::runtime_error(s.out + ": write failed");

    writeText(tmp / "camera.yaml", cameraYaml(s, info, frames, cam));
  } catch (...) {
    fs::remove_all(tmp);
    throw;
  }
  if (fs::exists(outDir)) fs::remove_all(outDir);
  if (outDir.has_parent_path()) fs::create_directories(outDir.parent_path());
  fs::rename(tmp, outDir);
}

// Every `every`-th frame of each sequence at 160x120, one row per sequence.
void contactSheet(const std::string& path, const std::string& scenePath, int every) {
  const Scene scene = Scene::load(scenePath);
  const PinholeCamera cam = iclCamera(160, 120);
  std::vector<std::vector<RgbImage>> rows;
  for (const auto& q : syntheticSequences()) {
    auto& row = rows.emplace_back();
    for (int i = 0; i < q.frames; i += every)
      row.push_back(renderFrame(scene, cam, sequencePose(q.name, i), NoiseModel::None, 0, i).rgb);
  }
  writeRgbPng(path, tileImages(rows, 2));
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kfusion-synth: ICL-NUIM-like living-room RGB-D sequences with exact ground truth.\n"
      "Writes the TUM-compatible ICL-NUIM layout (depth/NNNN.png 16-bit at 5000 per metre, rgb/,\n"
      "depth.txt, rgb.txt, groundtruth.txt, camera.yaml) and/or a SLAMBench 1 .raw file."};
  Settings s;
  s.scene = defaultScene();
  bool list = false;
  std::string sheet;
  int every = 100;
  app.add_option("--contact-sheet", sheet,
                 "write a PNG of every --every'th frame of each sequence (one row each)");
  app.add_option("--every", every, "frame step of the contact sheet")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app.add_flag("--list", list, "print each sequence with its frame count, length and description");
  app.add_option("--sequence", s.sequence, "lr-kt0, lr-kt1, lr-kt2 or lr-kt3");
  app.add_option("--out", s.out, "output folder");
  app.add_option("--frames", s.frames, "the first N frames (default: the full sequence)")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--step", s.step,
                 "every K-th frame of the sequence (faster camera motion; its poses and times "
                 "are the sequence's own)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--format", s.format, "icl, raw or both")
      ->check(CLI::IsMember({"icl", "raw", "both"}))
      ->capture_default_str();
  app.add_option("--noise", s.noise, "kinect or none")
      ->check(CLI::IsMember({"kinect", "none"}))
      ->capture_default_str();
  app.add_option("--seed", s.seed, "noise seed")->capture_default_str();
  app.add_option("--width", s.width, "image width (intrinsics scale with it)")
      ->check(CLI::Range(16u, 4096u))
      ->capture_default_str();
  app.add_option("--height", s.height, "image height")
      ->check(CLI::Range(16u, 4096u))
      ->capture_default_str();
  app.add_option("--scene", s.scene, "scene file (JSON)")->capture_default_str();
  app.add_flag("--force", s.force, "replace a non-empty output folder");
  app.add_flag("--negative-fy", s.negativeFy,
               "store images bottom-up with fy < 0 and cy mirrored, as real ICL-NUIM does");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kfusion-synth: " << e.what() << " (see kfusion-synth --help)\n";
    return 2;
  }
  if (list) {
    std::printf("%-8s %7s %9s  %s\n", "sequence", "frames", "length", "description");
    for (const auto& q : syntheticSequences()) {
      std::printf("%-8s %7d %7.2f m  %s\n", q.name.c_str(), q.frames,
                  trajectoryLength(q.name, q.frames), q.description.c_str());
    }
    return 0;
  }
  if (!sheet.empty()) {
    contactSheet(sheet, s.scene, every);
    std::printf("kfusion-synth: wrote %s\n", sheet.c_str());
    return 0;
  }
  if (s.sequence.empty() || s.out.empty()) {
    std::cerr << "kfusion-synth: --sequence and --out are required (or --list)\n";
    return 2;
  }
  generate(s);
  std::printf("kfusion-synth: wrote %s to %s\n", s.sequence.c_str(), s.out.c_str());
  return 0;
} catch (const std::exception& e) {
  std::cerr << "kfusion-synth: " << e.what() << "\n";
  return 1;
}
