// Reports of search runs: a self-contained folder (report.md and PNG figures made by gnuplot,
// with the data and scripts that drew them), held-out re-evaluation of the Pareto members, and
// runs as stored or as portable histories. The comparison of runs is kfgi/compare.h.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "kfgi/db.h"
#include "kfgi/eval.h"
#include "kfgi/search.h"

namespace kfgi {

// A run as stored: every generation's individuals, its front and its figures.
struct RunData {
  MutationDb::RunRecord record;
  SearchSettings settings;
  std::vector<std::vector<Individual>> generations;
  std::vector<Individual> front;  // Pareto members on the training cases, best cost gain first
  long evaluations = 0, cacheHits = 0;
  std::vector<long> evaluationsAfter;  // evaluations so far after each generation
  double wallSeconds = 0;              // from the run's start to its last completed generation
  // 1-minute load average when each training-case run of the run's variants was timed (one per
  // distinct variant and case; what a reader weighs the timings by).
  std::vector<double> loads;
};
RunData loadRunData(const MutationDb& db,
                    int runId);  // throws naming the run when it has no generation
// A run's history, portable: what loadRunData reads from the database (the generations'
// individuals, the counts, the loads), as one JSON file (history.json in the run folder, which
// kf-search rewrites after each generation). A run whose database is gone, or committed as its
// small files from another machine, is compared from it as from the database.
// It also keeps what a resumed run needs of its last generation (the novelty archive, the next
// population, the generator's state), so that runOfHistory can carry an unfinished run into
// another database.
void writeRunHistory(const MutationDb& db, int runId, const std::string& file);
RunData loadRunHistory(const std::string& file);  // throws naming the file
// The run a history holds, in `db`: `runId` when db's run of that id is it (same method, seed
// and start); else the history stored into `db` as a new run (its start, settings, generations
// and individuals as they were; folder: the run folder it now lives in), so that kf-search
// --resume goes on with it where the history ends, and its new id. Throws naming the file when
// it is not a run history or was written before histories kept the resume state.
struct HistoryRun {
  int id = 0;
  bool imported = false;
};
HistoryRun runOfHistory(MutationDb& db, int runId, const std::string& file,
                        const std::string& folder);

// A member re-measured on every given case (the training ones come from the cache).
struct MemberResult {
  Individual member;
  Evaluation evaluation;
  std::vector<CaseGains> gains;  // the cases that ran ok, in the order given
};
// Held-out evaluation: every member on `cases` (stored in the database as any evaluation), its
// cost gains those of `costPipelines` where it names any (the run's cost_pipelines: the cost
// the search optimised), else of the whole cost.
std::vector<MemberResult> evaluateMembers(Evaluator& evaluator,
                                          const std::vector<Individual>& members,
                                          const std::vector<std::string>& cases,
                                          const std::vector<std::string>& costPipelines,
                                          int buildSlots = 1);

struct ReportOptions {
  std::string out;                 // the report folder
  std::vector<std::string> cases;  // the cases members are shown on (default: train and test ones)
  bool full = false;               // with the default cases, the full-length ones (role full) too
  // Front members shown in detail (default: the best cost gain at no accuracy loss, and the best
  // accuracy gain at no cost loss).
  std::vector<int> chosen;
};
// Writes out/report.md and its figures; returns the files written (figures first).
std::vector<std::string> writeReport(const RunData& run, Evaluator& evaluator,
                                     const ReportOptions& options);

// Runs gnuplot on a script in `dir`; throws with gnuplot's complaint when it fails.
void runGnuplot(const std::string& dir, const std::string& script);

}  // namespace kfgi
