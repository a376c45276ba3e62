// What the engine reads back from workers and the database: metrics and evaluation JSON.
// Any bytes give a value or a kfgi::Error; a parsed value round-trips.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kfgi/error.h"
#include "kfgi/eval.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kfgi::CaseMetrics m = kfgi::metricsFromJson(text);
    const std::string again = kfgi::metricsToJson(m);
    if (kfgi::metricsToJson(kfgi::metricsFromJson(again)) != again) std::abort();
  } catch (const kfgi::Error&) {
  }
  try {
    kfgi::evaluationFromJson(text);
  } catch (const kfgi::Error&) {
  }
  return 0;
}
