// Search configs: any file gives settings or a kfgi::Error naming it.
#include <cstdint>

#include "fuzz_input.h"
#include "kfgi/error.h"
#include "kfgi/search.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::asFile(data, size, "search.yaml");
  try {
    kfgi::loadSearchConfig(path);
  } catch (const kfgi::Error&) {
  }
  return 0;
}
