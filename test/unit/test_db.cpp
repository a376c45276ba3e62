// lib/db: the mutation database: the index, its versions, results, migrations.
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
// ate_gain) opens with its individuals' gains kept, under cost_gain and accuracy_gain, and with
// the timeouts it stored by the wall clock alone dropped (schema 10).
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
          "variant_hash, outcome, ext_gain, ate_gain, novelty) VALUES (1, 0, 0, '', 'h', 'ok', 1.5, -2, 3);"
          "INSERT INTO case_results VALUES ('h', 'kt1', 'timeout', 'killed after 26 s', '{}', 26.8, 4, "
          "'', ''), ('h', 'kt3', 'ok', '', '{}', 5, 1, '', '')",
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
  // Version 10: the timeouts stored by the wall clock alone are dropped (evaluated again when
  // asked); every other result stays.
  std::string kept;
  ASSERT_EQ(
      sqlite3_prepare_v2(raw, "SELECT group_concat(case_name || ' ' || outcome) FROM case_results",
                         -1, &s, nullptr),
      SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  kept = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(raw);
  EXPECT_EQ(cost, 1.5);
  EXPECT_EQ(accuracy, -2);
  EXPECT_EQ(kept, "kt3 ok");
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
  // Both versions of the file are kept.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(raw, "SELECT count(*) FROM file_versions WHERE path = ?", -1, &q, nullptr),
      SQLITE_OK);
  sqlite3_bind_text(q, 1, v1.files[0].path.c_str(), -1, SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(q, 0), 2);
  sqlite3_finalize(q);
  sqlite3_close(raw);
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
