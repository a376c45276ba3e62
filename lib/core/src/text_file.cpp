#include "kfgi/text_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "kfgi/error.h"

namespace kfgi {

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    throw Error(path.string() + ": write failed" +
                (errno ? std::string(": ") + std::strerror(errno) : std::string()));
  }
}

void replaceTextFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path beside = path;
  beside += ".tmp-" + std::to_string(getpid());
  try {
    writeTextFile(beside, text);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(beside, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(beside, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(beside, ignored);
    throw Error(path.string() + ": cannot replace it: " + ec.message());
  }
}

namespace {
// The length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates,
// nothing above U+10FFFF), or 0.
std::size_t utf8Length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  }
  return n;
}
}  // namespace

std::string printableUtf8(const std::string& bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = utf8Length(bytes, i);
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(bytes[i]));
      out += hex;
      ++i;
    } else {
      out.append(bytes, i, n);
      i += n;
    }
  }
  return out;
}

std::string shownText(const std::string& bytes, std::size_t max) {
  const std::string cut = bytes.size() > max ? bytes.substr(0, max) : bytes;
  std::string out;
  for (const char ch : printableUtf8(cut)) {
    const auto b = static_cast<unsigned char>(ch);
    if (b == '\r') {
      out += "\\r";
    } else if ((b < 0x20 && b != '\n' && b != '\t') || b == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      out += hex;
    } else {
      out += ch;
    }
  }
  if (bytes.size() > max) out += "... (" + std::to_string(bytes.size()) + " bytes in all)";
  return out;
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

}  // namespace kfgi
