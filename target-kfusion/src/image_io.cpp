#include "kfusion/image_io.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace kfusion {

namespace {

// OpenCV may run a conversion on a thread pool; the benchmark times its pipelines on one thread
// and nothing here is large, so every call stays on the caller's thread.
void singleThreaded() {
  static const bool once = [] {
    cv::setNumThreads(0);
    return true;
  }();
  (void)once;
}

// Fast, deterministic settings: the same image always gives the same bytes.
void writePng(const std::string& path, const cv::Mat& image) {
  singleThreaded();
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": PNG write failed: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG file (OpenCV's imwrite failed)");
}

// An RGB image as the BGR matrix imgcodecs writes.
cv::Mat toBgr(const RgbImage& image) {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::invalid_argument("RgbImage: pixel count does not match its size");
  const cv::Mat rgb(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

std::string describe(const cv::Mat& m) {
  const int depth = m.depth();
  const std::string bits = depth == CV_8U || depth == CV_8S     ? "8-bit"
                           : depth == CV_16U || depth == CV_16S ? "16-bit"
                                                                : "floating-point";
  return bits + (m.channels() == 1 ? " greyscale" : " colour");
}

}  // namespace

void writeDepthPng(const std::string& path, const DepthImage16& image) {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument(path + ": depth image's pixel count does not match its size");
  const cv::Mat depth(static_cast<int>(image.height), static_cast<int>(image.width), CV_16UC1,
                      const_cast<std::uint16_t*>(image.pixels.data()));
  writePng(path, depth);
}

void writeRgbPng(const std::string& path, const RgbImage& image) {
  singleThreaded();
  writePng(path, toBgr(image));
}

void writeRgbaPng(const std::string& path, const std::uint8_t* rgba, unsigned width,
                  unsigned height) {
  singleThreaded();
  const cv::Mat in(static_cast<int>(height), static_cast<int>(width), CV_8UC4,
                   const_cast<std::uint8_t*>(rgba));
  cv::Mat bgr;
  cv::cvtColor(in, bgr, cv::COLOR_RGBA2BGR);
  writePng(path, bgr);
}

RgbImage tileImages(const std::vector<std::vector<RgbImage>>& rows, unsigned gap) {
  unsigned cellW = 0, cellH = 0, columns = 0;
  for (const auto& row : rows) {
    columns = std::max(columns, static_cast<unsigned>(row.size()));
    for (const auto& img : row) {
      cellW = std::max(cellW, img.width);
      cellH = std::max(cellH, img.height);
    }
  }
  RgbImage sheet;
  sheet.width = columns * (cellW + gap);
  sheet.height = static_cast<unsigned>(rows.size()) * (cellH + gap);
  sheet.pixels.assign(static_cast<std::size_t>(sheet.width) * sheet.height * 3, 255);
  cv::Mat out(static_cast<int>(sheet.height), static_cast<int>(sheet.width), CV_8UC3,
              sheet.pixels.data());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const RgbImage& img = rows[r][c];
      if (img.pixels.size() != static_cast<std::size_t>(img.width) * img.height * 3)
        throw std::invalid_argument("tileImages: an image's pixel count does not match its size");
      const cv::Mat cell(static_cast<int>(img.height), static_cast<int>(img.width), CV_8UC3,
                         const_cast<std::uint8_t*>(img.pixels.data()));
      cell.copyTo(
          out(cv::Rect(static_cast<int>(c * (cellW + gap)), static_cast<int>(r * (cellH + gap)),
                       static_cast<int>(img.width), static_cast<int>(img.height))));
    }
  }
  return sheet;
}

DepthImage16 readDepthPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open depth image: " + std::strerror(errno));
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin()))
    throw std::runtime_error(path + ": not a PNG file");
  // No depth camera makes more than 16384 x 16384 pixels; a header claiming more is corrupt
  // (IHDR's width and height are the big-endian words at bytes 16 and 20).
  if (bytes.size() >= 24) {
    auto word = [&](std::size_t at) {
      return (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) |
             (std::uint32_t{bytes[at + 2]} << 8) | std::uint32_t{bytes[at + 3]};
    };
    if (word(16) > 16384 || word(20) > 16384)
      throw std::runtime_error(path + ": corrupt PNG: image size " + std::to_string(word(16)) +
                               "x" + std::to_string(word(20)) + " exceeds 16384x16384");
  }
  singleThreaded();
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": corrupt PNG: " + e.what());
  }
  if (m.empty()) throw std::runtime_error(path + ": corrupt PNG: OpenCV could not decode it");
  if (m.type() != CV_16UC1)
    throw std::runtime_error(path + ": expected a 16-bit greyscale depth PNG, got " + describe(m));
  DepthImage16 image;
  image.width = static_cast<unsigned>(m.cols);
  image.height = static_cast<unsigned>(m.rows);
  image.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int y = 0; y < m.rows; ++y) {
    const auto* row = m.ptr<std::uint16_t>(y);
    std::copy(row, row + m.cols, image.pixels.begin() + static_cast<std::ptrdiff_t>(y) * m.cols);
  }
  return image;
}

RawWriter::RawWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error(path + ": cannot create file: " + std::strerror(errno));
}

RawWriter::~RawWriter() {
  if (file_) std::fclose(file_);
}

void RawWriter::write(const DepthImage16& depthMm, const RgbImage& rgb) {
  const std::uint32_t dw = depthMm.width, dh = depthMm.height, cw = rgb.width, ch = rgb.height;
  bool ok = std::fwrite(&dw, 4, 1, file_) == 1 && std::fwrite(&dh, 4, 1, file_) == 1 &&
            std::fwrite(depthMm.pixels.data(), 2, depthMm.pixels.size(), file_) ==
                depthMm.pixels.size() &&
            std::fwrite(&cw, 4, 1, file_) == 1 && std::fwrite(&ch, 4, 1, file_) == 1 &&
            std::fwrite(rgb.pixels.data(), 1, rgb.pixels.size(), file_) == rgb.pixels.size();
  if (!ok) throw std::runtime_error(path_ + ": write failed");
}

void RawWriter::close() {
  if (file_ && std::fclose(file_) != 0) {
    file_ = nullptr;
    throw std::runtime_error(path_ + ": write failed");
  }
  file_ = nullptr;
}

RawReader::RawReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw std::runtime_error(path + ": cannot open .raw file: " + std::strerror(errno));
  try {
    std::uint32_t wh[2];
    if (std::fread(wh, 4, 2, file_) != 2)
      throw std::runtime_error(path + ": truncated .raw file (no frame header)");
    width_ = wh[0];
    height_ = wh[1];
    if (width_ == 0 || height_ == 0 || width_ > 8192 || height_ > 8192) {
      throw std::runtime_error(path + ": not a SLAMBench .raw file (frame size " +
                               std::to_string(width_) + "x" + std::to_string(height_) + ")");
    }
    std::fseek(file_, 0, SEEK_END);
    const long size = std::ftell(file_);
    const std::size_t frameBytes = 16 + 5ull * width_ * height_;
    if (size < 0 || static_cast<std::size_t>(size) % frameBytes != 0) {
      throw std::runtime_error(path + ": truncated .raw file (" + std::to_string(size) +
                               " bytes is not a whole number of " + std::to_string(width_) + "x" +
                               std::to_string(height_) + " frames of " +
                               std::to_string(frameBytes) + " bytes)");
    }
    frames_ = static_cast<std::size_t>(size) / frameBytes;
  } catch (...) {
    // (The destructor does not run for a constructor that throws.)
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

RawReader::~RawReader() {
  if (file_) std::fclose(file_);
}

void RawReader::readDepth(std::size_t frame, DepthImage16& depthMm) {
  const std::size_t frameBytes = 16 + 5ull * width_ * height_;
  if (frame >= frames_) throw std::runtime_error(path_ + ": no frame " + std::to_string(frame));
  std::fseek(file_, static_cast<long>(frame * frameBytes), SEEK_SET);
  std::uint32_t wh[2];
  if (std::fread(wh, 4, 2, file_) != 2 || wh[0] != width_ || wh[1] != height_) {
    throw std::runtime_error(path_ + ": frame " + std::to_string(frame) +
                             " has a different size from frame 0");
  }
  depthMm.width = width_;
  depthMm.height = height_;
  depthMm.pixels.resize(static_cast<std::size_t>(width_) * height_);
  if (std::fread(depthMm.pixels.data(), 2, depthMm.pixels.size(), file_) != depthMm.pixels.size()) {
    throw std::runtime_error(path_ + ": truncated .raw file in frame " + std::to_string(frame));
  }
}

}  // namespace kfusion
