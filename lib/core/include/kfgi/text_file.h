// Files written whole: a run folder's, a report's, a worker's patch files.
#pragma once

#include <filesystem>
#include <string>

namespace kfgi {

// Writes `text` to `path` whole, or throws Error naming the file.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace kfgi
