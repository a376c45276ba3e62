#include "kfgi/outcome.h"

#include "kfgi/error.h"
#include "kfgi/names.h"

namespace kfgi {

namespace {

const std::array<std::string, 10>& outcomeWords() {
  static const std::array<std::string, 10> words = {
      "ok",        "build_failed",       "timeout",      "crashed",   "bad_exit", "bad_metrics",
      "not_valid", "too_many_untracked", "wrong_output", "bad_output"};
  return words;
}

}  // namespace

const std::string& toString(Outcome outcome) { return wordOf(outcomeWords(), outcome); }

std::optional<Outcome> outcomeNamed(std::string_view word) {
  return enumOf<Outcome>(outcomeWords(), word);
}

Outcome outcomeFrom(std::string_view word, const std::string& where) {
  if (auto o = outcomeNamed(word)) return *o;
  throw Error(where + ": unknown outcome '" + std::string(word) + "' (one of " +
              wordList(outcomeWords()) + ")");
}

}  // namespace kfgi
