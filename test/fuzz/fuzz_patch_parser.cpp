// The patch text parser: any bytes give a Patch or a kfgi::Error, and a parsed patch prints
// back to text that parses to the same edits.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kfgi/error.h"
#include "kfgi/patch.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  kfgi::Patch p;
  try {
    p = kfgi::parsePatch(text, "fuzz.patch");
  } catch (const kfgi::Error&) {
    return 0;
  }
  const std::string printed = kfgi::printPatch(p);
  if (kfgi::printPatch(kfgi::parsePatch(printed, "printed")) != printed) std::abort();
  return 0;
}
