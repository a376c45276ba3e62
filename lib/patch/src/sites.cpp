// Literal and operator edits: which values a site may take.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <regex>
#include <set>

#include "kfgi/patch.h"

namespace kfgi {

const std::vector<std::string>& operatorClass(const std::string& cls) {
  static const std::map<std::string, std::vector<std::string>> classes = {
      {"additive", {"+", "-"}},
      {"multiplicative", {"*", "/"}},
      {"relational", {"<", "<=", ">", ">="}},
      {"equality", {"==", "!="}},
      {"logical", {"&&", "||"}},
      {"additive-assign", {"+=", "-="}},
      {"multiplicative-assign", {"*=", "/="}},
  };
  static const std::vector<std::string> none;
  const auto it = classes.find(cls);
  return it == classes.end() ? none : it->second;
}

namespace {

enum class Family { Integer, Float, Double, Other };

struct LiteralType {
  Family family = Family::Other;
  std::string suffix;  // what an integer literal of the type ends in ("", "u", "l", "ul", ...)
  unsigned long long max = 0;  // an integer type's largest value
};

LiteralType literalType(const std::string& type) {
  if (type == "float") return {Family::Float, "f", 0};
  if (type == "double") return {Family::Double, "", 0};
  if (type == "int") return {Family::Integer, "", std::numeric_limits<int>::max()};
  if (type == "unsigned int") return {Family::Integer, "u", std::numeric_limits<unsigned>::max()};
  if (type == "long") return {Family::Integer, "l", std::numeric_limits<long>::max()};
  if (type == "unsigned long")
    return {Family::Integer, "ul", std::numeric_limits<unsigned long>::max()};
  if (type == "long long") return {Family::Integer, "ll", std::numeric_limits<long long>::max()};
  if (type == "unsigned long long")
    return {Family::Integer, "ull", std::numeric_limits<unsigned long long>::max()};
  return {};
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The value of a literal as written (any C++ spelling of its family), or nullopt.
bool valueOf(const std::string& text, Family family, long double& value) {
  std::string body = text;
  std::erase(body, '\'');
  if (family == Family::Integer) {
    while (!body.empty() && std::strchr("uUlL", body.back())) body.pop_back();
    if (body.empty()) return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(body.c_str(), &end, 0);
    if (errno || *end) return false;
    value = static_cast<long double>(v);
    return true;
  }
  if (!body.empty() && std::strchr("fFlL", body.back())) body.pop_back();
  errno = 0;
  char* end = nullptr;
  value = std::strtold(body.c_str(), &end);
  return !body.empty() && !errno && !*end && std::isfinite(value);
}

// Shortest decimal that reads back as the same value of the family, as a literal of it.
std::string spell(long double v, const LiteralType& t) {
  if (t.family == Family::Integer)
    return std::to_string(static_cast<unsigned long long>(v)) + t.suffix;
  char buf[64];
  for (int precision = 1; precision <= 21; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*Lg", precision, v);
    const long double back = std::strtold(buf, nullptr);
    const bool same = t.family == Family::Float
                          ? static_cast<float>(back) == static_cast<float>(v)
                          : static_cast<double>(back) == static_cast<double>(v);
    if (same) break;
  }
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + t.suffix;
}

}  // namespace

std::string literalProblem(const std::string& text, const std::string& type) {
  const LiteralType t = literalType(type);
  static const std::regex integer("(0|[1-9][0-9]*)([uU]?[lL]{0,2}|[lL]{1,2}[uU])");
  static const std::regex floating(
      "(([0-9]+\\.[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?|[0-9]+[eE][+-]?[0-9]+)([fFlL]?)");
  std::smatch m;
  long double v = 0;
  switch (t.family) {
    case Family::Integer:
      if (!std::regex_match(text, m, integer))
        return "'" + text + "' is not a decimal integer literal";
      if (lower(m[2].str()) != lower(t.suffix) &&
          !(lower(m[2].str()) == "lu" && t.suffix == "ul")) {
        return "'" + text + "' is not of type " + type + " (suffix '" + t.suffix + "')";
      }
      if (!valueOf(text, t.family, v) || v > static_cast<long double>(t.max))
        return "'" + text + "' does not fit " + type;
      return "";
    case Family::Float:
    case Family::Double:
      if (!std::regex_match(text, m, floating)) return "'" + text + "' is not a floating literal";
      if (lower(m[4].str()) != t.suffix)
        return "'" + text + "' is not of type " + type + " (suffix '" + t.suffix + "')";
      if (!valueOf(text, t.family, v) ||
          v > (t.family == Family::Float ? std::numeric_limits<float>::max()
                                         : std::numeric_limits<double>::max())) {
        return "'" + text + "' is out of range for " + type;
      }
      return "";
    case Family::Other:
      break;
  }
  return "literals of type " + type + " cannot be edited";
}

std::vector<std::string> sweepValues(const Site& site) {
  const LiteralType t = literalType(site.type);
  std::vector<std::string> out;
  long double v = 0;
  if (t.family == Family::Other || !valueOf(site.text, t.family, v)) return out;
  std::set<long double> seen{v};
  auto add = [&](long double w) {
    if (seen.insert(w).second) out.push_back(spell(w, t));
  };
  if (t.family == Family::Integer) {
    if (v + 1 <= static_cast<long double>(t.max)) add(v + 1);
    if (v >= 1) add(v - 1);
  } else if (v != 0) {
    const long double max = t.family == Family::Float ? std::numeric_limits<float>::max()
                                                      : std::numeric_limits<double>::max();
    for (long double scale : {0.5L, 0.75L, 0.9L, 1.1L, 1.25L, 1.5L, 2.0L}) {
      if (v * scale <= max) add(v * scale);
    }
  }
  return out;
}

std::vector<std::string> literalAlternatives(const Site& site, const Index& index) {
  const LiteralType t = literalType(site.type);
  std::vector<std::string> out;
  long double v = 0;
  if (t.family == Family::Other || !valueOf(site.text, t.family, v)) return out;
  std::set<long double> seen{v};
  auto add = [&](long double w, const std::string& text) {
    if (seen.insert(w).second) out.push_back(text);
  };
  for (const Site& other : index.sites) {
    long double w = 0;
    if (other.kind == "literal" && other.functionId == site.functionId && other.type == site.type &&
        valueOf(other.text, t.family, w) && literalProblem(other.text, site.type).empty()) {
      add(w, other.text);
    }
  }
  if (t.family == Family::Integer) {
    const long double max = static_cast<long double>(t.max);
    for (long double w : {v + 1, v - 1, v * 2, std::floor(v / 2)}) {
      if (w >= 0 && w <= max) add(w, spell(w, t));
    }
  } else if (v != 0) {
    const long double max = t.family == Family::Float ? std::numeric_limits<float>::max()
                                                      : std::numeric_limits<double>::max();
    for (long double w : {v * 0.5L, v * 0.75L, v * 1.5L, v * 2}) {
      if (w <= max) add(w, spell(w, t));
    }
  }
  return out;
}

}  // namespace kfgi
