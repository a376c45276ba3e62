// The rules an edit must keep to be made: names in scope with their types, statements in the
// slots they fit, declarations still there for what uses them.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "kfgi/index_model.h"

namespace kfgi {

// May an edit be made? Each answer comes with the reason when it is no.
class EditRules {
 public:
  explicit EditRules(const Index& index);
  bool canDelete(const Statement& a, std::string* why = nullptr) const;
  bool canInsertBefore(const Statement& a, const Statement& b, std::string* why = nullptr) const;
  bool canReplace(const Statement& a, const Statement& b, std::string* why = nullptr) const;

 private:
  bool isFinalReturn(const Statement& a) const;
  bool namesVisible(const Statement& a, const Statement& b, std::string* why) const;
  // replacing: A goes (its own declarations no longer count), else B goes before it.
  bool contextFits(const Statement& a, const Statement& b, bool replacing, std::string* why) const;
  bool declarationFits(const Statement& a, const NameRef& declared, bool replacing,
                       std::string* why) const;
  bool declarationsStillNeeded(const Statement& a, const Statement* keeps, std::string* why) const;
  const Index& index_;
  std::unordered_map<int, std::vector<const Declaration*>> declsByFunction_;
  std::unordered_map<int, std::vector<const Statement*>> statementsByFunction_;
};

}  // namespace kfgi
