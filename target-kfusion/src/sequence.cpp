#include "kfusion/sequence.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace kfusion {

namespace {
CameraFile readCameraFileChecked(const std::string& path) {
  CameraFile c;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  if (root && !root.IsNull() && !root.IsMap())
    throw std::runtime_error(path + ": must be a mapping of camera settings");
  if (root.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (!seen.insert(key).second)
        throw std::runtime_error(path + ": key '" + key + "' is given twice");
    }
  }
  // which: 0 any finite number, 1 above 0, 2 not 0.
  auto value = [&](const YAML::Node& node, const std::string& key, int which) {
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": '" + key + "' must be a number");
    }
    if (!std::isfinite(v) || (which == 1 && !(v > 0)) || (which == 2 && v == 0)) {
      throw std::runtime_error(path + ": '" + key + "' is " + node.as<std::string>() +
                               "; it must be a finite number" +
                               (which == 1   ? " above 0"
                                : which == 2 ? " other than 0"
                                             : ""));
    }
    return v;
  };
  auto number = [&](const YAML::Node& n, const char* key, int which = 0) -> std::optional<double> {
    if (!n || !n.IsMap() || !n[key]) return std::nullopt;
    return value(n[key], key, which);
  };
  c.fx = number(root, "fx", 1);
  c.fy = number(root, "fy", 2);  // real ICL-NUIM: negative
  c.cx = number(root, "cx");
  c.cy = number(root, "cy");
  c.depthScale = number(root, "depth_scale", 1);
  for (const char* key : {"width", "height"}) {
    const auto v = number(root, key, 1);
    if (v && *v != std::floor(*v))
      throw std::runtime_error(path + ": '" + key + "' must be a whole number of pixels");
  }
  if (root["sequence"]) c.sequence = root["sequence"].as<std::string>();
  if (root["scene"]) c.scene = root["scene"].as<std::string>();
  if (const YAML::Node k = root["kfusion"]) {
    c.volumeSize = number(k, "volume_size", 1);
    if (const YAML::Node p = k["initial_pose_factor"]) {
      if (!p.IsSequence() || p.size() != 3) {
        throw std::runtime_error(path +
                                 ": 'kfusion.initial_pose_factor' must be a list of 3 numbers");
      }
      std::array<double, 3> f{};
      for (std::size_t i = 0; i < 3; ++i) f[i] = value(p[i], "kfusion.initial_pose_factor", 0);
      c.initialPoseFactor = f;
    }
  }
  return c;
}
}  // namespace

CameraFile readCameraFile(const std::string& path) {
  try {
    return readCameraFileChecked(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.msg);
  }
}

namespace {

std::string besideIfExists(const fs::path& dir, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (fs::exists(dir / n)) return (dir / n).string();
  }
  return "";
}

class TumFolder final : public DepthSequence {
 public:
  TumFolder(const fs::path& dir, double scale) : dir_(dir), scale_(scale) {
    const fs::path list = dir / "depth.txt";
    std::ifstream in(list);
    if (!in)
      throw std::runtime_error(list.string() +
                               ": cannot open (an ICL-NUIM/TUM folder needs depth.txt)");
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      std::istringstream ss(line);
      double stamp;
      std::string file;
      if (!(ss >> stamp >> file)) {
        throw std::runtime_error(list.string() + ":" + std::to_string(lineNo) +
                                 ": expected 'timestamp filename'");
      }
      stamps_.push_back(stamp);
      files_.push_back((dir / file).string());
    }
    if (files_.empty()) throw std::runtime_error(list.string() + ": lists no depth images");
    const DepthImage16 first = readDepthPng(files_[0]);
    width_ = first.width;
    height_ = first.height;
  }
  std::size_t frames() const override { return files_.size(); }
  unsigned width() const override { return width_; }
  unsigned height() const override { return height_; }
  double stamp(std::size_t i) const override { return stamps_[i]; }
  void read(std::size_t i, std::vector<std::uint16_t>& mm) override {
    const DepthImage16 img = readDepthPng(files_[i]);
    if (img.width != width_ || img.height != height_) {
      throw std::runtime_error(files_[i] + ": size " + std::to_string(img.width) + "x" +
                               std::to_string(img.height) + " differs from the first frame's " +
                               std::to_string(width_) + "x" + std::to_string(height_));
    }
    mm.resize(img.pixels.size());
    const double toMm = 1000.0 / scale_;
    for (std::size_t k = 0; k < mm.size(); ++k) {
      mm[k] = static_cast<std::uint16_t>(std::lround(img.pixels[k] * toMm));
    }
  }
  std::string groundTruthBeside() const override {
    return besideIfExists(dir_, {"groundtruth.txt", "groundtruth.freiburg"});
  }
  std::string name() const override { return dir_.filename().string(); }

 private:
  fs::path dir_;
  double scale_;
  std::vector<double> stamps_;
  std::vector<std::string> files_;
  unsigned width_ = 0, height_ = 0;
};

class RawFile final : public DepthSequence {
 public:
  explicit RawFile(const fs::path& path) : path_(path), reader_(path.string()) {}
  std::size_t frames() const override { return reader_.frames(); }
  unsigned width() const override { return reader_.width(); }
  unsigned height() const override { return reader_.height(); }
  double stamp(std::size_t i) const override { return i / 30.0; }  // .raw has no stamps: 30 Hz
  void read(std::size_t i, std::vector<std::uint16_t>& mm) override {
    reader_.readDepth(i, img_);
    mm.swap(img_.pixels);
  }
  std::string groundTruthBeside() const override {
    const fs::path dir = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
    std::string own = path_.string() + ".gt.txt";
    if (fs::exists(own)) return own;
    return besideIfExists(dir, {"groundtruth.txt"});
  }
  std::string name() const override { return path_.stem().string(); }

 private:
  fs::path path_;
  mutable RawReader reader_;
  DepthImage16 img_;
};

}  // namespace

std::unique_ptr<DepthSequence> openDepthSequence(const std::string& path, double depthScale) {
  const fs::path p(path);
  if (!fs::exists(p)) throw std::runtime_error(path + ": no such file or folder");
  if (fs::is_directory(p)) return std::make_unique<TumFolder>(p, depthScale);
  if (p.extension() == ".raw") return std::make_unique<RawFile>(p);
  throw std::runtime_error(path + ": not an ICL-NUIM/TUM folder or a .raw file");
}

}  // namespace kfusion
