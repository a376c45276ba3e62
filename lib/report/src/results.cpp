#include "kfgi/results.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "kfgi/error.h"

namespace kfgi {

namespace {

double measureOf(const CaseMetrics& m, const std::string& measure) {
  if (measure == "accuracy") return m.accuracy;
  if (measure == "total") return m.totalCost();
  const auto it = m.pipelines.find(measure);
  return it == m.pipelines.end() ? 0 : it->second;
}

GainEstimate estimate(const std::string& caseName, const std::string& measure, const std::vector<double>& gains,
                      const std::vector<double>& differences, double level, std::uint64_t seed) {
  GainEstimate e;
  e.caseName = caseName;
  e.measure = measure;
  e.median = median(gains);
  e.interval = bootstrapMedian(gains, level, 10000, seed);
  e.p = wilcoxonSignedRank(differences);
  e.pairs = static_cast<int>(gains.size());
  return e;
}

Patch subPatch(const Patch& p, const std::vector<int>& keep) {
  Patch out;
  for (int k : keep) out.edits.push_back(p.edits[static_cast<std::size_t>(k)]);
  return out;
}

}  // namespace

const GainEstimate& Confirmation::find(const std::string& caseName, const std::string& measure) const {
  for (const auto& e : estimates) {
    if (e.caseName == caseName && e.measure == measure) return e;
  }
  throw Error("no estimate of " + measure + " on case '" + caseName + "'");
}

Confirmation estimateGains(const std::string& hash, const std::vector<PairedRuns>& runs, double level,
                           std::uint64_t seed) {
  Confirmation c;
  c.hash = hash;
  c.level = level;
  if (runs.empty()) return c;
  c.pairs = static_cast<int>(runs.front().reference.size());
  std::vector<double> meanTotal(static_cast<std::size_t>(c.pairs), 0), meanAccuracy(static_cast<std::size_t>(c.pairs), 0);
  for (const PairedRuns& r : runs) {
    std::vector<std::string> measures = {"accuracy"};
    for (const auto& [name, v] : r.reference.front().pipelines) measures.push_back(name);
    measures.push_back("total");
    for (const auto& m : measures) {
      std::vector<double> g, d;
      for (std::size_t i = 0; i < r.reference.size(); ++i) {
        const double ref = measureOf(r.reference[i], m), var = measureOf(r.variant[i], m);
        g.push_back(gain(ref, var));
        d.push_back(ref - var);
        const double n = static_cast<double>(runs.size());
        if (m == "total") meanTotal[i] += g.back() / n;
        if (m == "accuracy") meanAccuracy[i] += g.back() / n;
      }
      c.estimates.push_back(estimate(r.caseName, m, g, d, level, seed));
    }
  }
  // Over the cases: the search's objectives, pair by pair (Wilcoxon on the mean gains: their
  // sign is that of reference - variant).
  c.estimates.push_back(estimate("mean", "accuracy", meanAccuracy, meanAccuracy, level, seed));
  c.estimates.push_back(estimate("mean", "total", meanTotal, meanTotal, level, seed));
  return c;
}

Confirmation confirm(Evaluator& evaluator, const Patch& patch, const std::vector<std::string>& cases, int pairs,
                     double level, std::uint64_t seed) {
  if (pairs < 2) throw Error("confirm needs at least 2 A/B pairs");
  const auto runs = evaluator.measurePairs(patch, cases, pairs);
  return estimateGains(applyPatch(patch, evaluator.index()).hash, runs, level, seed);
}

std::vector<Scored> score(Evaluator& evaluator, const std::vector<Patch>& patches, const std::vector<std::string>& cases) {
  const auto results = evaluator.evaluateBatch(patches, cases, 1);
  std::vector<Scored> out;
  for (const Evaluation& e : results) {
    Scored s;
    s.hash = e.hash;
    s.outcome = e.outcome;
    s.ok = e.outcome == "ok" && !e.cases.empty();
    if (s.ok) {
      std::vector<CaseGains> g;
      for (const auto& c : e.cases) g.push_back(gains(evaluator.reference(c.caseName), c.metrics, c.caseName));
      s.gains = meanGains(g);
    }
    out.push_back(s);
  }
  return out;
}

Minimisation minimise(Evaluator& evaluator, const Patch& patch, const std::vector<std::string>& cases, double minExt,
                      double minAte) {
  Minimisation m;
  auto passes = [&](const Scored& s) { return s.ok && s.gains.ext >= minExt && s.gains.ate >= minAte; };
  m.full = score(evaluator, {patch}, cases).front();
  ++m.tests;
  if (!passes(m.full)) {
    throw Error("the whole patch does not pass the test itself (outcome " + m.full.outcome + ", EXT gain " +
                std::to_string(m.full.gains.ext) + " %, ATE gain " + std::to_string(m.full.gains.ate) +
                " %; needs EXT >= " + std::to_string(minExt) + " and ATE >= " + std::to_string(minAte) + ")");
  }
  std::vector<int> c(patch.edits.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = static_cast<int>(k);
  Scored best = m.full;
  auto test = [&](const std::vector<int>& keep) {
    const Scored s = score(evaluator, {subPatch(patch, keep)}, cases).front();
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
      if (to > from) chunks.emplace_back(c.begin() + static_cast<std::ptrdiff_t>(from), c.begin() + static_cast<std::ptrdiff_t>(to));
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
        std::set_difference(c.begin(), c.end(), chunk.begin(), chunk.end(), std::back_inserter(complement));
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
  m.result = score(evaluator, {m.minimal}, cases).front();  // cached: the last passing test
  return m;
}

Ablation ablate(Evaluator& evaluator, const Patch& patch, const std::vector<std::string>& cases) {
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
  const auto scored = score(evaluator, batch, cases);
  a.full = scored.front();
  for (int k = 0; k < n; ++k) {
    EditEffect e;
    e.index = k;
    e.edit = patch.edits[static_cast<std::size_t>(k)];
    e.without = scored[static_cast<std::size_t>(1 + 2 * k)];
    e.alone = scored[static_cast<std::size_t>(2 + 2 * k)];
    // A patch that fails without the edit: the edit is needed (its effect is all of the gain).
    const Objectives without = e.without.ok ? e.without.gains : Objectives{};
    e.extEffect = a.full.gains.ext - without.ext;
    e.ateEffect = a.full.gains.ate - without.ate;
    a.edits.push_back(e);
  }
  std::stable_sort(a.edits.begin(), a.edits.end(), [](const EditEffect& x, const EditEffect& y) {
    return x.extEffect != y.extEffect ? x.extEffect > y.extEffect : x.ateEffect > y.ateEffect;
  });
  return a;
}

}  // namespace kfgi
