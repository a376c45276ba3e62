// Files written whole (a run folder's, a report's, a worker's patch files, a variant's sources)
// and text from programs made fit to show and to store as JSON.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace kfgi {

// Writes `text` to `path` whole (flushed and closed), or throws Error naming the file and the
// system's reason (No space left on device, say).
void writeTextFile(const std::filesystem::path& path, const std::string& text);
// The same, atomically: written beside `path` (PATH.tmp-PID), then renamed over it, so `path`
// holds either its old bytes or all of the new ones, whenever the process dies.
void replaceTextFile(const std::filesystem::path& path, const std::string& text);

// `bytes` as valid UTF-8: every byte that is not part of a well-formed UTF-8 sequence written as
// \xNN (and a backslash as it was). A program's or checker's message may hold any bytes; JSON and
// terminals take only UTF-8.
std::string printableUtf8(const std::string& bytes);

// Text from outside (a name, a program's message) as a message shows it: printableUtf8, every
// control byte but newline and tab escaped (\r, \x1B: a terminal shows no ESC sequence), and
// cut at `max` bytes with the length it had ("... (N bytes in all)").
std::string shownText(const std::string& bytes, std::size_t max = 200);

// A line of a CSV file kfgi writes (no quoted fields) split at its commas: "a,,b" is {"a", "",
// "b"}; a trailing comma ends the last field, "a," is {"a"}.
std::vector<std::string> csvFields(const std::string& line);

}  // namespace kfgi
