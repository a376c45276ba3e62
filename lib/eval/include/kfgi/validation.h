// The validation rule: a candidate judged under the program's contract, on the cases of role
// validation (the settings and inputs users run the program with beyond the benchmark's one).
// Never fitness; every pick, stage base and confirmed patch must pass it.
#pragma once

#include <string>
#include <vector>

#include "kfgi/eval.h"
#include "kfgi/patch.h"

namespace kfgi {

struct CaseValidation {
  std::string caseName;
  bool ok = false;
  std::string why;          // what failed, when !ok ("" when ok)
  double accuracyGain = 0;  // against the reference on this case (when it ran ok)
};
struct Validation {
  std::vector<CaseValidation> cases;
  bool ok() const;
  // "not valid on validation case C (ARGS): WHY" for the first case that failed ("" when ok).
  std::string refusal(const TargetConfig& config) const;
};

// The patch on each case (default: every case of role validation): refused on a case when its
// run is not ok (it fails, or the config's `valid` rule rejects it) or its accuracy is worse than
// the reference's by more than validation.accuracy_tolerance %. A config with no validation case
// passes every patch (cases empty). Results come from, and go to, the evaluator's cache.
Validation validateOnCases(Evaluator& evaluator, const Patch& patch,
                           std::vector<std::string> cases = {});

}  // namespace kfgi
