// camera.yaml beside a sequence: any file gives camera settings or a std::runtime_error.
#include <cstdint>
#include <stdexcept>

#include "fuzz_input.h"
#include "kfusion/sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    kfusion::readCameraFile(fuzz::asFile(data, size, "camera.yaml"));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
