// The words the engine's enums are written as wherever they are stored or shown (the database,
// the evaluations' JSON, the run folder, configs, reports): one table per enum, in the order of
// its enumerators. Code compares the enums; only the edges convert.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace kfgi {

template <class Enum, std::size_t N>
const std::string& wordOf(const std::array<std::string, N>& words, Enum value) {
  return words.at(static_cast<std::size_t>(value));
}

template <class Enum, std::size_t N>
std::optional<Enum> enumOf(const std::array<std::string, N>& words, std::string_view word) {
  for (std::size_t i = 0; i < N; ++i) {
    if (words[i] == word) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

// "a, b or c": the words, for an error that lists what is allowed.
template <std::size_t N>
std::string wordList(const std::array<std::string, N>& words) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out.append(i + 1 == N ? " or " : ", ");
    out.append(words[i]);
  }
  return out;
}

}  // namespace kfgi
