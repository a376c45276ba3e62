// Depth input: a 16-bit depth PNG and a SLAMBench .raw, from any bytes (the first byte picks
// the reader). Either reads or throws std::runtime_error; never more memory than the file
// can describe.
#include <cstdint>
#include <stdexcept>

#include "fuzz_input.h"
#include "kfusion/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  try {
    if (data[0] & 1) {
      kfusion::readDepthPng(fuzz::asFile(data + 1, size - 1, "depth.png"));
    } else {
      kfusion::RawReader raw(fuzz::asFile(data + 1, size - 1, "seq.raw"));
      kfusion::DepthImage16 d;
      for (std::size_t f = 0; f < raw.frames() && f < 4; ++f) raw.readDepth(f, d);
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
