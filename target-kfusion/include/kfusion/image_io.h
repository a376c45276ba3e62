// Reading and writing the image formats of the benchmark world: 16-bit greyscale depth PNGs
// (TUM / ICL-NUIM: 5000 units per metre, 0 = missing), 8-bit RGB PNGs, and SLAMBench 1 `.raw`.
// Errors are std::runtime_error naming the file and the problem. PNGs go through OpenCV's
// imgcodecs (the field's loader: 16-bit depth read unchanged, written losslessly); none of this
// is in the translation unit kfgi mutates.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace kfusion {

struct DepthImage16 {
  unsigned width = 0, height = 0;
  std::vector<std::uint16_t> pixels;  // row-major
};

struct RgbImage {
  unsigned width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, 3 bytes per pixel
};

void writeDepthPng(const std::string& path, const DepthImage16& image);
DepthImage16 readDepthPng(const std::string& path);  // refuses anything but 16-bit greyscale
void writeRgbPng(const std::string& path, const RgbImage& image);
// `rgba`: width x height pixels of 4 bytes (R, G, B, A), row-major; the alpha is dropped.
void writeRgbaPng(const std::string& path, const std::uint8_t* rgba, unsigned width,
                  unsigned height);
// A contact sheet: rows of images, each in a cell the size of the largest, `gap` white pixels
// between cells.
RgbImage tileImages(const std::vector<std::vector<RgbImage>>& rows, unsigned gap);

// SLAMBench 1 `.raw`: per frame uint32 w, uint32 h, w*h uint16 depth (mm), uint32 w, uint32 h,
// w*h*3 uint8 RGB; no header. Little-endian, as SLAMBench writes it on x86.
class RawWriter {
 public:
  explicit RawWriter(const std::string& path);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;
  void write(const DepthImage16& depthMm, const RgbImage& rgb);
  void close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

class RawReader {
 public:
  explicit RawReader(const std::string& path);
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;
  // Frame count and size come from the first frame header and the file size; a file whose
  // size is not a whole number of frames is reported as truncated.
  std::size_t frames() const { return frames_; }
  unsigned width() const { return width_; }
  unsigned height() const { return height_; }
  // Reads frame i's depth in millimetres.
  void readDepth(std::size_t frame, DepthImage16& depthMm);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::size_t frames_ = 0;
  unsigned width_ = 0, height_ = 0;
};

}  // namespace kfusion
