// Target configs: any file gives a TargetConfig or a kfgi::Error naming it.
#include <cstdint>

#include "fuzz_input.h"
#include "kfgi/config.h"
#include "kfgi/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::asFile(data, size, "target.yaml");
  try {
    kfgi::loadTargetConfig(path);
  } catch (const kfgi::Error&) {
  }
  return 0;
}
