// The mutation database: one SQLite file per target, schema applied by versioned migrations
// (mutation-db/migrations, embedded at build time). The only code that includes SQLite.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kfgi/index_model.h"
#include "kfgi/outcome.h"

struct sqlite3;

namespace kfgi {

class MutationDb {
 public:
  // Opens (creating when `create`) and migrates to the newest schema. Throws kfgi::Error
  // naming the file when it is not a kfgi database or is newer than this build.
  static MutationDb open(const std::string& path, bool create = true);
  MutationDb(MutationDb&&) noexcept;
  MutationDb& operator=(MutationDb&&) noexcept;
  ~MutationDb();

  int schemaVersion() const;
  static int latestSchemaVersion();
  const std::string& path() const { return path_; }

  // Replaces the whole index in one transaction: on any error nothing changes.
  void replaceIndex(const Index& index);
  Index loadIndex() const;  // throws when the database holds no index
  bool hasIndex() const;
  // The target the index was made for ("" when there is no index or it names none). One target
  // per database: tools refuse a config of another target (checkTarget).
  std::string indexedTarget() const;
  void checkTarget(const std::string& configTarget, const std::string& configPath) const;
  // SQLite's quick_check: throws naming the database and the first problems when it fails (a
  // tool about to write into it, kf-index, refuses a damaged file rather than build on it).
  void checkIntegrity() const;

  // Where statement `id` was in each indexed file version that had it (oldest first): a patch
  // naming an id that is here but not in the current index is stale.
  struct StatementVersion {
    std::string filePath, fileHash;
    Slot slot = Slot::Stmt;
    std::string kind, text;
    unsigned begin = 0, end = 0;
  };
  std::vector<StatementVersion> statementHistory(const std::string& id) const;

  // Evaluations, keyed by the variant's content hash.
  struct BuildRecord {
    Outcome outcome = Outcome::Ok;  // ok or build_failed
    std::string detail;             // the first compiler error
    double compileSeconds = 0, linkSeconds = 0;
  };
  struct CaseRecord {
    std::string caseName;
    Outcome outcome = Outcome::Ok;
    std::string detail, metricsJson, sandbox;
    double runSeconds = 0, load = 0;
  };
  std::optional<BuildRecord> findBuild(const std::string& hash) const;
  void storeBuild(const std::string& hash, const std::string& patchText, const BuildRecord& build);
  std::optional<CaseRecord> findCaseResult(const std::string& hash,
                                           const std::string& caseName) const;
  void storeCaseResult(const std::string& hash, const CaseRecord& result);
  // The newest result of a variant on a case under any settings (its key: the hash, then
  // "+counts" or "@" and a fingerprint; see Evaluator::resultKey).
  std::optional<CaseRecord> newestCaseResult(const std::string& hash,
                                             const std::string& caseName) const;
  void storeReferenceRun(const CaseRecord& run);
  std::vector<CaseRecord> referenceRuns(const std::string& caseName,
                                        int newest) const;  // newest last

  // Interleaved A/B runs of one variant against the reference (arm "reference" or "variant").
  void storeAbRun(const std::string& hash, int pair, const std::string& arm, const CaseRecord& run);

  // Search runs.
  struct RunRecord {
    int id = 0;
    std::string method, settingsJson, folder;
    std::uint64_t seed = 0;
    double startedAt = 0;  // Unix seconds
  };
  struct GenerationRecord {
    int generation = 0;
    std::string evaluatedJson, archiveJson, nextJson, rngState;
    long evaluations = 0, cacheHits = 0;
    double completedAt = 0;    // Unix seconds (set when loaded)
    double searchSeconds = 0;  // the run's own seconds so far, over every process that ran it
  };
  struct IndividualRecord {
    int slot = 0;
    std::string patch, hash;
    Outcome outcome = Outcome::Ok;
    bool valid = false;
    double costGain = 0, accuracyGain = 0, novelty = 0;
  };
  int createRun(const std::string& method, std::uint64_t seed, const std::string& settingsJson,
                const std::string& folder);
  // A run that never started (nothing of it stored yet); refuses one with generations.
  void deleteRun(int id);
  RunRecord loadRun(int id) const;  // throws naming the id when there is none
  // One transaction: the generation and its individuals, or nothing.
  void storeGeneration(int runId, const GenerationRecord& g,
                       const std::vector<IndividualRecord>& individuals);
  std::vector<GenerationRecord> generations(int runId) const;
  // A run carried over from another database (a run history): its row with its own start time
  // (run.startedAt; run.id is ignored) and each generation, with its individuals and its own
  // completion time (completedAt), in one transaction; returns the run's id here.
  struct ImportedGeneration {
    GenerationRecord record;
    std::vector<IndividualRecord> individuals;
  };
  int importRun(const RunRecord& run, const std::vector<ImportedGeneration>& generations);
  // A member entering a run's front, A/B-timed on the training cases during the search: gains
  // (%) of the time measure and the accuracy, mean over the cases, with 95 % intervals.
  struct FrontTiming {
    std::string hash, measure;  // measure: computation or total
    int generation = 0, pairs = 0;
    double timeMedian = 0, timeLo = 0, timeHi = 0, accuracyMedian = 0, accuracyLo = 0,
           accuracyHi = 0;
    bool racedOut = false;  // slower beyond noise, or failed: out of the front
    std::string failure;    // not empty: the variant failed when timed
  };
  void storeFrontTiming(int runId,
                        const FrontTiming& t);  // replaces the run's timing of that variant
  std::vector<FrontTiming> frontTimings(int runId) const;  // in the order they were stored

 private:
  MutationDb(sqlite3* db, std::string path);
  void exec(const std::string& sql) const;
  void rollback() const noexcept;
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace kfgi
