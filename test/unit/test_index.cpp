#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "kfgi/db.h"
#include "kfgi/edit_rules.h"
#include "kfgi/error.h"
#include "kfgi/indexer.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {

const Index& sampleIndex() {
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

const Statement& byText(const Index& index, const std::string& text,
                        const std::string& slot = "stmt") {
  for (const auto& s : index.statements) {
    if (s.text == text && toString(s.slot) == slot) return s;
  }
  throw std::runtime_error("no statement '" + text + "'");
}

const Statement& byText(const std::string& text, const std::string& slot = "stmt") {
  return byText(sampleIndex(), text, slot);
}

// The index of one of the edit rules' inputs, test/data/rules/NAME.cpp.
Index rulesInput(const std::string& name) {
  IndexOptions o;
  o.paths = {KFGI_SRC "/test/data/rules/" + name + ".cpp"};
  o.projectRoot = KFGI_SRC;
  o.targetName = name;
  return indexSources(o).index;
}

}  // namespace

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

TEST(MutationDb, RoundTripsTheIndexAndRefusesForeignFiles) {
  const std::string path = "roundtrip.sqlite";
  fs::remove(path);
  {
    MutationDb db = MutationDb::open(path);
    EXPECT_EQ(db.schemaVersion(), MutationDb::latestSchemaVersion());
    EXPECT_FALSE(db.hasIndex());
    EXPECT_THROW(db.loadIndex(), Error);
    db.replaceIndex(sampleIndex());
  }
  MutationDb db = MutationDb::open(path, false);
  const Index back = db.loadIndex();
  const Index& orig = sampleIndex();
  ASSERT_EQ(back.statements.size(), orig.statements.size());
  for (std::size_t i = 0; i < orig.statements.size(); ++i) {
    const Statement* s = back.findStatement(orig.statements[i].id);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->text, orig.statements[i].text);
    EXPECT_EQ(s->begin, orig.statements[i].begin);
    EXPECT_EQ(s->uses, orig.statements[i].uses);
    EXPECT_EQ(s->declares.size(), orig.statements[i].declares.size());
  }
  EXPECT_EQ(back.declarations.size(), orig.declarations.size());
  EXPECT_EQ(back.files[0].content, orig.files[0].content);

  sqlite3* raw = nullptr;
  sqlite3_open("foreign.sqlite", &raw);
  sqlite3_exec(raw, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  try {
    MutationDb::open("foreign.sqlite");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.sqlite: not a kfgi mutation database"),
              std::string::npos);
  }
  sqlite3_open("future.sqlite", &raw);
  sqlite3_exec(raw, "PRAGMA user_version = 99", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  EXPECT_THROW(MutationDb::open("future.sqlite"), Error);
  EXPECT_THROW(MutationDb::open("missing.sqlite", false), Error);
  EXPECT_FALSE(fs::exists("missing.sqlite"));
}

// A database made before the objectives had neutral names (schema 8: individuals.ext_gain and
// ate_gain) opens with its individuals' gains kept, under cost_gain and accuracy_gain.
TEST(MutationDb, MigratesTheGainColumnsOfAnOlderDatabase) {
  const std::string path = "schema8.sqlite";
  fs::remove(path);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  for (int v = 1; v <= 8; ++v) {
    std::string name;
    for (const auto& e : fs::directory_iterator(KFGI_SRC "/mutation-db/migrations")) {
      if (e.path().filename().string().rfind((v < 10 ? "00" : "0") + std::to_string(v) + "_", 0) ==
          0)
        name = e.path().string();
    }
    ASSERT_FALSE(name.empty()) << "migration " << v;
    std::ifstream in(name);
    const std::string sql((std::istreambuf_iterator<char>(in)), {});
    ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << name;
  }
  ASSERT_EQ(
      sqlite3_exec(
          raw,
          "PRAGMA user_version = 8; INSERT INTO individuals(run_id, generation, slot, patch, "
          "variant_hash, outcome, ext_gain, ate_gain, novelty) VALUES (1, 0, 0, '', 'h', 'ok', 1.5, -2, 3)",
          nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(raw);
  {
    MutationDb db = MutationDb::open(path, false);
    EXPECT_EQ(db.schemaVersion(), MutationDb::latestSchemaVersion());
  }
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  double cost = 0, accuracy = 0;
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(raw, "SELECT cost_gain, accuracy_gain FROM individuals", -1, &s, nullptr),
      SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  cost = sqlite3_column_double(s, 0);
  accuracy = sqlite3_column_double(s, 1);
  sqlite3_finalize(s);
  sqlite3_close(raw);
  EXPECT_EQ(cost, 1.5);
  EXPECT_EQ(accuracy, -2);
}

// Outcomes and slots are enums in the code and words in the database: a stored row reads back as
// the enum it was, the word is the documented one, and a word no enum has is refused by name.
TEST(MutationDb, StoresOutcomesAndSlotsAsWordsAndRefusesUnknownOnes) {
  const std::string path = "words.sqlite";
  fs::remove(path);
  {
    MutationDb db = MutationDb::open(path);
    db.replaceIndex(sampleIndex());
    db.storeBuild("v1", "", {Outcome::BuildFailed, "error: x", 1, 2});
    db.storeCaseResult("v1", {"c", Outcome::NotValid, "7 of 8", "{}", "", 3, 0});
    EXPECT_EQ(db.findBuild("v1")->outcome, Outcome::BuildFailed);
    EXPECT_EQ(db.findCaseResult("v1", "c")->outcome, Outcome::NotValid);
    const Index back = db.loadIndex();
    ASSERT_EQ(back.statements.size(), sampleIndex().statements.size());
    for (std::size_t k = 0; k < back.statements.size(); ++k)
      EXPECT_EQ(back.statements[k].slot, sampleIndex().statements[k].slot) << k;
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  auto one = [&](const char* sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(raw, sql, -1, &s, nullptr), SQLITE_OK) << sql;
    std::string out;
    if (sqlite3_step(s) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return out;
  };
  EXPECT_EQ(one("SELECT build_outcome FROM variants WHERE hash = 'v1'"), "build_failed");
  EXPECT_EQ(one("SELECT outcome FROM case_results WHERE variant_hash = 'v1'"), "not_valid");
  EXPECT_EQ(one("SELECT count(*) FROM statements WHERE slot NOT IN"
                " ('stmt', 'cond', 'for_init', 'for_cond', 'for_inc')"),
            "0");
  ASSERT_EQ(sqlite3_exec(raw,
                         "UPDATE case_results SET outcome = 'exploded';"
                         " UPDATE statements SET slot = 'elsewhere' WHERE slot = 'cond'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  MutationDb db = MutationDb::open(path, false);
  try {
    db.findCaseResult("v1", "c");
    ADD_FAILURE() << "an unknown outcome was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column outcome: unknown outcome 'exploded'"),
              std::string::npos)
        << e.what();
  }
  try {
    db.loadIndex();
    ADD_FAILURE() << "an unknown slot was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown slot 'elsewhere'"), std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

TEST(MutationDb, KeepsTheIndexOfOlderFileVersions) {
  const std::string path = "history.sqlite";
  fs::remove(path);
  MutationDb db = MutationDb::open(path);
  Index v1 = sampleIndex();
  db.replaceIndex(v1);
  // A second version of the file: one statement's text changes, so its id does too.
  Index v2 = v1;
  v2.files[0].content += "\n// changed\n";
  v2.files[0].hash = contentHash(v2.files[0].content);
  const std::string oldId = v2.statements[0].id;
  v2.statements[0].id = "s000000000000";
  for (auto& x : v2.sites) {
    if (x.statementId == oldId) x.statementId = "s000000000000";
  }
  v2.buildLookup();
  db.replaceIndex(v2);
  EXPECT_EQ(db.loadIndex().findStatement(oldId), nullptr);
  const auto history = db.statementHistory(oldId);
  ASSERT_EQ(history.size(), 1u);
  EXPECT_EQ(history[0].fileHash, v1.files[0].hash);
  EXPECT_EQ(history[0].text, v1.statements[0].text);
  EXPECT_EQ(history[0].begin, v1.statements[0].begin);
  // An unchanged statement is in both versions.
  EXPECT_EQ(db.statementHistory(v1.statements[1].id).size(), 2u);
  EXPECT_EQ(db.fileVersions(v1.files[0].path).size(), 2u);
}

TEST(MutationDb, KeepsARunsFrontTimingsOnePerVariant) {
  const std::string path = "timings.sqlite";
  fs::remove(path);
  MutationDb db = MutationDb::open(path);
  const int run = db.createRun("novelty", 1, "{}", "runs/x");
  MutationDb::FrontTiming a{"aaaa", "computation", 0, 3, 12.5, 10, 15, 0, -1, 1, false, ""};
  MutationDb::FrontTiming b{"bbbb", "computation", 1, 3, -8, -9, -7, 2, 1, 3, true, ""};
  db.storeFrontTiming(run, a);
  db.storeFrontTiming(run, b);
  // Timed again (a resumed run): the newer verdict replaces the older one.
  a.generation = 2;
  a.racedOut = true;
  a.failure = "the variant aaaa does not build";
  db.storeFrontTiming(run, a);
  const auto back = db.frontTimings(run);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].hash, "bbbb");
  EXPECT_TRUE(back[0].racedOut);
  EXPECT_EQ(back[0].timeHi, -7);
  EXPECT_EQ(back[0].accuracyMedian, 2);
  EXPECT_EQ(back[1].hash, "aaaa");
  EXPECT_EQ(back[1].generation, 2);
  EXPECT_EQ(back[1].failure, "the variant aaaa does not build");
  EXPECT_TRUE(db.frontTimings(run + 1).empty());
}
