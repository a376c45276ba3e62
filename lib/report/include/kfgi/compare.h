// The comparison of runs of different methods and seeds (kf-compare, bench/campaign.sh).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kfgi/confirm.h"
#include "kfgi/report.h"

namespace kfgi {

struct CompareOptions {
  std::string out;
  Objectives referencePoint{0, -10};  // the hypervolume's lower corner (cost %, accuracy %)
  std::string costName = "cost",
              accuracyName = "accuracy";  // the objectives, as the config names them
  std::vector<std::string> heldOutCases;  // named in the page when the runs carry held-out gains
  double minGain = kMinGain;  // a timed member is faster when its interval lies above it (%)
};
// A training front's member re-measured on the held-out cases (it ran ok on every one).
struct HeldOutMember {
  Individual member;
  Objectives gains;  // its mean cost and accuracy gains over the held-out cases
};
struct ComparedRun {
  RunData run;
  std::string label;  // how the tables name the run (kf-compare: its folder's name); else its id
  bool heldOutMeasured = false;
  std::vector<HeldOutMember> heldOut;  // the front's members that ran ok on every held-out case
  // The run's pick (trainingPick) A/B-timed on the held-out cases (kf-compare --time-pairs);
  // none when not timed, the run has no pick or the pick failed on a held-out case.
  std::optional<FrontTiming> timed;
};
// Every front member on `cases`; those that ran ok on all of them, with their mean gains (the cost
// gain over the run's cost_pipelines where it names any, as in its training figures).
std::vector<HeldOutMember> heldOutFront(Evaluator& evaluator, const RunData& run,
                                        const std::vector<std::string>& cases);
// The member with the highest cost gain among those whose accuracy gain is at least 0 (the first
// of equals); null when none. Of held-out members it is chosen on the held-out cases.
const HeldOutMember* bestAtNoAccuracyLoss(const std::vector<HeldOutMember>& members);
// The run's pick: the front member a user takes from the training figures alone, the best
// training cost gain at no training accuracy loss (the first of equals); null when none. The
// held-out cases judge it, and choose nothing.
const Individual* trainingPick(const RunData& run);
// The pick re-measured on the held-out cases; null when the run has no pick or the pick failed
// on one of them.
const HeldOutMember* heldOutPick(const ComparedRun& run);
// Whether the pick re-measured held out (heldOutPick; null: none) keeps its accuracy there.
bool keepsAccuracy(const HeldOutMember* pick);
// What a user who checks the pick on the held-out cases keeps: its held-out cost gain where it
// neither loses accuracy nor costs more there, else 0 (they keep the unmodified program).
double keptGain(const HeldOutMember* pick);
// A/B timings of members kept in a CSV file (kf-compare's OUT/timed.csv, one row per variant,
// cases and pairs): a member timed before on the same cases with the same pairs is not timed
// again, so a comparison redone as a campaign grows times only its new runs' members.
class TimingCache {
 public:
  explicit TimingCache(std::string file);  // reads it when it exists; throws naming it if malformed
  FrontTiming time(const Individual& member, const std::vector<std::string>& cases, int pairs,
                   const FrontTimer& timer);  // a new timing is written to the file at once

 private:
  std::string file_;
  std::vector<std::pair<std::string, FrontTiming>> rows_;  // (cases, timing)
};
// Runs side by side: best gains, hypervolumes (training and, where measured, held-out), the
// A/B-timed best members, Mann-Whitney U with A12 between methods, the fronts' and convergence
// figures.
// Writes out/compare.md (+ figure, data) and out/runs.csv (the runs' table, a row per run, for
// scripts); returns compare.md's text.
std::string writeComparison(const std::vector<ComparedRun>& runs, const CompareOptions& options);

}  // namespace kfgi
