// A kf-search run folder, the one place its layout is written and read:
//   run.json           the run's id, database and target config: what --resume, kf-report and
//                      kf-compare start from (written first: from then on the run can resume)
//   lock               one process per run
//   settings.json      the settings the run was started with, and target.yaml, its target config
//   pareto.csv         the front on the training cases, with pareto/NNN.patch and NNN.diff
//   front-timings.csv  a raced run's A/B timings (race_pairs), raced out or not
//   history.json       the run's generations, portable (kf-compare reads it where the database
//                      is gone; writeRunHistory in kfgi/report.h)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "kfgi/index_model.h"
#include "kfgi/search.h"

namespace kfgi {

struct RunFolder {
  int runId = 0;
  std::string db, targetConfig;    // absolute paths
  std::vector<std::string> notes;  // (not stored) what a resume changed, for its log
};
// Throws naming the folder when it is not a run folder.
RunFolder readRunFolder(const std::string& dir);
// run.json replaced whole (written beside, then renamed over).
void writeRunFolder(const std::string& dir, const RunFolder& run);
void writeRunSettings(const std::string& dir, const SearchSettings& settings,
                      const std::string& targetConfig);

// The target config a resumed run goes on with: the one it started with. The original (the
// path run.json names) when it still holds the bytes of the folder's copy (target.yaml); the copy,
// read as if it stood at the original's place, when the original is gone; an original edited
// since is refused naming both, unless acceptChange (then it is used and becomes the copy, and
// the log says so). A folder whose creation was cut short (no or an empty target.yaml) gets the
// original's copy. `note` says what was done, when anything was. Nothing is written: `adopt`
// names the config whose bytes become target.yaml once the resume is accepted (commitResume).
struct ResumedConfig {
  std::string path, placedAt, note, adopt;
};
ResumedConfig resumedTargetConfig(const std::string& dir, const RunFolder& run, bool acceptChange);
// --resume --target PATH (a run folder carried to another checkout): run.targetConfig becomes
// PATH, made absolute; refused, naming both, when PATH is not a regular file or does not hold the
// bytes of the folder's copy (target.yaml), unless acceptChange. Whether it changed (nothing is
// written: commitResume writes run.json).
bool retargetRunFolder(const std::string& dir, RunFolder& run, const std::string& target,
                       bool acceptChange);
// A resume accepted (the config read, checked against the database, the run loaded): the
// folder changed only now, each file replaced atomically: target.yaml from config.adopt,
// run.json when `after` differs from `before`; the notes (after.notes, config.note) on stderr and
// in log.txt. Until this is called, a refused resume has changed no byte of the folder.
void commitResume(const std::string& dir, const RunFolder& before, const RunFolder& after,
                  const ResumedConfig& config);
// settings.json rewritten from the stored settings when it is missing or empty.
void repairRunSettings(const std::string& dir, const SearchSettings& settings);

// A POSIX write lock on DIR/lock, held until the process exits. The kernel drops it when the
// process dies, however it dies, and (unlike flock) the sandbox's forked children do not inherit
// it. A second process on the same run fails at once, naming the holder.
void lockRunFolder(const std::string& dir);

// pareto.csv and pareto/ (every member's patch and diff), and front-timings.csv for a raced
// run. The objectives' columns are named as the target config names them.
void writeFront(const std::string& dir, const Search& search, const Index& index);

}  // namespace kfgi
