// lib/index: what the indexer records of a source file.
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

TEST(Indexer, RangesAreExactAndIncludeTheSemicolon) {
  const Index& index = sampleIndex();
  ASSERT_EQ(index.files.size(), 1u);
  const std::string& src = index.files[0].content;
  for (const auto& s : index.statements) {
    EXPECT_EQ(src.substr(s.begin, s.end - s.begin), s.text) << s.id;
    if (s.slot == Slot::Stmt && s.kind != "if" && s.kind != "for" && s.kind != "while" &&
        s.kind != "switch" && s.kind != "do") {
      EXPECT_EQ(s.text.back(), ';') << s.text;
    }
  }
  EXPECT_EQ(byText("do {\n    --k;\n  } while (k > 0);").kind, "do");
  EXPECT_EQ(byText("i < n", "for_cond").loopDepth, 0);
  EXPECT_EQ(byText("s += values[i];").loopDepth, 1);
  const Function* f = index.findFunction(byText("int s = 0;").functionId);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->kernel, "sum");
  EXPECT_EQ(f->pipeline, "compute");
}

namespace {
std::vector<std::string> namesOf(const std::vector<NameRef>& refs) {
  std::vector<std::string> out;
  for (const auto& r : refs) out.push_back(r.name + ":" + r.type + (r.isLocal ? ":local" : ""));
  return out;
}
}  // namespace

// The parts of a for, if, while and do are slots of their own, under the statement they belong
// to: a condition may be replaced by a condition only.
TEST(Indexer, ControlPartsAreSlotsUnderTheirStatement) {
  const Statement& loop = byText(
      "for (int i = 0; i < n; ++i) {\n    if (values[i] < 0) continue;\n    s += values[i];\n  }");
  EXPECT_EQ(loop.kind, "for");
  const Statement& init = byText("int i = 0", "for_init");
  EXPECT_EQ(init.kind, "decl");
  EXPECT_EQ(init.parentId, loop.id);
  EXPECT_EQ(byText("i < n", "for_cond").parentId, loop.id);
  EXPECT_EQ(byText("++i", "for_inc").parentId, loop.id);
  const Statement& skip = byText("if (values[i] < 0) continue;");
  EXPECT_EQ(byText("values[i] < 0", "cond").parentId, skip.id);
  EXPECT_EQ(byText("k < 3", "cond").parentId, byText("while (k < 3) k++;").id);
  const Statement* doLoop = sampleIndex().findStatement(byText("k > 0", "cond").parentId);
  ASSERT_NE(doLoop, nullptr);
  EXPECT_EQ(doLoop->kind, "do");
  // A branch that is not a block is part of its if, not a statement of its own.
  for (const auto& s : sampleIndex().statements) EXPECT_NE(s.text, "continue;");
}

// Each statement's names, with their types as written and whether they are the function's own
// (locals and parameters), and what it declares: what the edit rules check an ingredient by.
TEST(Indexer, NamesInScopeWithTheirTypes) {
  EXPECT_EQ(namesOf(byText("s += values[i];").uses),
            (std::vector<std::string>{"s:int:local", "values:const int *:local", "i:int:local"}));
  EXPECT_TRUE(byText("s += values[i];").declares.empty());
  EXPECT_EQ(namesOf(byText("int s = 0;").declares), (std::vector<std::string>{"s:int:local"}));
  EXPECT_EQ(namesOf(byText("++global_counter;").uses),
            (std::vector<std::string>{"global_counter:int"}));  // a global: not local
  const auto member = namesOf(byText("total += v;").uses);
  ASSERT_EQ(member.size(), 2u);
  EXPECT_EQ(member[0].rfind("this:struct Accumulator *", 0), 0u) << member[0];
  // A macro's statement is indexed whole, with the names its arguments use.
  EXPECT_EQ(namesOf(byText("SQUARE_INTO(sq, s);").uses),
            (std::vector<std::string>{"sq:int:local", "s:int:local"}));
  EXPECT_EQ(byText("s += values[i];").loopDepth, 1);
  EXPECT_EQ(byText("--k;").loopDepth, 1);
  EXPECT_EQ(byText("int k = 0;").loopDepth, 0);
}

// Literal and operator sites: exact ranges, their type or class, inside an indexed statement;
// a lambda's body is skipped, with the reason, and its sites belong to the statement holding it.
TEST(Indexer, SitesHaveExactRangesTypesAndStatements) {
  const Index& index = sampleIndex();
  const std::string& src = index.files[0].content;
  ASSERT_FALSE(index.sites.empty());
  for (const auto& x : index.sites) {
    EXPECT_EQ(src.substr(x.begin, x.end - x.begin), x.text) << x.id;
    const Statement* s = index.findStatement(x.statementId);
    ASSERT_NE(s, nullptr) << x.id;
    EXPECT_LE(s->begin, x.begin) << x.id;
    EXPECT_GE(s->end, x.end) << x.id;
    EXPECT_EQ(x.id[0], x.kind == "literal" ? 'l' : 'o') << x.id;
  }
  const Statement& big = byText("s > 100", "cond");
  std::vector<std::string> in;
  for (const auto& x : index.sites)
    if (x.statementId == big.id) in.push_back(x.kind + " " + x.type + " " + x.text);
  EXPECT_EQ(in, (std::vector<std::string>{"operator relational >", "literal int 100"}));
  ASSERT_EQ(index.skipped.size(), 1u);
  EXPECT_EQ(index.skipped[0].line, 38);
  EXPECT_EQ(index.skipped[0].reason, "lambda body");
}

// Ids depend on the code, not on the run: the same file indexed again gives the same ids; a
// function the config names that the file does not define is an error naming it.
TEST(Indexer, IdsAreStableAndAMisspeltFunctionIsNamed) {
  IndexOptions o;
  o.paths = {KFGI_SRC "/test/data/index/sample.cpp"};
  o.projectRoot = KFGI_SRC;
  o.targetName = "sample";
  o.functions["sum"] = {"sum", "compute"};
  const Index again = indexSources(o).index;
  ASSERT_EQ(again.statements.size(), sampleIndex().statements.size());
  for (std::size_t k = 0; k < again.statements.size(); ++k)
    EXPECT_EQ(again.statements[k].id, sampleIndex().statements[k].id);
  ASSERT_EQ(again.sites.size(), sampleIndex().sites.size());
  for (std::size_t k = 0; k < again.sites.size(); ++k)
    EXPECT_EQ(again.sites[k].id, sampleIndex().sites[k].id);
  const Function* add = nullptr;
  for (const auto& f : again.functions)
    if (f.name == "Accumulator::add") add = &f;
  ASSERT_NE(add, nullptr);
  EXPECT_EQ(add->pipeline, "");  // not in index.functions
  o.functions["summ"] = {"summ", "compute"};
  o.allFunctionsDefined = true;
  try {
    indexSources(o);
    ADD_FAILURE() << "a function the file does not define was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("summ"), std::string::npos) << e.what();
  }
}
