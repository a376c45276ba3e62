// The unit tests' sample index (test/data/index/sample.cpp) and the edit rules' inputs
// (test/data/rules/NAME.cpp), indexed by the real indexer; for test_index, test_edit_rules and
// test_db.
#pragma once

#include <stdexcept>
#include <string>

#include "kfgi/indexer.h"

namespace kfgi::testing {

inline const Index& sampleIndex() {
  static const Index index = [] {
    IndexOptions o;
    o.paths = {KFGI_SRC "/test/data/index/sample.cpp"};
    o.projectRoot = KFGI_SRC;
    o.targetName = "sample";
    o.functions["sum"] = {"sum", "compute"};
    IndexReport r = indexSources(o);
    return r.index;
  }();
  return index;
}

inline const Statement& byText(const Index& index, const std::string& text,
                               const std::string& slot = "stmt") {
  for (const auto& s : index.statements) {
    if (s.text == text && toString(s.slot) == slot) return s;
  }
  throw std::runtime_error("no statement '" + text + "'");
}

inline const Statement& byText(const std::string& text, const std::string& slot = "stmt") {
  return byText(sampleIndex(), text, slot);
}

// The index of one of the edit rules' inputs, test/data/rules/NAME.cpp.
inline Index rulesInput(const std::string& name) {
  IndexOptions o;
  o.paths = {KFGI_SRC "/test/data/rules/" + name + ".cpp"};
  o.projectRoot = KFGI_SRC;
  o.targetName = name;
  return indexSources(o).index;
}

}  // namespace kfgi::testing
