// Shell lines the engine builds (a case's prepare command, ninja's commands, gnuplot, GNU
// Parallel's jobs): every word quoted by the one function here, so a path with a space or a
// quote is one word.
#pragma once

#include <string>
#include <vector>

namespace kfgi {

// `s` as one word for /bin/sh: '...', each embedded ' written '\''.
std::string shellQuote(const std::string& s);
// The words quoted and joined by spaces: a command line /bin/sh runs as the words themselves.
std::string shellLine(const std::vector<std::string>& words);

}  // namespace kfgi
