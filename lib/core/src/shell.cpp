#include "kfgi/shell.h"

namespace kfgi {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string shellLine(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& w : words) {
    if (!line.empty()) line += ' ';
    line += shellQuote(w);
  }
  return line;
}

}  // namespace kfgi
