#include "kfgi/validation.h"

#include <algorithm>
#include <cstdio>

#include "kfgi/config.h"

namespace kfgi {

bool Validation::ok() const {
  return std::all_of(cases.begin(), cases.end(), [](const CaseValidation& c) { return c.ok; });
}

std::string Validation::refusal(const TargetConfig& config) const {
  for (const auto& c : cases) {
    if (c.ok) continue;
    std::string args;
    if (const TestCase* t = findCase(config, c.caseName)) {
      for (const auto& a : t->args) args += (args.empty() ? "" : " ") + a;
    }
    return "not valid on validation case " + c.caseName + (args.empty() ? "" : " (" + args + ")") +
           ": " + c.why;
  }
  return "";
}

Validation validateOnCases(Evaluator& evaluator, const Patch& patch,
                           std::vector<std::string> cases) {
  const TargetConfig& cfg = evaluator.config();
  if (cases.empty()) cases = casesWithRole(cfg, CaseRole::Validation);
  Validation v;
  if (cases.empty()) return v;
  evaluator.ensureReference(cases);
  // One evaluation, one build: every case runs (only screen cases stop the others), so each is
  // judged whatever another did.
  const Evaluation e = evaluator.evaluate(patch, cases);
  for (const auto& name : cases) {
    CaseValidation c;
    c.caseName = name;
    const auto r = std::find_if(e.cases.begin(), e.cases.end(),
                                [&](const CaseResult& x) { return x.caseName == name; });
    if (r == e.cases.end() || r->outcome != Outcome::Ok) {
      const Outcome o = r != e.cases.end() ? r->outcome : e.outcome;
      const std::string& detail = r != e.cases.end() ? r->detail : e.detail;
      c.why = toString(o) + (detail.empty() ? "" : ": " + detail);
      v.cases.push_back(c);
      continue;
    }
    const CaseMetrics ref = evaluator.reference(name);
    c.accuracyGain = gain(ref.accuracy, r->metrics.accuracy, cfg.accuracyObjective.higherIsBetter);
    c.ok = c.accuracyGain >= -cfg.validationTolerance;
    if (!c.ok) {
      char why[256];
      std::snprintf(why, sizeof why,
                    "%s %g against the reference's %g (%+.2f %%, beyond the %g %% "
                    "validation.accuracy_tolerance)",
                    cfg.accuracyObjective.name.c_str(), r->metrics.accuracy, ref.accuracy,
                    c.accuracyGain, cfg.validationTolerance);
      c.why = why;
    }
    v.cases.push_back(c);
  }
  return v;
}

}  // namespace kfgi
