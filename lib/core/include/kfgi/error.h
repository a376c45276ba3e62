// The one error type of the engine: a message that names the input and what was wrong.
// Libraries throw it; tools print it and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace kfgi {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace kfgi
