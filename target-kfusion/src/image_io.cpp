#include "kfusion/image_io.h"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace kfusion {

namespace {

struct PngError {
  char message[256] = "unknown libpng error";
};

void pngErrorFn(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", msg);
  png_longjmp(png, 1);
}
void pngWarningFn(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Writes rows of `bytesPerRow` bytes; 16-bit samples must already be big-endian.
void writePng(const std::string& path, unsigned w, unsigned h, int bitDepth, int colorType,
              const std::vector<std::uint8_t>& rows, std::size_t bytesPerRow) {
  FilePtr f(std::fopen(path.c_str(), "wb"));
  if (!f) throw std::runtime_error(path + ": cannot create file: " + std::strerror(errno));
  PngError err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngErrorFn, pngWarningFn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": out of memory in libpng");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": PNG write failed: " + err.message);
  }
  png_init_io(png, f.get());
  // Fast, deterministic settings: the same image always gives the same bytes.
  png_set_compression_level(png, 1);
  png_set_IHDR(png, info, w, h, bitDepth, colorType, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (unsigned y = 0; y < h; ++y) {
    png_write_row(png, rows.data() + y * bytesPerRow);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0) throw std::runtime_error(path + ": write failed");
}

}  // namespace

void writeDepthPng(const std::string& path, const DepthImage16& image) {
  std::vector<std::uint8_t> rows(image.pixels.size() * 2);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    rows[2 * i] = static_cast<std::uint8_t>(image.pixels[i] >> 8);
    rows[2 * i + 1] = static_cast<std::uint8_t>(image.pixels[i] & 0xff);
  }
  writePng(path, image.width, image.height, 16, PNG_COLOR_TYPE_GRAY, rows, image.width * 2);
}

void writeRgbPng(const std::string& path, const RgbImage& image) {
  writePng(path, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, image.pixels, image.width * 3);
}

DepthImage16 readDepthPng(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error(path + ": cannot open depth image: " + std::strerror(errno));
  std::uint8_t sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    throw std::runtime_error(path + ": not a PNG file");
  }
  // What libpng's longjmp may skip over lives on the heap behind a pointer set before setjmp,
  // so that the throw after it frees everything (a vector made after setjmp would leak).
  struct State {
    PngError err;
    DepthImage16 image;
    std::vector<std::uint8_t> row;
  };
  const auto st = std::make_unique<State>();
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &st->err, pngErrorFn, pngWarningFn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": out of memory in libpng");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": corrupt PNG: " + st->err.message);
  }
  // No depth camera makes more than 16384 x 16384 pixels; a header claiming more is corrupt.
  png_set_user_limits(png, 16384, 16384);
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int bitDepth = png_get_bit_depth(png, info);
  const int colorType = png_get_color_type(png, info);
  if (bitDepth != 16 || colorType != PNG_COLOR_TYPE_GRAY) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": expected a 16-bit greyscale depth PNG, got " +
                             std::to_string(bitDepth) + "-bit " +
                             (colorType == PNG_COLOR_TYPE_GRAY ? "greyscale" : "colour"));
  }
  if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": interlaced depth PNGs are not supported");
  }
  DepthImage16& image = st->image;
  image.width = png_get_image_width(png, info);
  image.height = png_get_image_height(png, info);
  st->row.resize(static_cast<std::size_t>(image.width) * 2);
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (unsigned y = 0; y < image.height; ++y) {
    png_read_row(png, st->row.data(), nullptr);
    std::uint16_t* out = image.pixels.data() + static_cast<std::size_t>(y) * image.width;
    for (unsigned x = 0; x < image.width; ++x) {
      out[x] = static_cast<std::uint16_t>((st->row[2 * x] << 8) | st->row[2 * x + 1]);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return std::move(image);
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
