// lib/patch's edit rules: which deletions and ingredients the scope and types allow.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "kfgi/db.h"
#include "kfgi/edit_rules.h"
#include "kfgi/error.h"
#include "kfgi/indexer.h"
#include "sample_index.h"

namespace fs = std::filesystem;

using namespace kfgi;
using namespace kfgi::testing;

TEST(EditRules, DeclarationsInUseCannotBeDeleted) {
  EditRules rules(sampleIndex());
  std::string why;
  EXPECT_FALSE(rules.canDelete(byText("int s = 0;"), &why));
  EXPECT_NE(why.find("'s' is used later"), std::string::npos) << why;
  EXPECT_TRUE(rules.canDelete(byText("--k;")));
  EXPECT_FALSE(rules.canDelete(byText("k < 3", "cond")));
  EXPECT_FALSE(rules.canDelete(byText("return twice(s) + sq;"), &why));
  EXPECT_NE(why.find("fall off its end"), std::string::npos) << why;
  EXPECT_FALSE(rules.canReplace(byText("return twice(s) + sq;"), byText("--k;")));
  // A replacement that declares the same name with the same type keeps the declaration.
  EXPECT_FALSE(rules.canReplace(byText("int k = 0;"), byText("--k;")));
}

TEST(EditRules, IngredientsMustFindTheirNamesInScope) {
  EditRules rules(sampleIndex());
  std::string why;
  EXPECT_FALSE(rules.canInsertBefore(byText("++global_counter;"), byText("s += values[i];"), &why));
  EXPECT_NE(why.find("not in scope"), std::string::npos) << why;
  // i lives only inside the loop.
  EXPECT_FALSE(rules.canInsertBefore(byText("int k = 0;"), byText("s += values[i];")));
  // k is declared after s: inserting a use of k before its declaration is refused.
  EXPECT_FALSE(rules.canInsertBefore(byText("int k = 0;"), byText("--k;")));
  EXPECT_TRUE(rules.canInsertBefore(byText("int sq;"), byText("--k;")));
  // Globals are visible everywhere in their file.
  EXPECT_TRUE(rules.canInsertBefore(byText("int sq;"), byText("++global_counter;")));
}

TEST(EditRules, ContextRules) {
  EditRules rules(sampleIndex());
  std::string why;
  // break escapes: only into a loop or a switch.
  EXPECT_FALSE(rules.canInsertBefore(byText("int sq;"), byText("break;"), &why));
  EXPECT_TRUE(rules.canInsertBefore(byText("--k;"), byText("break;")));
  // Conditions replace conditions only.
  EXPECT_TRUE(rules.canReplace(byText("k < 3", "cond"), byText("k > 0", "cond")));
  EXPECT_FALSE(rules.canReplace(byText("k < 3", "cond"), byText("--k;")));
  // A declaration may not be inserted where its name is already declared.
  EXPECT_FALSE(rules.canInsertBefore(byText("int sq;"), byText("int k = 0;"), &why));
  EXPECT_NE(why.find("already declared"), std::string::npos) << why;
  // Member code uses `this`: it cannot move into a free function.
  EXPECT_FALSE(rules.canInsertBefore(byText("int sq;"), byText("total += v;")));
}

// A declaration moved where its name is visible would hide that name from the statements after
// it: a local of an enclosing scope, a parameter, or a global used later. Refused, with the
// reason; one that hides nothing is allowed.
TEST(EditRules, DeclarationsMayNotHideAVisibleName) {
  static const Index index = rulesInput("shadow");
  const auto at = [&](const std::string& text) -> const Statement& { return byText(index, text); };
  EditRules rules(index);
  std::string why;
  EXPECT_FALSE(rules.canInsertBefore(at("total += i;"), at("int total = 0;"), &why));
  EXPECT_NE(why.find("'total' would hide the one declared at line 5"), std::string::npos) << why;
  EXPECT_FALSE(rules.canInsertBefore(at("total += i;"), at("int n = 2;"), &why));
  EXPECT_NE(why.find("'n' would hide the parameter"), std::string::npos) << why;
  EXPECT_FALSE(rules.canInsertBefore(at("total += level;"), at("int level = 1;"), &why));
  EXPECT_NE(why.find("'level' would hide the global that line 17 uses"), std::string::npos) << why;
  EXPECT_FALSE(rules.canReplace(at("total += i;"), at("int total = 0;")));
  // Nothing after `return total;` uses the global level, and no local of that name is visible.
  EXPECT_TRUE(rules.canInsertBefore(at("return total;"), at("int level = 1;"), &why)) << why;
  // Where the block's own declarations already stood it is still a redeclaration, also right
  // before the declaration itself (which stays), but not in its place.
  EXPECT_FALSE(rules.canInsertBefore(at("total -= n;"), at("int n = 2;"), &why));
  EXPECT_NE(why.find("already declared in that scope"), std::string::npos) << why;
  EXPECT_FALSE(rules.canInsertBefore(at("int total = 0;"), at("int total = 0;"), &why));
  EXPECT_NE(why.find("already declared in that scope"), std::string::npos) << why;
  EXPECT_FALSE(rules.canReplace(at("int n = 2;"), at("int total = 0;"), &why));
  EXPECT_NE(why.find("'total' would hide the one declared at line 5"), std::string::npos) << why;
}

// A template's type parameter is its own type: T of one template is not U of another, though
// Clang spells both by position ("type-parameter-0-0"). Within one template they still match.
TEST(EditRules, TypeParametersOfDifferentTemplatesDiffer) {
  static const Index index = rulesInput("templates");
  const auto at = [&](const std::string& text) -> const Statement& { return byText(index, text); };
  EditRules rules(index);
  std::string why;
  EXPECT_FALSE(rules.canReplace(at("r -= a;"), at("r += a;"), &why));
  EXPECT_NE(why.find("'r' is second::U at the target, first::T in the ingredient"),
            std::string::npos)
      << why;
  EXPECT_TRUE(rules.canInsertBefore(at("return r;"), at("r += a;"), &why)) << why;
}
