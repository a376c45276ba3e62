#include "kfgi/confirm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

#include "kfgi/error.h"
#include "kfgi/validation.h"

namespace kfgi {

namespace {

double measureOf(const CaseMetrics& m, const std::string& measure,
                 const std::vector<std::string>& computation) {
  if (measure == "accuracy") return m.accuracy;
  if (measure == "total") return m.totalCost();
  if (measure == "computation") {
    double sum = 0;
    for (const auto& p : computation) {
      const auto it = m.pipelines.find(p);
      if (it != m.pipelines.end()) sum += it->second;
    }
    return sum;
  }
  const auto it = m.pipelines.find(measure);
  return it == m.pipelines.end() ? 0 : it->second;
}

GainEstimate estimate(const std::string& caseName, const std::string& measure,
                      const std::vector<double>& gains, const std::vector<double>& differences,
                      double level, std::uint64_t seed) {
  GainEstimate e;
  e.caseName = caseName;
  e.measure = measure;
  e.median = median(gains);
  e.interval = bootstrapMedian(gains, level, 10000, seed);
  e.p = wilcoxonSignedRank(differences);
  e.pairs = static_cast<int>(gains.size());
  return e;
}

// Each timed member's frontP: the one-sided p (faster) of its time measure on the deciding cases,
// Holm-adjusted over the members timed.
void adjustOverFront(std::vector<ConfirmedMember>& members, bool heldOut) {
  std::vector<double> p;
  std::vector<ConfirmedMember*> timed;
  for (auto& c : members) {
    if (!c.failure.empty()) continue;
    const GainEstimate& e = (heldOut ? c.heldOut : c.train).find("mean", c.timeMeasure);
    p.push_back(e.median > 0 ? e.p / 2 : 1 - e.p / 2);
    timed.push_back(&c);
  }
  const std::vector<double> adjusted = holmAdjusted(p);
  for (std::size_t i = 0; i < timed.size(); ++i) timed[i]->frontP = adjusted[i];
}

Patch subPatch(const Patch& p, const std::vector<int>& keep) {
  Patch out;
  for (int k : keep) out.edits.push_back(p.edits[static_cast<std::size_t>(k)]);
  return out;
}

}  // namespace

void checkMinGain(double minGain) {
  if (!std::isfinite(minGain) || minGain < 0 || minGain > 100)
    throw Error("--min-gain " + std::to_string(minGain) +
                ": the smallest time gain confirmed must be a finite number in [0, 100] (%)");
}

Verdict timeVerdict(const Interval& gain, double minGain) {
  if (gain.lo > minGain) return Verdict::Faster;
  if (gain.hi < -minGain) return Verdict::Slower;
  return Verdict::NoDifference;
}

Verdict timeVerdict(const GainEstimate& e, double minGain) {
  return timeVerdict(e.interval, minGain);
}

const char* toString(Verdict v) {
  switch (v) {
    case Verdict::Faster:
      return "faster";
    case Verdict::Slower:
      return "slower";
    case Verdict::NoDifference:
      break;
  }
  return "no difference";
}

const GainEstimate& Confirmation::find(const std::string& caseName,
                                       const std::string& measure) const {
  for (const auto& e : estimates) {
    if (e.caseName == caseName && e.measure == measure) return e;
  }
  throw Error("no estimate of " + measure + " on case '" + caseName + "'");
}

Confirmation estimateGains(const std::string& hash, const std::vector<PairedRuns>& runs,
                           double level, std::uint64_t seed,
                           const std::vector<std::string>& computation,
                           bool accuracyHigherIsBetter) {
  Confirmation c;
  c.hash = hash;
  c.level = level;
  if (runs.empty()) return c;
  c.pairs = static_cast<int>(runs.front().reference.size());
  std::vector<double> meanTotal(static_cast<std::size_t>(c.pairs), 0),
      meanAccuracy(static_cast<std::size_t>(c.pairs), 0),
      meanComputation(static_cast<std::size_t>(c.pairs), 0);
  for (const PairedRuns& r : runs) {
    std::vector<std::string> measures = {"accuracy"};
    for (const auto& [name, v] : r.reference.front().pipelines) measures.push_back(name);
    if (!computation.empty()) measures.push_back("computation");
    measures.push_back("total");
    for (const auto& m : measures) {
      std::vector<double> g, d;
      for (std::size_t i = 0; i < r.reference.size(); ++i) {
        const double ref = measureOf(r.reference[i], m, computation),
                     var = measureOf(r.variant[i], m, computation);
        const bool higher = m == "accuracy" && accuracyHigherIsBetter;
        g.push_back(gain(ref, var, higher));
        d.push_back(higher ? var - ref : ref - var);
        const double n = static_cast<double>(runs.size());
        if (m == "total") meanTotal[i] += g.back() / n;
        if (m == "accuracy") meanAccuracy[i] += g.back() / n;
        if (m == "computation") meanComputation[i] += g.back() / n;
      }
      c.estimates.push_back(estimate(r.caseName, m, g, d, level, seed));
    }
  }
  // Over the cases: the search's objectives, pair by pair (Wilcoxon on the mean gains: their
  // sign is that of reference - variant).
  c.estimates.push_back(estimate("mean", "accuracy", meanAccuracy, meanAccuracy, level, seed));
  if (!computation.empty()) {
    c.estimates.push_back(
        estimate("mean", "computation", meanComputation, meanComputation, level, seed));
  }
  c.estimates.push_back(estimate("mean", "total", meanTotal, meanTotal, level, seed));
  return c;
}

Confirmation confirm(Evaluator& evaluator, const Patch& patch,
                     const std::vector<std::string>& cases, int pairs, double level,
                     std::uint64_t seed, const Patch& against) {
  return confirmWithPrefixes(evaluator, patch, cases, pairs, {}, level, seed, against).front();
}

std::vector<Confirmation> confirmWithPrefixes(Evaluator& evaluator, const Patch& patch,
                                              const std::vector<std::string>& cases, int pairs,
                                              const std::vector<int>& prefixes, double level,
                                              std::uint64_t seed, const Patch& against) {
  if (pairs < 2) throw Error("confirm needs at least 2 A/B pairs");
  for (int k : prefixes) {
    if (k < 2 || k >= pairs)
      throw Error("confirm: the first " + std::to_string(k) + " of " + std::to_string(pairs) +
                  " pairs: a prefix needs 2 <= pairs < the pairs measured");
  }
  const auto runs = evaluator.measurePairs(patch, cases, pairs, against);
  const std::string hash = applyPatch(patch, evaluator.index()).hash;
  const auto estimate = [&](const std::vector<PairedRuns>& r) {
    return estimateGains(hash, r, level, seed, evaluator.config().metrics.computation,
                         evaluator.config().accuracyObjective.higherIsBetter);
  };
  std::vector<Confirmation> out = {estimate(runs)};
  for (int k : prefixes) {
    std::vector<PairedRuns> first = runs;
    for (auto& c : first) {
      c.reference.resize(std::min(c.reference.size(), static_cast<std::size_t>(k)));
      c.variant.resize(std::min(c.variant.size(), static_cast<std::size_t>(k)));
    }
    out.push_back(estimate(first));
  }
  return out;
}

namespace {
// Runs of the same cases, in the same order, one after the other: `more` appended to `runs`.
void appendPairs(std::vector<PairedRuns>& runs, const std::vector<PairedRuns>& more) {
  for (std::size_t c = 0; c < runs.size() && c < more.size(); ++c) {
    runs[c].reference.insert(runs[c].reference.end(), more[c].reference.begin(),
                             more[c].reference.end());
    runs[c].variant.insert(runs[c].variant.end(), more[c].variant.begin(), more[c].variant.end());
  }
}
}  // namespace

namespace {
// What confirmFront times each member with.
struct FrontPlan {
  std::vector<std::string> cases;  // the training cases, then the held-out ones
  std::size_t trainCount = 0;
  bool heldOut = false;  // held-out cases decide (else the training ones)
  int firstPairs = 0, pairs = 0;
  double minGain = kMinGain;
  std::vector<std::string> computation;
  bool higher = false;
  std::string measure;
};

// One member A/B-timed: firstPairs, then up to pairs unless raced out; c.failure when it fails.
void timeMember(Evaluator& evaluator, const FrontMember& m, const FrontPlan& p,
                ConfirmedMember& c) {
  std::vector<PairedRuns> runs;
  try {
    runs = evaluator.measurePairs(m.patch, p.cases, p.firstPairs);
  } catch (const VariantFailed& e) {  // it fails where the search did not run it: not confirmed
    c.failure = e.what();
    return;
  }
  auto split = [&] {
    const auto middle = runs.begin() + static_cast<long>(p.trainCount);
    c.train = estimateGains(c.hash, {runs.begin(), middle}, 0.95, 1, p.computation, p.higher);
    c.heldOut = estimateGains(c.hash, {middle, runs.end()}, 0.95, 1, p.computation, p.higher);
  };
  split();
  const Confirmation& first = p.heldOut ? c.heldOut : c.train;
  // Out of the race once it cannot be confirmed: slower, or less accurate, beyond noise.
  if (first.find("mean", p.measure).interval.hi < 0 ||
      first.find("mean", "accuracy").interval.hi < 0) {
    c.raced = true;
  } else if (p.pairs > p.firstPairs) {
    try {
      appendPairs(runs, evaluator.measurePairs(m.patch, p.cases, p.pairs - p.firstPairs));
    } catch (const VariantFailed& e) {  // (a variant that fails now and then)
      c.failure = e.what();
      return;
    }
    split();
  }
  const Confirmation& decisive = p.heldOut ? c.heldOut : c.train;
  // Faster beyond noise and the smallest gain claimed, and no accuracy loss beyond noise.
  c.confirmed = timeVerdict(decisive.find("mean", p.measure), p.minGain) == Verdict::Faster &&
                decisive.find("mean", "accuracy").interval.hi >= 0;
}
}  // namespace

std::vector<ConfirmedMember> confirmFront(Evaluator& evaluator,
                                          const std::vector<FrontMember>& front,
                                          const std::vector<std::string>& trainCases,
                                          const std::vector<std::string>& heldOutCases,
                                          int firstPairs, int pairs, double minGain,
                                          const std::function<void(const std::string&)>& progress) {
  if (firstPairs < 2 || pairs < firstPairs) throw Error("confirm: need 2 <= first pairs <= pairs");
  checkMinGain(minGain);
  FrontPlan p;
  p.cases = trainCases;
  p.cases.insert(p.cases.end(), heldOutCases.begin(), heldOutCases.end());
  p.trainCount = trainCases.size();
  p.heldOut = !heldOutCases.empty();
  p.firstPairs = firstPairs;
  p.pairs = pairs;
  p.minGain = minGain;
  p.computation = evaluator.config().metrics.computation;
  p.higher = evaluator.config().accuracyObjective.higherIsBetter;
  p.measure = p.computation.empty() ? "total" : "computation";
  std::vector<ConfirmedMember> out;
  const auto timed = std::count_if(front.begin(), front.end(),
                                   [](const FrontMember& m) { return m.searched.cost > 0; });
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  for (const FrontMember& m : front) {
    if (m.searched.cost <= 0) continue;
    say("member " + m.name + " (" + std::to_string(out.size() + 1) + " of " +
        std::to_string(timed) + "): " + std::to_string(firstPairs) + " pairs on " +
        std::to_string(p.cases.size()) + " case(s)" +
        (pairs > firstPairs ? ", up to " + std::to_string(pairs) + " unless raced out" : ""));
    ConfirmedMember c;
    c.name = m.name;
    c.searched = m.searched;
    c.timeMeasure = p.measure;
    c.hash = applyPatch(m.patch, evaluator.index()).hash;
    // Under the program's contract first: a member a validation case refuses is not timed.
    if (const Validation v = validateOnCases(evaluator, m.patch); !v.ok()) {
      c.failure = v.refusal(evaluator.config());
    } else {
      timeMember(evaluator, m, p, c);
    }
    if (!c.failure.empty()) {
      say("member " + m.name + ": " + c.failure);
    } else {
      const GainEstimate& t = (p.heldOut ? c.heldOut : c.train).find("mean", p.measure);
      char line[160];
      std::snprintf(line, sizeof line, "member %s: %s %+.2f %% [%+.2f, %+.2f]: %s", m.name.c_str(),
                    p.measure.c_str(), t.median, t.interval.lo, t.interval.hi,
                    c.confirmed ? "confirmed"
                    : c.raced   ? "raced out"
                                : "not confirmed");
      say(line);
    }
    out.push_back(std::move(c));
  }
  adjustOverFront(out, p.heldOut);
  return out;
}

FrontTimer timeOnCases(Evaluator& evaluator) {
  return [&evaluator](const Individual& member, const std::vector<std::string>& cases, int pairs) {
    const auto& computation = evaluator.config().metrics.computation;
    FrontTiming t;
    t.measure = computation.empty() ? "total" : "computation";
    t.pairs = pairs;
    try {
      const Confirmation c =
          estimateGains(member.hash, evaluator.measurePairs(member.patch, cases, pairs), 0.95, 1,
                        computation, evaluator.config().accuracyObjective.higherIsBetter);
      const GainEstimate& time = c.find("mean", t.measure);
      const GainEstimate& accuracy = c.find("mean", "accuracy");
      t.timeMedian = time.median;
      t.timeLo = time.interval.lo;
      t.timeHi = time.interval.hi;
      t.accuracyMedian = accuracy.median;
      t.accuracyLo = accuracy.interval.lo;
      t.accuracyHi = accuracy.interval.hi;
      t.racedOut =
          t.timeHi < 0;  // the front keeps its accuracy trade-offs; time is what the race checks
    } catch (const VariantFailed& e) {
      t.failure = e.what();
      t.racedOut = true;
    }
    return t;
  };
}

std::string confirmedCsv(const std::vector<ConfirmedMember>& members, const TargetConfig& config) {
  std::string csv = "member,variant,cost_" + config.costObjective.column() + ",cost_" +
                    config.accuracyObjective.column() + ",pairs,raced";
  const char* sets[] = {"train", "heldout"};
  const char* measures[] = {"computation", "total", "accuracy"};
  for (const char* set : sets) {
    for (const char* m : measures) {
      for (const char* part : {"median", "lo", "hi"})
        csv.append(",").append(set).append(".").append(m).append(".").append(part);
    }
  }
  csv += ",front_p,confirmed,failure\n";
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return std::string(buf);
  };
  for (const auto& c : members) {
    csv.append(c.name)
        .append(",")
        .append(c.hash)
        .append(",")
        .append(num(c.searched.cost))
        .append(",")
        .append(num(c.searched.accuracy));
    csv.append(",")
        .append(std::to_string(c.heldOut.pairs ? c.heldOut.pairs : c.train.pairs))
        .append(c.raced ? ",1" : ",0");
    for (const Confirmation* set : {&c.train, &c.heldOut}) {
      for (const char* m : measures) {
        const GainEstimate* e = nullptr;
        for (const auto& x : set->estimates) {
          if (x.caseName == "mean" && x.measure == m) e = &x;
        }
        if (e)
          csv.append(",")
              .append(num(e->median))
              .append(",")
              .append(num(e->interval.lo))
              .append(",")
              .append(num(e->interval.hi));
        else
          csv.append(",,,");
      }
    }
    std::string failure = c.failure;  // one CSV field
    for (char& ch : failure) {
      if (ch == ',' || ch == '\n' || ch == '"') ch = ch == '"' ? '\'' : ch == ',' ? ';' : ' ';
    }
    char frontP[32] = "";
    if (c.failure.empty()) std::snprintf(frontP, sizeof frontP, "%.4g", c.frontP);
    csv.append(",").append(frontP);
    csv.append(c.confirmed ? ",1," : ",0,").append(failure).append("\n");
  }
  return csv;
}

std::vector<Scored> score(Evaluator& evaluator, const std::vector<Patch>& patches,
                          const std::vector<std::string>& cases,
                          const std::vector<std::string>& costPipelines) {
  const auto results = evaluator.evaluateBatch(patches, cases, 1);
  std::vector<Scored> out;
  for (const Evaluation& e : results) {
    Scored s;
    s.hash = e.hash;
    s.outcome = e.outcome;
    s.ok = e.outcome == Outcome::Ok && !e.cases.empty();
    if (s.ok) {
      std::vector<CaseGains> g;
      for (const auto& c : e.cases)
        g.push_back(gains(evaluator.reference(c.caseName), c.metrics, c.caseName,
                          evaluator.config().accuracyObjective.higherIsBetter, costPipelines));
      s.gains = meanGains(g);
    }
    out.push_back(s);
  }
  return out;
}

Minimisation minimise(Evaluator& evaluator, const Patch& patch,
                      const std::vector<std::string>& cases, double minCost, double minAccuracy,
                      const std::vector<std::string>& costPipelines) {
  Minimisation m;
  auto passes = [&](const Scored& s) {
    return s.ok && s.gains.cost >= minCost && s.gains.accuracy >= minAccuracy;
  };
  m.full = score(evaluator, {patch}, cases, costPipelines).front();
  ++m.tests;
  if (!passes(m.full)) {
    const std::string& costName = evaluator.config().costObjective.name;
    const std::string& accuracyName = evaluator.config().accuracyObjective.name;
    throw Error("the whole patch does not pass the test itself (outcome " +
                toString(m.full.outcome) + ", " + costName + " gain " +
                std::to_string(m.full.gains.cost) + " %, " + accuracyName + " gain " +
                std::to_string(m.full.gains.accuracy) + " %; needs " + costName +
                " >= " + std::to_string(minCost) + " and " + accuracyName +
                " >= " + std::to_string(minAccuracy) + ")");
  }
  std::vector<int> c(patch.edits.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = static_cast<int>(k);
  Scored best = m.full;
  auto test = [&](const std::vector<int>& keep) {
    const Scored s = score(evaluator, {subPatch(patch, keep)}, cases, costPipelines).front();
    ++m.tests;
    if (passes(s)) best = s;
    return passes(s);
  };
  std::size_t n = 2;
  while (c.size() >= 2) {
    // Split into n chunks as equal as can be.
    std::vector<std::vector<int>> chunks;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t from = i * c.size() / n, to = (i + 1) * c.size() / n;
      if (to > from)
        chunks.emplace_back(c.begin() + static_cast<std::ptrdiff_t>(from),
                            c.begin() + static_cast<std::ptrdiff_t>(to));
    }
    bool reduced = false;
    for (const auto& chunk : chunks) {
      if (test(chunk)) {
        c = chunk;
        n = 2;
        reduced = true;
        break;
      }
    }
    if (!reduced && chunks.size() > 2) {
      for (const auto& chunk : chunks) {
        std::vector<int> complement;
        std::set_difference(c.begin(), c.end(), chunk.begin(), chunk.end(),
                            std::back_inserter(complement));
        if (test(complement)) {
          c = complement;
          n = std::max<std::size_t>(n - 1, 2);
          reduced = true;
          break;
        }
      }
    }
    if (!reduced) {
      if (n >= c.size()) break;
      n = std::min(c.size(), 2 * n);
    }
  }
  m.minimal = subPatch(patch, c);
  m.result =
      score(evaluator, {m.minimal}, cases, costPipelines).front();  // cached: the last passing test
  return m;
}

Ablation ablate(Evaluator& evaluator, const Patch& patch, const std::vector<std::string>& cases,
                const std::vector<std::string>& costPipelines) {
  Ablation a;
  std::vector<Patch> batch = {patch};
  const int n = static_cast<int>(patch.edits.size());
  for (int k = 0; k < n; ++k) {
    std::vector<int> rest;
    for (int j = 0; j < n; ++j) {
      if (j != k) rest.push_back(j);
    }
    batch.push_back(subPatch(patch, rest));
    batch.push_back(subPatch(patch, {k}));
  }
  const auto scored = score(evaluator, batch, cases, costPipelines);
  a.full = scored.front();
  for (int k = 0; k < n; ++k) {
    EditEffect e;
    e.index = k;
    e.edit = patch.edits[static_cast<std::size_t>(k)];
    e.without = scored[1 + 2 * static_cast<std::size_t>(k)];
    e.alone = scored[2 + 2 * static_cast<std::size_t>(k)];
    // A patch that fails without the edit: the edit is needed (its effect is all of the gain).
    const Objectives without = e.without.ok ? e.without.gains : Objectives{};
    e.costEffect = a.full.gains.cost - without.cost;
    e.accuracyEffect = a.full.gains.accuracy - without.accuracy;
    a.edits.push_back(e);
  }
  std::stable_sort(a.edits.begin(), a.edits.end(), [](const EditEffect& x, const EditEffect& y) {
    return x.costEffect != y.costEffect ? x.costEffect > y.costEffect
                                        : x.accuracyEffect > y.accuracyEffect;
  });
  return a;
}

}  // namespace kfgi
