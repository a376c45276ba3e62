#include "kfgi/text_file.h"

#include <fstream>

#include "kfgi/error.h"

namespace kfgi {

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error(path.string() + ": write failed");
}

}  // namespace kfgi
