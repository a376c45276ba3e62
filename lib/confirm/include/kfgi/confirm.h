// What a user does with a patch the search found: confirm its gain by interleaved A/B runs,
// minimise it to the edits that matter (delta debugging), and ablate it edit by edit.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kfgi/eval.h"
#include "kfgi/search.h"
#include "kfgi/stats.h"

namespace kfgi {

// One measure (accuracy, a pipeline, total) of one case, or of the mean over the cases (case
// "mean"): the median of the per-pair gains (%), its bootstrap interval, and Wilcoxon's p on the
// paired differences reference - variant.
struct GainEstimate {
  std::string caseName, measure;
  double median = 0;
  Interval interval;
  double p = 1;
  int pairs = 0;
};
struct Confirmation {
  std::string hash;
  int pairs = 0;
  double level = 0.95;
  std::vector<GainEstimate>
      estimates;  // per case: accuracy, pipelines, [computation,] total; then "mean"
  const GainEstimate& find(const std::string& caseName,
                           const std::string& measure) const;  // throws
};
// The smallest time gain (%) confirm claims: a gain is confirmed only when its interval lies
// above it. Measured (results/fdr-kfusion-defaults/): on a quiet 2-core machine, the 95 %
// intervals of 40 programs that execute the same as the reference (10 pairs on two cases) lay
// above 0 for 3 of them (7.5 %), with lower bounds of up to +0.32 %, and above +0.5 % for none:
// a run-time drift of a few percent over a minute or two makes neighbouring pairs lean alike.
inline constexpr double kMinGain = 0.5;
enum class Verdict { Faster, NoDifference, Slower };
// confirm's verdict on a time gain's interval: faster when it lies above +minGain, slower when it
// lies below -minGain, else no difference.
// Refuses (Error naming "--min-gain" and the value) a floor that is not a finite number in
// [0, 100]: with nan every comparison is false, and every verdict would be "no difference".
void checkMinGain(double minGain);
Verdict timeVerdict(const Interval& gain, double minGain = kMinGain);
Verdict timeVerdict(const GainEstimate& e, double minGain = kMinGain);  // of e.interval
const char* toString(Verdict v);  // "faster", "no difference", "slower"

// `against`: gains over that patch's variant instead of the unmodified program.
Confirmation confirm(Evaluator& evaluator, const Patch& patch,
                     const std::vector<std::string>& cases, int pairs, double level = 0.95,
                     std::uint64_t seed = 1, const Patch& against = Patch{});
// confirm, and from the same runs the estimates of their first k pairs for each k of `prefixes`
// (each 2 <= k < pairs): what a k-pair confirmation would have said (the pairs are interleaved,
// so the first k are one), for the price of one. The full confirmation first, then the prefixes
// in the order given.
std::vector<Confirmation> confirmWithPrefixes(Evaluator& evaluator, const Patch& patch,
                                              const std::vector<std::string>& cases, int pairs,
                                              const std::vector<int>& prefixes, double level = 0.95,
                                              std::uint64_t seed = 1,
                                              const Patch& against = Patch{});
// The same from runs already made (what confirm computes after measurePairs).
// `computation`: the pipelines summed as the measure "computation" (none when empty);
// `accuracyHigherIsBetter`: the accuracy's direction (the config's accuracy objective).
Confirmation estimateGains(const std::string& hash, const std::vector<PairedRuns>& runs,
                           double level, std::uint64_t seed,
                           const std::vector<std::string>& computation = {},
                           bool accuracyHigherIsBetter = false);

// The front confirmed: each member with a positive cost gain A/B-timed (interleaved pairs) on
// the training and the held-out cases. A race: every member gets `firstPairs` pairs, and only
// those whose time interval (computation where the config names it, else total) and accuracy
// interval do not lie below 0 (those that could still be confirmed) get the rest up to `pairs`. A
// member is confirmed when, on the held-out cases (the training cases when there are none), that
// interval lies above +minGain (timeVerdict) and the accuracy interval does not lie below 0. A
// member that fails on a case (the held-out ones were never run in the search) is recorded with its
// failure and not confirmed; the reference failing is an Error. Each member's frontP corrects its
// time p for the number of members timed.
struct ConfirmedMember {
  std::string name, hash;  // name: the member's file name in the run's pareto/ folder
  Objectives searched;     // what the search saw (deterministic cost gains)
  Confirmation train, heldOut;
  bool raced = false;       // dropped after the first pairs
  std::string timeMeasure;  // computation or total
  bool confirmed = false;   // faster beyond noise, no accuracy loss beyond noise
  // The front is many tests at once: the one-sided Wilcoxon p that the time measure's gain on
  // the deciding cases is above 0, Holm-adjusted over every member timed (a raced-out one with
  // its first pairs). Below 0.05: the gain holds even with the whole front tested together.
  double frontP = 1;
  std::string failure;  // not empty: the variant failed on a case (no estimates then)
};
struct FrontMember {
  std::string name;
  Patch patch;
  Objectives searched;
};
std::vector<ConfirmedMember> confirmFront(
    Evaluator& evaluator, const std::vector<FrontMember>& front,
    const std::vector<std::string>& trainCases, const std::vector<std::string>& heldOutCases,
    int firstPairs, int pairs, double minGain = kMinGain,
    const std::function<void(const std::string&)>& progress = {});
// The timer kf-search races front members with (race_pairs): interleaved pairs on the cases, the
// mean gains of the time measure (computation where the config names it, else total) and of the
// accuracy; out of the front when the time interval lies below 0 (slower beyond noise, whatever
// the cost said), or when the variant fails. Accuracy decides nothing here: the front keeps its
// trade-offs, and the cost's accuracy is the same run's.
FrontTimer timeOnCases(Evaluator& evaluator);

// confirmed.csv: a row per member, the mean gains over the training and the held-out cases.
std::string confirmedCsv(const std::vector<ConfirmedMember>& members, const TargetConfig& config);

// A run folder's front (pareto.csv, pareto/NNN.patch) confirmed as confirmFront does, on the
// run's training cases (unless !withTrain) and the target's held-out ones, with `firstPairs` pairs
// and up to `pairs` for the members not raced out: writes RUN/confirmed.csv, RUN/confirmed.txt
// and pareto.csv's confirmation columns (a second confirmation replaces them); returns the
// text of confirmed.txt. `dbOverride`: another database than the run's. A line on stderr as
// each member starts and ends (the confirmation of a front takes minutes).
std::string confirmRunFolder(const std::string& runDir, const std::string& dbOverride,
                             int firstPairs, int pairs, bool withTrain, double minGain = kMinGain);

// One evaluation of a patch on the cases (cached), as the search sees it.
struct Scored {
  std::string hash;
  Outcome outcome = Outcome::Ok;
  bool ok = false;
  Objectives gains;  // mean total and accuracy gains over the cases
};
// `costPipelines` not empty: the cost gain is those pipelines' (a search's cost_pipelines), as
// in minimise and ablate below.
std::vector<Scored> score(Evaluator& evaluator, const std::vector<Patch>& patches,
                          const std::vector<std::string>& cases,
                          const std::vector<std::string>& costPipelines = {});

// ddmin over the edits: the smallest sub-patch (1-minimal) whose evaluation is ok with mean cost
// gain >= minCost and mean accuracy gain >= minAccuracy. `tests` counts the sub-patches scored.
struct Minimisation {
  Patch minimal;
  Scored full, result;
  int tests = 0;
};
Minimisation minimise(Evaluator& evaluator, const Patch& patch,
                      const std::vector<std::string>& cases, double minCost, double minAccuracy,
                      const std::vector<std::string>& costPipelines = {});

// Each edit's contribution: the patch without it and the edit alone. effect = full - without
// (what is lost when the edit goes), sorted largest cost effect first.
struct EditEffect {
  int index = 0;  // position in the patch, from 0
  Edit edit;
  Scored without, alone;
  double costEffect = 0, accuracyEffect = 0;
};
struct Ablation {
  Scored full;
  std::vector<EditEffect> edits;
};
Ablation ablate(Evaluator& evaluator, const Patch& patch, const std::vector<std::string>& cases,
                const std::vector<std::string>& costPipelines = {});

}  // namespace kfgi
