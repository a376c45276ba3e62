// kfusion-bench: runs our KinectFusion over a sequence the way SLAMBench 1 does and reports
// the per-frame log, the trajectory and a metrics JSON (the contract the engine reads).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "kfusion/ate.h"
#include "kfusion/image_io.h"
#include "kfusion/pipeline.h"
#include "kfusion/reconstruction.h"
#include "kfusion/scene.h"
#include "kfusion/sequence.h"

using namespace kfusion;
namespace fs = std::filesystem;

namespace {

constexpr int kMetricsVersion = 1;

std::vector<double> parseList(const std::string& text, const std::string& option, std::size_t minN,
                              std::size_t maxN) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CLI::ValidationError(option,
                                 "'" + text + "' is not a comma-separated list of finite numbers");
    }
  }
  if (v.size() < minN || v.size() > maxN) {
    throw CLI::ValidationError(option, "'" + text + "' needs " + std::to_string(minN) +
                                           (minN == maxN ? "" : " to " + std::to_string(maxN)) +
                                           " values");
  }
  return v;
}

double nowSeconds(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

StampedPose toStamped(double stamp, const Matrix4& m) {
  StampedPose p;
  p.stamp = stamp;
  p.t = {m.data[0].w, m.data[1].w, m.data[2].w};
  p.q = quaternionFromRotation({m.data[0].x, m.data[0].y, m.data[0].z, m.data[1].x, m.data[1].y,
                                m.data[1].z, m.data[2].x, m.data[2].y, m.data[2].z});
  return p;
}

void writeRgba(const std::string& path, const std::vector<uchar4>& img, uint2 size) {
  static_assert(sizeof(uchar4) == 4, "uchar4 is four packed bytes");
  writeRgbaPng(path, reinterpret_cast<const std::uint8_t*>(img.data()), size.x, size.y);
}

// The three rendered images of `frame`: depth_NNNN.png, track_NNNN.png, volume_NNNN.png.
void writeRenders(const std::string& dir, const KFusion& kf, long frame) {
  const std::pair<const char*, const std::vector<uchar4>*> images[] = {
      {"depth", &kf.depthRender()}, {"track", &kf.trackRender()}, {"volume", &kf.volumeRender()}};
  for (const auto& [kind, img] : images) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%04ld.png", kind, frame);
    writeRgba((fs::path(dir) / name).string(), *img, kf.computeSize());
  }
}

struct Options {
  std::string input, groundTruth, logFile, trajectoryFile, metricsFile, renderDir, timer = "wall";
  std::string ratio, volumeRes, volumeSize, poseFactor, mu, icp, pyramid, integrationRate,
      trackingRate, renderingRate, camera, renderFrames, scene;
  long frames = 0;
  double maxUntracked = 0;  // 0: never stop early
  double minTracked = 0;    // 0: never stop early
  int repeat = 1;
  bool kernelTimings = false, quiet = false;
};

struct RunResult {
  std::array<double, 6> pipelines{};
  std::vector<std::array<double, 6>> perFrame;
  std::vector<Matrix4> poses;
  std::vector<char> tracked, integrated;
  std::vector<std::pair<std::string, double>> kernels;
  std::optional<ReconstructionError> map;  // first run only, with a scene and ground truth
};

// The final volume against the scene: the volume frame is mapped onto the scene's (the ground
// truth's) by the first frame, T_scene_volume = T_truth(0) * T_estimate(0)^-1.
std::optional<ReconstructionError> measureMap(const KFusion& kf, const KFusionConfig& cfg,
                                              const Scene& scene,
                                              const std::vector<StampedPose>& groundTruth,
                                              double stamp0, const Matrix4& estimate0) {
  const auto match = associate(groundTruth, {toStamped(stamp0, estimate0)}, 0.0, 0.02);
  if (match.empty()) return std::nullopt;
  const StampedPose& truth = groundTruth[match.front().first];
  const std::array<double, 9> rt = rotationOf(truth);
  const float* e[3] = {&estimate0.data[0].x, &estimate0.data[1].x, &estimate0.data[2].x};
  double r[9], t[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {  // R = Rt * Re^T
      r[3 * i + j] = 0;
      for (int k = 0; k < 3; ++k) r[3 * i + j] += rt[3 * i + k] * e[j][k];
    }
  }
  for (int i = 0; i < 3; ++i) {  // t = tt - R * te
    t[i] = truth.t[i];
    for (int k = 0; k < 3; ++k) t[i] -= r[3 * i + k] * e[k][3];
  }
  return reconstructionError(kf.volume(), cfg.mu, scene, r, t);
}

// Everything a run of the benchmark works with, once the command line and camera.yaml are read.
struct Bench {
  Options o;
  KFusionConfig cfg;
  std::unique_ptr<DepthSequence> seq;
  std::string gtPath, scenePath;
  std::set<long> renderSet;
  std::optional<Scene> scene;
  std::size_t frames = 0;
  std::vector<StampedPose> groundTruth;
  bool flipRows = false;  // bottom-up input (fy < 0), flipped to top-down
  Clock clock;
  std::vector<RunResult> runs;
  bool stopped = false;
};

// The command line: SLAMBench's letters, and ours.
void describe(CLI::App& app, Options& o) {
  app.add_option("-i,--input-file", o.input, "ICL-NUIM/TUM folder or .raw file")->required();
  app.add_option("-c,--compute-size-ratio", o.ratio, "compute-size ratio (default 1)");
  app.add_option("-v,--volume-resolution", o.volumeRes, "voxels per side (default 256)");
  app.add_option("-s,--volume-size", o.volumeSize, "volume size in metres, x or x,y,z (default 2)");
  app.add_option("-p,--init-pose", o.poseFactor,
                 "initial pose as fractions of the volume size (default 0.5,0.5,0)");
  app.add_option("-m,--mu", o.mu, "TSDF truncation in metres (default 0.1)");
  app.add_option("-l,--icp-threshold", o.icp, "ICP convergence threshold (default 1e-5)");
  app.add_option("-y,--pyramid-levels", o.pyramid,
                 "ICP iterations per level, finest first (default 10,5,4)");
  app.add_option("-r,--integration-rate", o.integrationRate,
                 "integrate every r-th frame (default 2)");
  app.add_option("-t,--tracking-rate", o.trackingRate, "track every t-th frame (default 1)");
  app.add_option("-z,--rendering-rate", o.renderingRate, "render every z-th frame (default 4)");
  app.add_option("-k,--camera", o.camera,
                 "fx,fy,cx,cy at input resolution (default 481.2,480,320,240)");
  app.add_option("--frames", o.frames, "process only the first N frames")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--groundtruth", o.groundTruth,
                 "TUM-format ground truth (default: found beside the input)");
  app.add_option("--log", o.logFile, "per-frame SLAMBench log (default: stdout)");
  app.add_option("--trajectory", o.trajectoryFile, "estimated trajectory, TUM format");
  app.add_option("--metrics", o.metricsFile, "metrics JSON (schema in target-kfusion/README.md)");
  app.add_option(
      "--scene", o.scene,
      "kfusion-synth scene (JSON) to measure the final map against (default: camera.yaml's "
      "scene, when its file exists)");
  app.add_option("--timer", o.timer, "wall (CLOCK_MONOTONIC) or cpu (thread CPU time)")
      ->check(CLI::IsMember({"wall", "cpu"}))
      ->capture_default_str();
  app.add_option("--repeat", o.repeat, "run the sequence R times; report per-pipeline medians")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_flag("--kernel-timings", o.kernelTimings,
               "per-kernel breakdown in the metrics and on stderr");
  app.add_option("--render", o.renderDir, "write the rendered depth, track and volume images here");
  app.add_option("--render-frames", o.renderFrames,
                 "frames to render to --render (default: the last rendered)");
  app.add_flag("-q,--quiet", o.quiet, "no log on stdout");
  app.add_option(
         "--max-untracked", o.maxUntracked,
         "stop once this share of the frames is untracked (the run is invalid whatever follows); the "
         "metrics then count the frames not processed as untracked, status 'stopped'")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-tracked", o.minTracked,
                 "stop once the tracked share of the frames can no longer reach this (the run "
                 "is invalid whatever follows: kfgi's valid rule tracked/frames >= it); metrics "
                 "as with --max-untracked")
      ->check(CLI::Range(0.0, 1.0));
}

// The defaults camera.yaml beside the input gives, the scene it names, and the sequence.
void readCameraYaml(Bench& b) {
  const Options& o = b.o;
  KFusionConfig& cfg = b.cfg;
  std::string& scenePath = b.scenePath;
  std::optional<Scene>& scene = b.scene;
  std::unique_ptr<DepthSequence>& seq = b.seq;
  // Defaults: SLAMBench's, then camera.yaml beside the input, then the command line.
  double depthScale = 5000;
  CameraFile cam;
  {
    const fs::path in(o.input);
    const fs::path yaml = (fs::is_directory(in) ? in : in.parent_path()) / "camera.yaml";
    if (fs::exists(yaml)) cam = readCameraFile(yaml.string());
    if (cam.depthScale) depthScale = *cam.depthScale;
    // The scene named beside the input may have moved with its checkout: then no map error.
    if (!cam.scene.empty()) {
      const fs::path named =
          fs::path(cam.scene).is_absolute() ? fs::path(cam.scene) : yaml.parent_path() / cam.scene;
      if (fs::exists(named))
        scenePath = named.string();
      else if (o.scene.empty())
        std::fprintf(stderr, "kfusion-bench: %s: scene %s not found; no map error\n", yaml.c_str(),
                     named.c_str());
    }
  }
  if (!o.scene.empty()) scenePath = o.scene;
  if (!scenePath.empty()) scene = Scene::load(scenePath);
  seq = openDepthSequence(o.input, depthScale);
  if (cam.fx && cam.fy && cam.cx && cam.cy) {
    cfg.camera = {static_cast<float>(*cam.fx), static_cast<float>(*cam.fy),
                  static_cast<float>(*cam.cx), static_cast<float>(*cam.cy)};
  }
  if (cam.volumeSize)
    cfg.volumeSize = make_float3(*cam.volumeSize, *cam.volumeSize, *cam.volumeSize);
  if (cam.initialPoseFactor) {
    const auto& p = *cam.initialPoseFactor;
    cfg.initialPoseFactor = make_float3(p[0], p[1], p[2]);
  }
}

// The command line's settings over those defaults.
void applyOptions(Bench& b) {
  const Options& o = b.o;
  KFusionConfig& cfg = b.cfg;
  std::set<long>& renderSet = b.renderSet;
  auto uintOpt = [](const std::string& text, const std::string& name, unsigned& out) {
    if (text.empty()) return;
    const auto v = parseList(text, name, 1, 1);
    if (v[0] < 1 || v[0] != std::floor(v[0]))
      throw CLI::ValidationError(name, "must be a positive integer");
    out = static_cast<unsigned>(v[0]);
  };
  uintOpt(o.ratio, "-c", cfg.computeSizeRatio);
  if (!o.volumeRes.empty()) {
    const auto v = parseList(o.volumeRes, "-v", 1, 3);
    for (double x : v) {
      if (x != v[0]) throw CLI::ValidationError("-v", "only cubic volumes are supported");
    }
    if (v[0] < 8 || v[0] > 1024 || v[0] != std::floor(v[0]))
      throw CLI::ValidationError("-v", "must be an integer in 8..1024");
    cfg.volumeResolution = static_cast<unsigned>(v[0]);
  }
  if (!o.volumeSize.empty()) {
    const auto v = parseList(o.volumeSize, "-s", 1, 3);
    cfg.volumeSize = v.size() == 1 ? make_float3(v[0], v[0], v[0]) : make_float3(v[0], v[1], v[2]);
  }
  if (!o.poseFactor.empty()) {
    const auto v = parseList(o.poseFactor, "-p", 3, 3);
    cfg.initialPoseFactor = make_float3(v[0], v[1], v[2]);
  }
  if (!o.mu.empty()) cfg.mu = parseList(o.mu, "-m", 1, 1)[0];
  if (!o.icp.empty()) cfg.icpThreshold = parseList(o.icp, "-l", 1, 1)[0];
  if (!o.pyramid.empty()) {
    cfg.pyramid.clear();
    for (double x : parseList(o.pyramid, "-y", 1, 6)) {
      if (x != std::floor(x) || x < 0 || x > 1000)
        throw CLI::ValidationError("-y",
                                   "iterations per level must be whole numbers from 0 to 1000");
      cfg.pyramid.push_back(static_cast<int>(x));
    }
  }
  uintOpt(o.integrationRate, "-r", cfg.integrationRate);
  uintOpt(o.trackingRate, "-t", cfg.trackingRate);
  uintOpt(o.renderingRate, "-z", cfg.renderingRate);
  if (!o.camera.empty()) {
    const auto v = parseList(o.camera, "-k", 4, 4);
    cfg.camera = make_float4(v[0], v[1], v[2], v[3]);
  }
  if (!o.renderFrames.empty()) {
    for (double f : parseList(o.renderFrames, "--render-frames", 1, 100000))
      renderSet.insert(static_cast<long>(f));
  }
}

// Values no run can use, whichever of the command line and camera.yaml gave them.
void refuseUnusable(const KFusionConfig& cfg) {
  auto refuse = [](const std::string& option, const std::string& why) {
    throw CLI::ValidationError(option, why);
  };
  if (!(cfg.volumeSize.x > 0 && cfg.volumeSize.y > 0 && cfg.volumeSize.z > 0)) {
    refuse("-s (or kfusion.volume_size)", "the volume size must be above 0");
  }
  if (!(cfg.mu > 0)) refuse("-m", "mu must be above 0");
  if (!(cfg.icpThreshold >= 0)) refuse("-l", "the ICP threshold must be 0 or more");
  bool anyIteration = false;
  for (int it : cfg.pyramid) {
    if (it < 0 || it > 1000)
      refuse("-y", "iterations per level must be whole numbers from 0 to 1000");
    anyIteration = anyIteration || it > 0;
  }
  if (!anyIteration)
    refuse("-y", "at least one pyramid level needs an iteration (tracking would never run)");
  if (!(cfg.camera.x > 0) || cfg.camera.y == 0) {
    refuse("-k (or fx, fy in camera.yaml)", "fx must be above 0 and fy other than 0");
  }
}

// The frames to run, the ground truth, the row order, the clock.
void prepare(Bench& b) {
  const Options& o = b.o;
  KFusionConfig& cfg = b.cfg;
  const auto& seq = b.seq;
  const std::string& gtPath = b.gtPath;
  b.frames = o.frames > 0 ? std::min<std::size_t>(o.frames, seq->frames()) : seq->frames();
  if (o.frames > 0 && static_cast<std::size_t>(o.frames) > seq->frames()) {
    throw std::runtime_error(o.input + ": --frames " + std::to_string(o.frames) +
                             " but the input has only " + std::to_string(seq->frames()) +
                             " frames");
  }
  if (!gtPath.empty()) {
    b.groundTruth = readTumTrajectory(gtPath);
    if (b.groundTruth.size() < b.frames) {
      throw std::runtime_error(gtPath + ": ground truth has " +
                               std::to_string(b.groundTruth.size()) + " poses for " +
                               std::to_string(b.frames) + " frames");
    }
  }
  // Real ICL-NUIM has fy < 0 (image rows go up). Flipping the rows and fy gives the same
  // 3-D points, with the image orientation the kernels' normal convention expects.
  b.flipRows = cfg.camera.y < 0;
  if (b.flipRows) {
    cfg.camera.y = -cfg.camera.y;
    cfg.camera.w = (seq->height() - 1) - cfg.camera.w;
  }
  const clockid_t clockId = o.timer == "cpu" ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC;
  b.clock = [clockId] { return nowSeconds(clockId); };
  if (!o.renderDir.empty()) fs::create_directories(o.renderDir);
}

// The sequence, --repeat times (the first run also renders and measures the map).
void runAll(Bench& b) {
  const Options& o = b.o;
  KFusionConfig& cfg = b.cfg;
  const auto& seq = b.seq;
  const std::size_t frames = b.frames;
  const bool flipRows = b.flipRows;
  const Clock& clock = b.clock;
  std::vector<RunResult>& runs = b.runs;
  bool& stopped = b.stopped;
  const std::set<long>& renderSet = b.renderSet;
  const std::optional<Scene>& scene = b.scene;
  const std::vector<StampedPose>& groundTruth = b.groundTruth;
  std::vector<std::uint16_t> mm, flipped;
  // stopped: --max-untracked reached: no further frame, no further repeat
  for (int rep = 0; rep < o.repeat && !stopped; ++rep) {
    RunResult run;
    KFusion kf(cfg);
    kf.setClock(clock);
    if (o.kernelTimings) kf.setKernelTimer(clock, &run.kernels);
    long lastRendered = -1;
    std::size_t untracked = 0;
    for (std::size_t f = 0; f < frames && !stopped; ++f) {
      std::array<double, 6> t{};
      const double a0 = clock();
      seq->read(f, mm);
      if (flipRows) {
        flipped.resize(mm.size());
        const unsigned w = seq->width(), h = seq->height();
        for (unsigned y = 0; y < h; ++y) std::copy_n(&mm[(h - 1 - y) * w], w, &flipped[y * w]);
        mm.swap(flipped);
      }
      t[kAcquisition] = clock() - a0;
      const auto r = kf.processFrame(mm.data(), static_cast<unsigned>(f), t);
      for (int p = 0; p < 6; ++p) run.pipelines[p] += t[p];
      run.perFrame.push_back(t);
      run.poses.push_back(kf.pose());
      run.tracked.push_back(r.tracked);
      run.integrated.push_back(r.integrated);
      untracked += !r.tracked;
      if (o.maxUntracked > 0 &&
          static_cast<double>(untracked) >= o.maxUntracked * static_cast<double>(frames)) {
        stopped = true;
        std::fprintf(
            stderr,
            "kfusion-bench: stopped after frame %zu: %zu of %zu frames untracked (--max-untracked %g)\n",
            f, untracked, frames, o.maxUntracked);
      }
      // (Every frame still to come tracked would give frames - untracked.)
      if (!stopped && o.minTracked > 0 &&
          static_cast<double>(frames - untracked) < o.minTracked * static_cast<double>(frames)) {
        stopped = true;
        std::fprintf(
            stderr,
            "kfusion-bench: stopped after frame %zu: %zu of %zu frames untracked (--min-tracked %g)\n",
            f, untracked, frames, o.minTracked);
      }
      if (rep == 0 && r.rendered && !o.renderDir.empty()) {
        lastRendered = static_cast<long>(f);
        if (renderSet.count(lastRendered)) writeRenders(o.renderDir, kf, lastRendered);
      }
    }
    if (rep == 0 && !o.renderDir.empty() && renderSet.empty() && lastRendered >= 0) {
      writeRenders(o.renderDir, kf, lastRendered);
    }
    if (rep == 0 && scene && !groundTruth.empty() && !run.poses.empty()) {
      run.map = measureMap(kf, cfg, *scene, groundTruth, seq->stamp(0), run.poses.front());
    }
    runs.push_back(std::move(run));
  }
}

// The SLAMBench per-frame log of the first run, to --log or stdout.
void writeLog(const Bench& b) {
  const Options& o = b.o;
  const RunResult& first = b.runs.front();
  const std::size_t done = first.perFrame.size();
  std::ostringstream log;
  log << "frame\tacquisition\tpreprocessing\ttracking\tintegration\traycasting\trendering\t"
         "computation\ttotal\tX\tY\tZ\ttracked\tintegrated\n";
  char line[512];
  for (std::size_t f = 0; f < done; ++f) {
    const auto& t = first.perFrame[f];
    const double computation = t[1] + t[2] + t[3] + t[4];
    const auto& m = first.poses[f];
    std::snprintf(line, sizeof line,
                  "%zu\t%.9f\t%.9f\t%.9f\t%.9f\t%.9f\t%.9f\t%.9f\t%.9f\t%.6f\t%.6f\t%.6f\t%d\t%d\n",
                  f, t[0], t[1], t[2], t[3], t[4], t[5], computation, computation + t[0] + t[5],
                  m.data[0].w, m.data[1].w, m.data[2].w, first.tracked[f], first.integrated[f]);
    log << line;
  }
  if (!o.logFile.empty()) {
    std::ofstream out(o.logFile);
    out << log.str();
    if (!out) throw std::runtime_error(o.logFile + ": write failed");
  } else if (!o.quiet) {
    std::cout << log.str();
  }
}

// The settings the run used.
nlohmann::ordered_json parametersJson(const Bench& b) {
  const KFusionConfig& cfg = b.cfg;
  const bool flipRows = b.flipRows;
  const auto& seq = b.seq;
  return {{"compute_size_ratio", cfg.computeSizeRatio},
          {"volume_resolution", cfg.volumeResolution},
          {"volume_size", {cfg.volumeSize.x, cfg.volumeSize.y, cfg.volumeSize.z}},
          {"initial_pose_factor",
           {cfg.initialPoseFactor.x, cfg.initialPoseFactor.y, cfg.initialPoseFactor.z}},
          {"mu", cfg.mu},
          {"icp_threshold", cfg.icpThreshold},
          {"pyramid", cfg.pyramid},
          {"integration_rate", cfg.integrationRate},
          {"tracking_rate", cfg.trackingRate},
          {"rendering_rate", cfg.renderingRate},
          // As given (fy < 0 and its cy for bottom-up input), not as flipped internally.
          {"camera",
           {cfg.camera.x, flipRows ? -cfg.camera.y : cfg.camera.y, cfg.camera.z,
            flipRows ? (seq->height() - 1) - cfg.camera.w : cfg.camera.w}},
          {"input_size", {cfg.inputSize.x, cfg.inputSize.y}}};
}

// --kernel-timings: each kernel's median over the repeats, also on stderr.
nlohmann::ordered_json kernelsJson(const Bench& b) {
  const RunResult& first = b.runs.front();
  const auto& runs = b.runs;
  nlohmann::ordered_json k;
  for (const auto& [name, seconds] : first.kernels) {
    std::vector<double> v;
    for (const auto& r : runs) {
      for (const auto& [n2, s2] : r.kernels) {
        if (n2 == name) v.push_back(s2);
      }
    }
    k[name] = median(v);
  }
  for (const auto& [name, seconds] : k.items()) {
    std::fprintf(stderr, "kernel %-22s %10.6f s\n", name.c_str(), seconds.get<double>());
  }
  return k;
}

// The metrics JSON: per-pipeline medians over the repeats, ATE, the map error, the settings.
nlohmann::ordered_json metricsJson(const Bench& b, const std::vector<StampedPose>& estimate) {
  const Options& o = b.o;
  const auto& seq = b.seq;
  const std::size_t frames = b.frames;
  const RunResult& first = b.runs.front();
  const auto& runs = b.runs;
  const std::size_t done = first.perFrame.size();
  const auto& groundTruth = b.groundTruth;
  const std::string& gtPath = b.gtPath;
  const std::string& scenePath = b.scenePath;
  const bool stopped = b.stopped;
  nlohmann::ordered_json m;
  m["schema"] = "kfusion-bench-metrics";
  m["version"] = kMetricsVersion;
  m["sequence"] = seq->name();
  m["input"] = o.input;
  m["frames"] = frames;
  std::size_t tracked = 0, integrated = 0;
  for (std::size_t f = 0; f < done; ++f) {
    tracked += first.tracked[f];
    integrated += first.integrated[f];
  }
  m["tracked"] = tracked;
  m["integrated"] = integrated;
  m["timer"] = o.timer;
  m["repeat"] = o.repeat;
  nlohmann::ordered_json pipes;
  double computation = 0, total = 0;
  for (int p = 0; p < 6; ++p) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.pipelines[p]);
    const double med = median(v);
    pipes[kPipelines[p]] = med;
    if (p >= 1 && p <= 4) computation += med;
    total += med;
  }
  m["pipelines"] = pipes;
  m["computation"] = computation;
  m["total"] = total;
  if (!groundTruth.empty()) {
    const AteResult ate = absoluteTrajectoryError(groundTruth, estimate);
    m["ate"] = {{"rmse", ate.rmse}, {"mean", ate.mean}, {"median", ate.median}, {"std", ate.std},
                {"min", ate.min},   {"max", ate.max},   {"pairs", ate.pairs}};
    const UnalignedError ue = unalignedError(groundTruth, estimate);
    m["slambench_error"] = {{"mean", ue.mean}, {"max", ue.max}, {"pairs", ue.pairs}};
    m["groundtruth"] = gtPath;
  } else {
    m["ate"] = nullptr;
    m["slambench_error"] = nullptr;
    m["groundtruth"] = nullptr;
  }
  if (first.map) {
    m["reconstruction"] = {{"points", first.map->points}, {"mean", first.map->mean},
                           {"median", first.map->median}, {"rms", first.map->rms},
                           {"p90", first.map->p90},       {"scene", scenePath}};
  } else {
    m["reconstruction"] = nullptr;
  }
  m["status"] = stopped ? "stopped" : "ok";
  if (stopped) m["frames_processed"] = done;
  m["parameters"] = parametersJson(b);
  if (o.kernelTimings) m["kernels"] = kernelsJson(b);
  return m;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "kfusion-bench: our sequential KinectFusion run SLAMBench-style over an ICL-NUIM/TUM folder\n"
      "(depth.txt + 16-bit depth PNGs) or a SLAMBench .raw file. Options keep SLAMBench's letters;\n"
      "a camera.yaml beside the input supplies the intrinsics and volume settings by default."};
  Bench b;
  const Options& o = b.o;
  describe(app, b.o);
  try {
    app.parse(argc, argv);
    readCameraYaml(b);
    applyOptions(b);
    refuseUnusable(b.cfg);
    b.cfg.inputSize = {b.seq->width(), b.seq->height()};
    b.gtPath = o.groundTruth.empty() ? b.seq->groundTruthBeside() : o.groundTruth;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kfusion-bench: " << e.what() << " (see kfusion-bench --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kfusion-bench: " << e.what() << "\n";
    return 1;
  }

  prepare(b);
  runAll(b);
  writeLog(b);
  const RunResult& first = b.runs.front();
  const std::size_t done = first.perFrame.size();  // frames processed (fewer when stopped)
  std::vector<StampedPose> estimate;
  for (std::size_t f = 0; f < done; ++f)
    estimate.push_back(toStamped(b.seq->stamp(f), first.poses[f]));
  if (!o.trajectoryFile.empty()) writeTumTrajectory(o.trajectoryFile, estimate);
  const nlohmann::ordered_json m = metricsJson(b, estimate);
  const std::size_t frames = b.frames, tracked = m["tracked"];
  const double computation = m["computation"];
  const auto& groundTruth = b.groundTruth;
  if (!o.metricsFile.empty()) {
    std::ofstream out(o.metricsFile);
    out << m.dump(2) << "\n";
    if (!out) throw std::runtime_error(o.metricsFile + ": write failed");
  }
  std::fprintf(stderr, "kfusion-bench: %zu frames, %zu tracked, computation %.3f s (%.4f s/frame)",
               frames, tracked, computation, computation / frames);
  if (!groundTruth.empty())
    std::fprintf(stderr, ", ATE RMSE %.4f m", m["ate"]["rmse"].get<double>());
  if (first.map)
    std::fprintf(stderr, ", map error median %.4f m over %zu points", first.map->median,
                 first.map->points);
  std::fprintf(stderr, "\n");
  return 0;
} catch (const std::exception& e) {
  std::cerr << "kfusion-bench: " << e.what() << "\n";
  return 1;
}
