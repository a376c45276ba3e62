#include "kfgi/db.h"

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <type_traits>
#include <utility>

#include "kfgi/error.h"
#include "migrations.h"  // generated: kMigrations[]

namespace kfgi {

namespace {

// Errors name the database file (as SQLite opened it).
std::string fileOf(sqlite3* db) {
  const char* f = sqlite3_db_filename(db, "main");
  return f && *f ? std::string(f) : std::string("database");
}

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) {
      throw Error(fileOf(db) + ": cannot prepare '" + sql + "': " + sqlite3_errmsg(db));
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, long long v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  // The enums are stored as their words.
  Stmt& bind(int i, Outcome v) { return bind(i, toString(v)); }
  Stmt& bind(int i, Slot v) { return bind(i, toString(v)); }
  Stmt& bindBlob(int i, const std::string& v) {
    sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bindNullable(int i, const std::string& v) {
    if (v.empty())
      sqlite3_bind_null(s_, i);
    else
      bind(i, v);
    return *this;
  }
  // A text bound as NULL when empty; bytes bound as a blob.
  struct Nullable {
    const std::string& text;
  };
  struct Blob {
    const std::string& bytes;
  };
  // Binds the values to parameters 1, 2, ... in order: text, whole numbers, reals, enums (their
  // words), Nullable, Blob.
  template <class... T>
  Stmt& row(const T&... v) {
    int i = 0;
    (put(++i, v), ...);
    return *this;
  }
  Stmt& bindReal(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  template <class T>
  void put(int i, const T& v) {
    if constexpr (std::is_floating_point_v<T>)
      bindReal(i, v);
    else if constexpr (std::is_same_v<T, Nullable>)
      bindNullable(i, v.text);
    else if constexpr (std::is_same_v<T, Blob>)
      bindBlob(i, v.bytes);
    else
      bind(i, v);
  }
  sqlite3_stmt* raw() const { return s_; }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Error(fileOf(db_) + ": " + sqlite3_errmsg(db_));
  }
  void run() {
    step();
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  long long i64(int c) const { return sqlite3_column_int64(s_, c); }
  double f64(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
    return p ? std::string(p, sqlite3_column_bytes(s_, c)) : std::string();
  }
  Outcome outcome(int c) const { return outcomeFrom(text(c), where(c)); }
  Slot slot(int c) const {
    const std::string word = text(c);
    if (auto s = slotNamed(word)) return *s;
    throw Error(where(c) + ": unknown slot '" + word + "'");
  }
  std::string blob(int c) const {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(s_, c));
    return p ? std::string(p, sqlite3_column_bytes(s_, c)) : std::string();
  }

 private:
  std::string where(int c) const { return fileOf(db_) + ", column " + sqlite3_column_name(s_, c); }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

MutationDb::MutationDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
MutationDb::MutationDb(MutationDb&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)) {}
MutationDb& MutationDb::operator=(MutationDb&& o) noexcept {
  std::swap(db_, o.db_);
  std::swap(path_, o.path_);
  return *this;
}
MutationDb::~MutationDb() {
  if (db_) sqlite3_close(db_);
}

// After a failed statement inside a transaction: SQLite has already rolled back on some errors
// (a full disk, say), so a ROLLBACK would fail ("no transaction is active") and its error hide
// the cause; the caller rethrows the cause.
void MutationDb::rollback() const noexcept {
  if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void MutationDb::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw Error(path_ + ": " + msg);
  }
}

int MutationDb::latestSchemaVersion() { return static_cast<int>(kMigrationCount); }

int MutationDb::schemaVersion() const {
  Stmt s(db_, "PRAGMA user_version");
  s.step();
  return static_cast<int>(s.i64(0));
}

MutationDb MutationDb::open(const std::string& path, bool create) {
  const bool existed = std::filesystem::exists(path);
  if (!existed && !create) throw Error(path + ": no such mutation database");
  sqlite3* raw = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &raw, flags, nullptr) != SQLITE_OK) {
    const std::string msg = raw ? sqlite3_errmsg(raw) : "out of memory";
    sqlite3_close(raw);
    throw Error(path + ": cannot open database: " + msg);
  }
  MutationDb db(raw, path);
  sqlite3_busy_timeout(raw, 10000);
  try {
    db.exec("PRAGMA foreign_keys = ON");
    // Not a database at all, or another application's: refuse before changing anything.
    Stmt probe(raw, "SELECT count(*) FROM sqlite_master");
    probe.step();
    const long long objects = probe.i64(0);
    int version = db.schemaVersion();
    if (version == 0 && objects > 0) {
      throw Error(path +
                  ": not a kfgi mutation database (it has tables but no kfgi schema version)");
    }
    // Only a command that creates databases (kf-index) installs the schema into an empty file.
    if (version == 0 && !create)
      throw Error(path + ": an empty file, not a kfgi mutation database (kf-index creates one)");
    if (version > latestSchemaVersion()) {
      throw Error(path + ": schema version " + std::to_string(version) +
                  " is newer than this kfgi (" + std::to_string(latestSchemaVersion()) + ")");
    }
    for (; version < latestSchemaVersion(); ++version) {
      db.exec("BEGIN IMMEDIATE");
      try {
        db.exec(kMigrations[version]);
        db.exec("PRAGMA user_version = " + std::to_string(version + 1));
        db.exec("COMMIT");
      } catch (...) {
        db.rollback();
        throw;
      }
    }
  } catch (const Error&) {
    if (!existed) {
      sqlite3_close(db.db_);
      db.db_ = nullptr;
      std::filesystem::remove(path);
    }
    throw;
  } catch (const std::exception& e) {
    throw Error(path + ": " + e.what());
  }
  return db;
}

bool MutationDb::hasIndex() const {
  Stmt s(db_, "SELECT count(*) FROM files");
  s.step();
  return s.i64(0) > 0;
}

std::string MutationDb::indexedTarget() const {
  if (!hasIndex()) return "";
  Stmt s(db_, "SELECT value FROM meta WHERE key = 'target'");
  return s.step() ? s.text(0) : std::string();
}

void MutationDb::checkIntegrity() const {
  std::string problems;
  try {
    Stmt s(db_, "PRAGMA quick_check(5)");
    while (s.step()) {
      const std::string row = s.text(0);
      if (row != "ok") problems += (problems.empty() ? "" : "; ") + row;
    }
  } catch (const std::exception& e) {
    problems = e.what();
  }
  if (!problems.empty()) {
    throw Error(path_ + ": fails SQLite's integrity check (" + problems +
                "): restore it from a copy, or index into a new database");
  }
}

void MutationDb::checkTarget(const std::string& configTarget, const std::string& configPath) const {
  const std::string mine = indexedTarget();
  if (!mine.empty() && mine != configTarget) {
    throw Error(path_ + ": indexes target '" + mine + "', but " + configPath +
                " describes target '" + configTarget +
                "' (one target per database: give --db another file)");
  }
}

namespace {
// replaceIndex's rows: the target, files (and their versions), skipped places, functions.
void insertFilesAndFunctions(sqlite3* db_, const Index& index) {
  Stmt meta(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
  meta.row(std::string("target"), index.target).run();
  Stmt file(
      db_,
      "INSERT INTO files(id, path, hash, content, indexed_at) VALUES (?, ?, ?, ?, datetime('now'))");
  Stmt version(db_,
               "INSERT OR IGNORE INTO file_versions(path, hash, content, first_indexed_at)"
               " VALUES (?, ?, ?, datetime('now'))");
  for (const auto& f : index.files) {
    file.row(f.id, f.path, f.hash, Stmt::Blob{f.content}).run();
    version.row(f.path, f.hash, Stmt::Blob{f.content}).run();
  }
  Stmt skip(db_, "INSERT INTO skipped(file, line, reason) VALUES (?, ?, ?)");
  for (const auto& k : index.skipped) skip.row(k.file, k.line, k.reason).run();
  Stmt fn(
      db_,
      "INSERT INTO functions(id, file_id, name, kernel, pipeline, return_type, body_begin, body_end)"
      " VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& f : index.functions) {
    fn.row(f.id, f.fileId, f.name, f.kernel, f.pipeline, f.returnType, f.bodyBegin, f.bodyEnd)
        .run();
  }
}

// replaceIndex's rows: statements with their history, uses and declared names.
void insertStatements(sqlite3* db_, const Index& index, const std::string& path_) {
  Stmt st(db_,
          "INSERT INTO statements(id, file_id, function_id, kind, slot, begin_offset, end_offset,"
          " line_begin, col_begin, line_end, col_end, text, parent_id, scope_begin, nesting,"
          " loop_depth, in_switch, needs_loop, has_return)"
          " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  std::map<int, const SourceFile*> filesById;
  for (const auto& f : index.files) filesById[f.id] = &f;
  Stmt history(
      db_,
      "INSERT OR IGNORE INTO statement_history(file_path, file_hash, statement_id, slot, kind,"
      " begin_offset, end_offset, text) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  Stmt use(db_,
           "INSERT INTO uses(statement_id, name, type, decl_key, is_local) VALUES (?, ?, ?, ?, ?)");
  Stmt dec(db_, "INSERT INTO declares(statement_id, name, type, decl_key) VALUES (?, ?, ?, ?)");
  for (const auto& s : index.statements) {
    st.row(s.id, s.fileId, s.functionId, s.kind, s.slot, s.begin, s.end, s.lineBegin, s.colBegin,
           s.lineEnd, s.colEnd, s.text, Stmt::Nullable{s.parentId}, s.scopeBegin, s.nesting,
           s.loopDepth, s.inSwitch, s.needsLoop, s.hasReturn)
        .run();
    const auto file = filesById.find(s.fileId);
    if (file == filesById.end())
      throw Error(path_ + ": statement " + s.id + " names no indexed file");
    history
        .row(file->second->path, file->second->hash, s.id, s.slot, s.kind, s.begin, s.end, s.text)
        .run();
    for (const auto& u : s.uses) use.row(s.id, u.name, u.type, u.declKey, u.isLocal).run();
    for (const auto& d : s.declares) dec.row(s.id, d.name, d.type, d.declKey).run();
  }
}

// replaceIndex's rows: literal and operator sites, and declarations with their scopes.
void insertSitesAndDeclarations(sqlite3* db_, const Index& index) {
  Stmt site(db_,
            "INSERT INTO sites(id, file_id, function_id, statement_id, kind, type, begin_offset,"
            " end_offset, line, col, text) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& x : index.sites) {
    site.row(x.id, x.fileId, x.functionId, x.statementId, x.kind, x.type, x.begin, x.end, x.line,
             x.col, x.text)
        .run();
  }
  Stmt decl(db_,
            "INSERT INTO declarations(function_id, statement_id, name, type, decl_key, scope_begin,"
            " visible_from, visible_to) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& d : index.declarations) {
    decl.row(d.functionId, Stmt::Nullable{d.statementId}, d.name, d.type, d.declKey, d.scopeBegin,
             d.visibleFrom, d.visibleTo)
        .run();
  }
}
}  // namespace

void MutationDb::replaceIndex(const Index& index) {
  exec("BEGIN IMMEDIATE");
  try {
    exec(
        "DELETE FROM sites; DELETE FROM skipped; DELETE FROM uses; DELETE FROM declares; DELETE FROM declarations; DELETE FROM statements;"
        " DELETE FROM functions; DELETE FROM files;");
    insertFilesAndFunctions(db_, index);
    insertStatements(db_, index, path_);
    insertSitesAndDeclarations(db_, index);
    exec("COMMIT");
  } catch (...) {
    rollback();
    throw;
  }
}

std::vector<MutationDb::StatementVersion> MutationDb::statementHistory(
    const std::string& id) const {
  Stmt s(
      db_,
      "SELECT h.file_path, h.file_hash, h.slot, h.kind, h.text, h.begin_offset, h.end_offset"
      " FROM statement_history h LEFT JOIN file_versions v ON v.path = h.file_path AND v.hash = h.file_hash"
      " WHERE h.statement_id = ? ORDER BY v.first_indexed_at, v.rowid");
  s.bind(1, id);
  std::vector<StatementVersion> out;
  while (s.step()) {
    out.push_back({s.text(0), s.text(1), s.slot(2), s.text(3), s.text(4),
                   static_cast<unsigned>(s.i64(5)), static_cast<unsigned>(s.i64(6))});
  }
  return out;
}

std::optional<MutationDb::BuildRecord> MutationDb::findBuild(const std::string& hash) const {
  Stmt s(db_, "SELECT build_outcome, build_detail, compile_s, link_s FROM variants WHERE hash = ?");
  s.bind(1, hash);
  if (!s.step()) return std::nullopt;
  return BuildRecord{s.outcome(0), s.text(1), sqlite3_column_double(s.raw(), 2),
                     sqlite3_column_double(s.raw(), 3)};
}

void MutationDb::storeBuild(const std::string& hash, const std::string& patchText,
                            const BuildRecord& b) {
  Stmt s(
      db_,
      "INSERT OR REPLACE INTO variants(hash, patch, build_outcome, build_detail, compile_s, link_s, created_at)"
      " VALUES (?, ?, ?, ?, ?, ?, datetime('now'))");
  s.row(hash, patchText, b.outcome, b.detail, b.compileSeconds, b.linkSeconds).run();
}

std::optional<MutationDb::CaseRecord> MutationDb::findCaseResult(
    const std::string& hash, const std::string& caseName) const {
  Stmt s(
      db_,
      "SELECT outcome, detail, metrics, sandbox, run_s, load FROM case_results WHERE variant_hash = ? AND case_name = ?");
  s.row(hash, caseName);
  if (!s.step()) return std::nullopt;
  return CaseRecord{caseName,
                    s.outcome(0),
                    s.text(1),
                    s.text(2),
                    s.text(3),
                    sqlite3_column_double(s.raw(), 4),
                    sqlite3_column_double(s.raw(), 5)};
}

std::optional<MutationDb::CaseRecord> MutationDb::newestCaseResult(
    const std::string& hash, const std::string& caseName) const {
  Stmt s(
      db_,
      "SELECT outcome, detail, metrics, sandbox, run_s, load FROM case_results WHERE case_name = ?2 AND"
      " (variant_hash = ?1 OR substr(variant_hash, 1, length(?1) + 1) IN (?1 || '+', ?1 || '@'))"
      " ORDER BY created_at DESC, rowid DESC LIMIT 1");
  s.row(hash, caseName);
  if (!s.step()) return std::nullopt;
  return CaseRecord{caseName,
                    s.outcome(0),
                    s.text(1),
                    s.text(2),
                    s.text(3),
                    sqlite3_column_double(s.raw(), 4),
                    sqlite3_column_double(s.raw(), 5)};
}

void MutationDb::storeCaseResult(const std::string& hash, const CaseRecord& r) {
  Stmt s(
      db_,
      "INSERT OR REPLACE INTO case_results(variant_hash, case_name, outcome, detail, metrics, run_s, load,"
      " sandbox, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, datetime('now'))");
  s.row(hash, r.caseName, r.outcome, r.detail, r.metricsJson, r.runSeconds, r.load, r.sandbox)
      .run();
}

void MutationDb::storeReferenceRun(const CaseRecord& r) {
  Stmt s(
      db_,
      "INSERT INTO reference_runs(case_name, metrics, run_s, load, created_at) VALUES (?, ?, ?, ?, datetime('now'))");
  s.row(r.caseName, r.metricsJson, r.runSeconds, r.load).run();
}

void MutationDb::storeAbRun(const std::string& hash, int pair, const std::string& arm,
                            const CaseRecord& r) {
  Stmt s(db_,
         "INSERT INTO ab_runs(variant_hash, case_name, pair, arm, metrics, run_s, load, created_at)"
         " VALUES (?, ?, ?, ?, ?, ?, ?, datetime('now'))");
  s.row(hash, r.caseName, pair, arm, r.metricsJson, r.runSeconds, r.load).run();
}

std::vector<MutationDb::CaseRecord> MutationDb::referenceRuns(const std::string& caseName,
                                                              int newest) const {
  Stmt s(
      db_,
      "SELECT metrics, run_s, load FROM (SELECT * FROM reference_runs WHERE case_name = ? ORDER BY id DESC LIMIT ?)"
      " ORDER BY id");
  s.row(caseName, newest);
  std::vector<CaseRecord> out;
  while (s.step()) {
    out.push_back({caseName, Outcome::Ok, "", s.text(0), "", sqlite3_column_double(s.raw(), 1),
                   sqlite3_column_double(s.raw(), 2)});
  }
  return out;
}

int MutationDb::createRun(const std::string& method, std::uint64_t seed,
                          const std::string& settingsJson, const std::string& folder) {
  Stmt s(
      db_,
      "INSERT INTO runs(method, seed, settings, folder, started_at) VALUES (?, ?, ?, ?, datetime('now'))");
  s.row(method, static_cast<long long>(seed), settingsJson, folder).run();
  return static_cast<int>(sqlite3_last_insert_rowid(db_));
}

void MutationDb::deleteRun(int id) {
  Stmt n(db_, "SELECT count(*) FROM generations WHERE run_id = ?");
  n.bind(1, id);
  if (n.step() && n.i64(0) > 0)
    throw Error(path_ + ": run " + std::to_string(id) + " has generations; it is kept");
  Stmt s(db_, "DELETE FROM runs WHERE id = ?");
  s.bind(1, id).run();
}

MutationDb::RunRecord MutationDb::loadRun(int id) const {
  Stmt s(
      db_,
      "SELECT method, seed, settings, folder, CAST(strftime('%s', started_at) AS INTEGER) FROM runs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) throw Error(path_ + ": no search run " + std::to_string(id));
  return {id,
          s.text(0),
          s.text(2),
          s.text(3),
          static_cast<std::uint64_t>(s.i64(1)),
          static_cast<double>(s.i64(4))};
}

namespace {
// A generation's row and its individuals' rows (inside the caller's transaction); completed
// now, or at g.completedAt (Unix seconds) when keepTime.
void insertGeneration(sqlite3* db, int runId, const MutationDb::GenerationRecord& g,
                      const std::vector<MutationDb::IndividualRecord>& individuals, bool keepTime) {
  Stmt gen(db,
           keepTime
               ? "INSERT INTO generations(run_id, generation, evaluated, archive, next, rng_state,"
                 " evaluations, cache_hits, search_seconds, completed_at)"
                 " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, datetime(?, 'unixepoch'))"
               : "INSERT INTO generations(run_id, generation, evaluated, archive, next, rng_state,"
                 " evaluations, cache_hits, search_seconds, completed_at)"
                 " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, datetime('now'))");
  gen.row(runId, g.generation, g.evaluatedJson, g.archiveJson, g.nextJson, g.rngState,
          g.evaluations, g.cacheHits, g.searchSeconds);
  if (keepTime) gen.bind(10, static_cast<long long>(g.completedAt));
  gen.run();
  Stmt ind(
      db,
      "INSERT INTO individuals(run_id, generation, slot, patch, variant_hash, outcome, cost_gain, accuracy_gain,"
      " novelty) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& i : individuals) {
    ind.row(runId, g.generation, i.slot, i.patch, i.hash, i.outcome);  // gains: NULL unless valid
    if (i.valid) ind.bindReal(7, i.costGain).bindReal(8, i.accuracyGain).bindReal(9, i.novelty);
    ind.run();
  }
}
}  // namespace

void MutationDb::storeGeneration(int runId, const GenerationRecord& g,
                                 const std::vector<IndividualRecord>& individuals) {
  exec("BEGIN IMMEDIATE");
  try {
    insertGeneration(db_, runId, g, individuals, false);
    exec("COMMIT");
  } catch (...) {
    rollback();
    throw;
  }
}

int MutationDb::importRun(const RunRecord& run,
                          const std::vector<ImportedGeneration>& generations) {
  exec("BEGIN IMMEDIATE");
  try {
    Stmt r(db_,
           "INSERT INTO runs(method, seed, settings, folder, started_at)"
           " VALUES (?, ?, ?, ?, datetime(?, 'unixepoch'))");
    r.row(run.method, static_cast<long long>(run.seed), run.settingsJson, run.folder,
          static_cast<long long>(run.startedAt))
        .run();
    const int id = static_cast<int>(sqlite3_last_insert_rowid(db_));
    for (const auto& [g, individuals] : generations)
      insertGeneration(db_, id, g, individuals, true);
    exec("COMMIT");
    return id;
  } catch (...) {
    rollback();
    throw;
  }
}

std::vector<MutationDb::GenerationRecord> MutationDb::generations(int runId) const {
  Stmt s(db_,
         "SELECT generation, evaluated, archive, next, rng_state, evaluations, cache_hits,"
         " CAST(strftime('%s', completed_at) AS INTEGER), search_seconds FROM generations"
         " WHERE run_id = ? ORDER BY generation");
  s.bind(1, runId);
  std::vector<GenerationRecord> out;
  while (s.step()) {
    out.push_back({static_cast<int>(s.i64(0)), s.text(1), s.text(2), s.text(3), s.text(4),
                   static_cast<long>(s.i64(5)), static_cast<long>(s.i64(6)),
                   static_cast<double>(s.i64(7)), s.f64(8)});
  }
  return out;
}

void MutationDb::storeFrontTiming(int runId, const FrontTiming& t) {
  Stmt s(
      db_,
      "INSERT OR REPLACE INTO front_timings(run_id, variant_hash, generation, measure, pairs, time_median,"
      " time_lo, time_hi, accuracy_median, accuracy_lo, accuracy_hi, raced_out, failure)"
      " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.row(runId, t.hash, t.generation, t.measure, t.pairs, t.timeMedian, t.timeLo, t.timeHi,
        t.accuracyMedian, t.accuracyLo, t.accuracyHi, t.racedOut, Stmt::Nullable{t.failure})
      .run();
}

std::vector<MutationDb::FrontTiming> MutationDb::frontTimings(int runId) const {
  Stmt s(
      db_,
      "SELECT variant_hash, measure, generation, pairs, time_median, time_lo, time_hi, accuracy_median,"
      " accuracy_lo, accuracy_hi, raced_out, failure FROM front_timings WHERE run_id = ? ORDER BY rowid");
  s.bind(1, runId);
  std::vector<FrontTiming> out;
  auto real = [&](int c) { return sqlite3_column_double(s.raw(), c); };
  while (s.step()) {
    out.push_back({s.text(0), s.text(1), static_cast<int>(s.i64(2)), static_cast<int>(s.i64(3)),
                   real(4), real(5), real(6), real(7), real(8), real(9), s.i64(10) != 0,
                   s.text(11)});
  }
  return out;
}

namespace {
// A row of loadIndex's statements query.
Statement statementFrom(Stmt& s) {
  Statement st;
  st.id = s.text(0);
  st.fileId = static_cast<int>(s.i64(1));
  st.functionId = static_cast<int>(s.i64(2));
  st.kind = s.text(3);
  st.slot = s.slot(4);
  st.begin = static_cast<unsigned>(s.i64(5));
  st.end = static_cast<unsigned>(s.i64(6));
  st.lineBegin = static_cast<int>(s.i64(7));
  st.colBegin = static_cast<int>(s.i64(8));
  st.lineEnd = static_cast<int>(s.i64(9));
  st.colEnd = static_cast<int>(s.i64(10));
  st.text = s.text(11);
  st.parentId = s.text(12);
  st.scopeBegin = static_cast<unsigned>(s.i64(13));
  st.nesting = static_cast<int>(s.i64(14));
  st.loopDepth = static_cast<int>(s.i64(15));
  st.inSwitch = s.i64(16);
  st.needsLoop = s.i64(17);
  st.hasReturn = s.i64(18);
  return st;
}

// A row of loadIndex's sites query.
Site siteFrom(Stmt& s) {
  Site x;
  x.id = s.text(0);
  x.fileId = static_cast<int>(s.i64(1));
  x.functionId = static_cast<int>(s.i64(2));
  x.statementId = s.text(3);
  x.kind = s.text(4);
  x.type = s.text(5);
  x.begin = static_cast<unsigned>(s.i64(6));
  x.end = static_cast<unsigned>(s.i64(7));
  x.line = static_cast<int>(s.i64(8));
  x.col = static_cast<int>(s.i64(9));
  x.text = s.text(10);
  return x;
}

}  // namespace

Index MutationDb::loadIndex() const {
  if (!hasIndex()) throw Error(path_ + ": holds no index yet (run kf-index first)");
  Index index;
  {
    Stmt s(db_, "SELECT value FROM meta WHERE key = 'target'");
    if (s.step()) index.target = s.text(0);
  }
  {
    Stmt s(db_, "SELECT id, path, hash, content FROM files ORDER BY id");
    while (s.step())
      index.files.push_back({static_cast<int>(s.i64(0)), s.text(1), s.text(2), s.blob(3)});
  }
  {
    Stmt s(
        db_,
        "SELECT id, file_id, name, kernel, pipeline, return_type, body_begin, body_end FROM functions ORDER BY id");
    while (s.step()) {
      index.functions.push_back({static_cast<int>(s.i64(0)), static_cast<int>(s.i64(1)), s.text(2),
                                 s.text(3), s.text(4), s.text(5), static_cast<unsigned>(s.i64(6)),
                                 static_cast<unsigned>(s.i64(7))});
    }
  }
  {
    Stmt s(
        db_,
        "SELECT id, file_id, function_id, kind, slot, begin_offset, end_offset, line_begin, col_begin,"
        " line_end, col_end, text, parent_id, scope_begin, nesting, loop_depth, in_switch, needs_loop,"
        " has_return FROM statements ORDER BY file_id, begin_offset, end_offset DESC");
    while (s.step()) {
      index.statements.push_back(statementFrom(s));
    }
  }
  {
    Stmt s(
        db_,
        "SELECT id, file_id, function_id, statement_id, kind, type, begin_offset, end_offset, line, col,"
        " text FROM sites ORDER BY file_id, begin_offset");
    while (s.step()) {
      index.sites.push_back(siteFrom(s));
    }
  }
  index.buildLookup();
  {
    Stmt s(db_, "SELECT file, line, reason FROM skipped ORDER BY id");
    while (s.step()) index.skipped.push_back({s.text(0), static_cast<int>(s.i64(1)), s.text(2)});
  }
  {
    Stmt s(db_, "SELECT statement_id, name, type, decl_key, is_local FROM uses ORDER BY rowid");
    while (s.step()) {
      auto* st = const_cast<Statement*>(index.findStatement(s.text(0)));
      if (st) st->uses.push_back({s.text(1), s.text(2), s.text(3), s.i64(4) != 0});
    }
  }
  {
    Stmt s(db_, "SELECT statement_id, name, type, decl_key FROM declares ORDER BY rowid");
    while (s.step()) {
      auto* st = const_cast<Statement*>(index.findStatement(s.text(0)));
      if (st) st->declares.push_back({s.text(1), s.text(2), s.text(3), true});
    }
  }
  {
    Stmt s(
        db_,
        "SELECT function_id, statement_id, name, type, decl_key, scope_begin, visible_from, visible_to"
        " FROM declarations ORDER BY id");
    while (s.step()) {
      index.declarations.push_back({static_cast<int>(s.i64(0)), s.text(1), s.text(2), s.text(3),
                                    s.text(4), static_cast<unsigned>(s.i64(5)),
                                    static_cast<unsigned>(s.i64(6)),
                                    static_cast<unsigned>(s.i64(7))});
    }
  }
  return index;
}

}  // namespace kfgi
