#include "kfgi/outcome.h"

#include "kfgi/error.h"
#include "kfgi/names.h"

namespace kfgi {

namespace {

const std::array<std::string, 9>& outcomeWords() {
  static const std::array<std::string, 9> words = {"ok",        "build_failed", "timeout",
                                                   "crashed",   "bad_exit",     "bad_metrics",
                                                   "not_valid", "wrong_output", "bad_output"};
  return words;
}

// What databases and run folders written before the `valid` rule was the only validity rule call
// a run it rejected.
constexpr std::string_view kOlderNotValid = "too_many_untracked";

}  // namespace

const std::string& toString(Outcome outcome) { return wordOf(outcomeWords(), outcome); }

std::optional<Outcome> outcomeNamed(std::string_view word) {
  if (word == kOlderNotValid) return Outcome::NotValid;
  return enumOf<Outcome>(outcomeWords(), word);
}

Outcome outcomeFrom(std::string_view word, const std::string& where) {
  if (auto o = outcomeNamed(word)) return *o;
  throw Error(where + ": unknown outcome '" + std::string(word) + "' (one of " +
              wordList(outcomeWords()) + ")");
}

}  // namespace kfgi
