// The comparison of runs (kf-compare): the fronts re-measured on the held-out cases, the best
// members A/B-timed (and kept), hypervolumes, behaviour cells, Mann-Whitney U with A12, the
// fronts' and convergence figures.
#include "kfgi/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "figures.h"
#include "kfgi/error.h"
#include "kfgi/stats.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;

namespace kfgi {

using figures::axisRanges;
using figures::hiddenNote;
using figures::kPng;
using figures::num;
using figures::signedPct;

std::vector<HeldOutMember> heldOutFront(Evaluator& evaluator, const RunData& run,
                                        const std::vector<std::string>& cases) {
  std::vector<HeldOutMember> out;
  for (const auto& m : evaluateMembers(evaluator, run.front, cases, run.settings.costPipelines)) {
    if (m.gains.size() != cases.size()) continue;  // failed on a held-out case
    out.push_back({m.member, meanGains(m.gains)});
  }
  return out;
}

namespace {
// The rule both tables use: of the members whose accuracy gain is not below 0, the one with the
// best cost gain (the first of equals); nullptr when none.
template <class Member, class GainsOf>
const Member* bestOfNoAccuracyLoss(const std::vector<Member>& members, GainsOf gainsOf) {
  const Member* best = nullptr;
  for (const auto& m : members) {
    const Objectives& g = gainsOf(m);
    if (g.accuracy >= 0 && (!best || g.cost > gainsOf(*best).cost)) best = &m;
  }
  return best;
}
}  // namespace

const HeldOutMember* bestAtNoAccuracyLoss(const std::vector<HeldOutMember>& members) {
  return bestOfNoAccuracyLoss(members,
                              [](const HeldOutMember& m) -> const Objectives& { return m.gains; });
}

const Individual* trainingPick(const RunData& run) {
  return bestOfNoAccuracyLoss(
      run.front, [](const Individual& m) -> const Objectives& { return m.objectives; });
}

namespace {
// `pick` (a training pick of `run`, or null) among the run's held-out members.
const HeldOutMember* heldOutOf(const ComparedRun& run, const Individual* pick) {
  if (!pick) return nullptr;
  for (const auto& m : run.heldOut)
    if (m.member.hash == pick->hash) return &m;
  return nullptr;
}
}  // namespace

const HeldOutMember* heldOutPick(const ComparedRun& run) {
  return heldOutOf(run, trainingPick(run.run));
}

bool keepsAccuracy(const HeldOutMember* pick) { return pick && pick->gains.accuracy >= 0; }

double keptGain(const HeldOutMember* pick) {
  return keepsAccuracy(pick) && pick->gains.cost >= 0 ? pick->gains.cost : 0.0;
}

namespace {
constexpr const char* kTimedHeader =
    "variant,cases,pairs,measure,time_median,time_lo,time_hi,accuracy_median,accuracy_lo,"
    "accuracy_hi,failure";
std::string joined(const std::vector<std::string>& cases) {
  std::string out;
  for (const auto& c : cases) {
    if (!out.empty()) out += ' ';
    out += c;
  }
  return out;
}
}  // namespace

TimingCache::TimingCache(std::string file) : file_(std::move(file)) {
  std::ifstream in(file_);
  if (!in) return;  // nothing timed yet
  std::string line;
  std::getline(in, line);
  if (line != kTimedHeader)
    throw Error(file_ + ": not a table of timings (its first line is not '" +
                std::string(kTimedHeader) + "')");
  for (int n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = csvFields(line);
    try {
      if (f.size() < 10) throw Error("too few fields");
      FrontTiming t;
      t.hash = f[0];
      t.pairs = std::stoi(f[2]);
      t.measure = f[3];
      double* values[] = {&t.timeMedian,     &t.timeLo,     &t.timeHi,
                          &t.accuracyMedian, &t.accuracyLo, &t.accuracyHi};
      for (std::size_t k = 0; k < 6; ++k) values[k][0] = std::stod(f[4 + k]);
      for (std::size_t k = 10; k < f.size(); ++k) {
        if (k > 10) t.failure += ',';
        t.failure += f[k];
      }
      rows_.emplace_back(f[1], t);
    } catch (const std::exception& e) {
      throw Error(file_ + ":" + std::to_string(n) + ": a malformed timing (" + e.what() + ")");
    }
  }
}

FrontTiming TimingCache::time(const Individual& member, const std::vector<std::string>& cases,
                              int pairs, const FrontTimer& timer) {
  const std::string key = joined(cases);
  for (const auto& [c, t] : rows_) {
    if (t.hash == member.hash && c == key && t.pairs == pairs) return t;
  }
  FrontTiming t = timer(member, cases, pairs);
  t.hash = member.hash;
  std::replace(t.failure.begin(), t.failure.end(), '\n', ' ');
  rows_.emplace_back(key, t);
  std::string csv = std::string(kTimedHeader) + "\n";
  for (const auto& [c, r] : rows_) {
    csv += r.hash + "," + c + "," + std::to_string(r.pairs) + "," + r.measure + "," +
           num(r.timeMedian, "%.4f") + "," + num(r.timeLo, "%.4f") + "," + num(r.timeHi, "%.4f") +
           "," + num(r.accuracyMedian, "%.4f") + "," + num(r.accuracyLo, "%.4f") + "," +
           num(r.accuracyHi, "%.4f") + "," + r.failure + "\n";
  }
  fs::create_directories(fs::path(file_).parent_path());
  writeTextFile(file_, csv);
  return t;
}

namespace {
// Each pair of methods compared by Mann-Whitney U on each measure of their runs (NaN values, a
// run without that measure, left out), with Vargha and Delaney's A12 (the chance that a run of
// the first beats one of the second).
using ByMethod = std::map<std::string, std::vector<double>>;
std::string mannWhitneyTable(const std::vector<std::pair<std::string, const ByMethod*>>& measures) {
  std::string md =
      "\n## Mann-Whitney U between methods (two-sided), with Vargha-Delaney A12\n\n| methods |";
  std::string rule = "| --- |";
  for (const auto& [name, values] : measures) {
    md += " U (" + name + ") | p | A12 |";
    rule += " --- | --- | --- |";
  }
  md += "\n" + rule + "\n";
  const auto finite = [](const ByMethod& by, const std::string& method) {
    std::vector<double> x;
    const auto it = by.find(method);
    if (it == by.end()) return x;
    for (double v : it->second)
      if (std::isfinite(v)) x.push_back(v);
    return x;
  };
  const ByMethod& methods = *measures.front().second;
  for (auto a = methods.begin(); a != methods.end(); ++a) {
    for (auto b = std::next(a); b != methods.end(); ++b) {
      md += "| " + a->first + " vs " + b->first + " |";
      for (const auto& [name, values] : measures) {
        const MannWhitney t = mannWhitneyU(finite(*values, a->first), finite(*values, b->first));
        for (const std::string& cell : {num(t.u, "%.1f"), num(t.p, "%.3g"), num(t.a12, "%.2f")}) {
          md += ' ';
          md += cell;
          md += " |";
        }
      }
      md += "\n";
    }
  }
  if (methods.size() < 2) {
    md += "| (one method only: nothing to test) |";
    for (std::size_t k = 0; k < measures.size(); ++k) md += " | | |";
    md += "\n";
  }
  md +=
      "\nA12 above 0.5: the first method's runs tend to be higher (0.56, 0.64 and 0.71 are "
      "Vargha and Delaney's small, medium and large effects).\n";
  return md;
}

// "median [Q1, Q3]" of the values.
std::string medianIqr(const std::vector<double>& v, const char* format, bool pct) {
  std::vector<double> x;
  for (double d : v)
    if (std::isfinite(d)) x.push_back(d);
  if (x.empty()) return "-";
  const auto f = [&](double d) { return pct ? signedPct(d) : num(d, format); };
  return f(median(x)) + " [" + f(quantile(x, 0.25)) + ", " + f(quantile(x, 0.75)) + "]";
}

// The behaviour cells a run reached: distinct descriptors of its valid individuals.
double cellsReached(const RunData& r) {
  std::set<BehaviourDescriptor> cells;
  for (const auto& g : r.generations) {
    for (const auto& i : g)
      if (i.valid) cells.insert(i.descriptor);
  }
  return static_cast<double>(cells.size());
}

// A run's convergence: after each generation, the evaluations so far and the best cost gain so
// far among valid individuals with no accuracy loss (0, the base, until one has a gain).
std::vector<std::pair<double, double>> convergenceOf(const RunData& r) {
  const std::vector<long>& evaluations = r.evaluationsAfter;
  std::vector<std::pair<double, double>> out;
  double best = 0;
  for (std::size_t g = 0; g < r.generations.size(); ++g) {
    for (const auto& i : r.generations[g])
      if (i.valid && i.objectives.accuracy >= 0) best = std::max(best, i.objectives.cost);
    out.emplace_back(static_cast<double>(g < evaluations.size() ? evaluations[g] : 0), best);
  }
  return out;
}
}  // namespace

namespace {
using Convergence =
    std::vector<std::pair<double, double>>;  // (evaluations, best gain) per generation

// convergence.png: per method, the median over its runs of the best cost gain at no accuracy
// loss against evaluations, with the interquartile band. False (no figure) when no run has a
// generation.
bool convergenceFigure(const fs::path& out,
                       const std::map<std::string, std::vector<Convergence>>& byMethod,
                       const std::string& X) {
  std::string data, plot;
  int block = 0;
  double last = 0;
  bool any = false;
  for (const auto& [method, runs] : byMethod) {
    for (const auto& run : runs) {
      for (const auto& point : run) {
        any = true;
        last = std::max(last, point.first);
      }
    }
  }
  if (!any) return false;
  for (const auto& [method, runs] : byMethod) {
    std::set<double> grid;
    for (const auto& run : runs)
      for (const auto& point : run) grid.insert(point.first);
    data += "# " + method + ": evaluations, median, first and third quartile\n";
    for (double e : grid) {
      std::vector<double> at;
      for (const auto& run : runs) {
        double v = 0;  // before its first generation: the base
        for (const auto& [re, best] : run)
          if (re <= e) v = best;
        at.push_back(v);
      }
      data += num(e, "%.0f") + " " + num(median(at), "%.4f") + " " +
              num(quantile(at, 0.25), "%.4f") + " " + num(quantile(at, 0.75), "%.4f") + "\n";
    }
    data += "\n\n";
    const std::string k = std::to_string(block), lc = " lc " + std::to_string(block + 1);
    plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + "'convergence.dat' index " + k +
            " using 1:3:4 with filledcurves" + lc + " notitle, \\\n     'convergence.dat' index " +
            k + " using 1:2 with lines lw 2" + lc + " title '" + method + " (median of " +
            std::to_string(runs.size()) + ")'";
    ++block;
  }
  writeTextFile(out / "convergence.dat", data);
  writeTextFile(out / "convergence.gp",
                std::string(kPng) +
                    "set output 'convergence.png'\nset style fill transparent solid 0.2 noborder\n"
                    "set title 'Best " +
                    X +
                    " gain at no accuracy loss (training cases): median and interquartile band'\n"
                    "set xlabel 'evaluations'\nset xrange [0:" +
                    num(std::max(1.0, last), "%.0f") + "]\nset ylabel 'best " + X +
                    " gain (%)'\nset grid\nset key outside right\n" + plot + "\n");
  runGnuplot(out.string(), "convergence.gp");
  return true;
}

// fronts.png: every run's training front, and the hypervolume's reference point.
void frontsFigure(const fs::path& out, const std::string& frontsData, std::string plot,
                  std::vector<Objectives> shown, const CompareOptions& options) {
  const std::string& X = options.costName;
  const std::string& A = options.accuracyName;
  writeTextFile(out / "fronts.dat", frontsData);
  int hidden = 0;
  shown.push_back(options.referencePoint);
  const std::string ranges = axisRanges(shown, hidden);
  plot +=
      ", \\\n     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'hypervolume reference point'\n" +
      num(options.referencePoint.cost, "%.4f") + " " +
      num(options.referencePoint.accuracy, "%.4f") + "\ne";
  writeTextFile(out / "fronts.gp",
                std::string(kPng) + "set output 'fronts.png'\nset datafile missing '?'\n" + ranges +
                    "set title 'Pareto fronts of the runs (training cases)" + hiddenNote(hidden) +
                    "'\n"
                    "set xlabel 'mean " +
                    X + " gain (%)'\nset ylabel 'mean " + A +
                    " gain (%)'\nset grid\nset key outside right\n" + plot + "\n");
  runGnuplot(out.string(), "fronts.gp");
}
}  // namespace

namespace {

// One comparison being written: the runs' table row by row, then the methods' and the figures.
class ComparisonWriter {
 public:
  ComparisonWriter(const std::vector<ComparedRun>& runs, const CompareOptions& options)
      : runs_(runs), o_(options), X_(options.costName), A_(options.accuracyName) {
    for (const auto& cr : runs) {
      if (cr.timed) {
        anyTimed_ = true;
        timedMeasure_ = cr.timed->measure;
      }
    }
    // The variants each run shares with the compared runs started before it (startOf):
    // in one database those were cache hits, evaluations the sharing saved.
    for (const auto& cr : runs) {
      for (const auto& g : cr.run.generations)
        for (const auto& i : g)
          if (!i.hash.empty()) variantsOf_[startOf(cr.run)].insert(i.hash);
    }
  }

  std::string write() {
    const fs::path out = o_.out;
    fs::create_directories(out);
    header();
    for (const auto& cr : runs_) runRow(cr);
    md_ +=
        "\nShared: the run's distinct variants that a run started before it had evaluated (in "
        "one database, cache hits: " +
        std::to_string(sharedInAll_) +
        " evaluations saved in all). Cells: distinct behaviour descriptors of its valid "
        "individuals.\n";
    methodsTable();
    const bool heldOut = !o_.heldOutCases.empty();
    std::vector<std::pair<std::string, const ByMethod*>> measures = {
        {heldOut ? "hypervolume, held out" : "hypervolume",
         heldOut ? &heldOutHvByMethod_ : &hvByMethod_},
        {heldOut ? "pick's " + X_ + " kept, held out" : "best " + X_ + " at no " + A_ + " loss",
         &bestByMethod_},
        {"cells", &cellsByMethod_}};
    if (anyTimed_) measures.push_back({"timed " + X_, &timedByMethod_});
    md_ += mannWhitneyTable(measures);
    frontsFigure(out, frontsData_, plot_, shown_, o_);
    const bool converged = convergenceFigure(out, convergenceByMethod_, X_);
    md_ += "\n![fronts](fronts.png)\n";
    if (converged) md_ += "\n![convergence](convergence.png)\n";
    writeTextFile(out / "compare.md", md_);
    writeTextFile(out / "runs.csv", csv_);
    return md_;
  }

 private:
  // A CSV field: as it is, or quoted when it holds a comma, a quote or a line break.
  static std::string csvQuoted(const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }

  void header() {
    // runs.csv: the runs' table for scripts, a row per run; gains in %, empty where not measured.
    csv_ =
        "run,method,seed,generations,evaluations,cache_hits,shared,cells,front,hypervolume,"
        "best_cost_train,best_accuracy_train,best_cost_no_accuracy_loss_train,pick_variant,"
        "hypervolume_held_out,pick_cost_held_out,pick_accuracy_held_out,kept_cost_held_out,"
        "best_cost_no_accuracy_loss_held_out,timed_median,timed_lo,timed_hi,timed_pairs,"
        "timed_verdict\n";
    md_ = "# Comparison of " + std::to_string(runs_.size()) +
          " runs\n\nHypervolume of each training front on (mean " + X_ + " gain, mean " + A_ +
          " gain) above the reference point (" + num(o_.referencePoint.cost) + " %, " +
          num(o_.referencePoint.accuracy) + " %).";
    if (!o_.heldOutCases.empty()) {
      md_ += " Held out: the front's members re-measured on";
      for (const auto& c : o_.heldOutCases) md_ += " " + c;
      md_ +=
          " (counted, as in the search): the hypervolume of those that ran ok on every one and "
          "lie above the reference point in training (a member the training figures call "
          "worthless adds nothing, however it does held out), and the run's pick there. The pick is the member a user takes from the training figures "
          "alone, the best training " +
          X_ + " gain at no training " + A_ + " loss (" + A_ +
          " gain at least 0); the held-out cases judge it and choose nothing (\"failed\": it "
          "failed on one of them). Kept: its held-out " +
          X_ + " gain where it neither loses " + A_ +
          " nor costs more there, else 0 (the unmodified program is kept).";
      if (anyTimed_) {
        md_ +=
            " Timed: the pick A/B-timed on the held-out cases (interleaved pairs against the "
            "unmodified program), the median gain of the mean " +
            timedMeasure_ +
            " time with its 95 % interval and confirm's verdict (faster: the interval lies above " +
            signedPct(o_.minGain) + "): how much of the counted gain is real time.";
      }
    }
    md_ +=
        "\n\n| run | method | seed | generations | evaluations | cache hits | shared | cells | "
        "front | hypervolume | best " +
        X_ + " (train) | best " + A_ + " (train) | best " + X_ + " at no " + A_ +
        " loss (train) | hypervolume (held out) | pick's " + X_ + " (held out) | pick's " + A_ +
        " (held out) | timed " + X_ +
        " (held out) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
        "| --- | --- | --- | --- | --- |\n";
  }

  // confirm's verdict on a timing's interval at the smallest gain claimed.
  Verdict verdictOf(const FrontTiming& t) const {
    return timeVerdict(Interval{t.timeLo, t.timeHi}, o_.minGain);
  }
  // "median [lo, hi] (N pairs, verdict)" of a timing, "-" when there is none, "failed" when it
  // failed.
  std::string timing(const std::optional<FrontTiming>& t) const {
    if (!t) return "-";
    if (!t->failure.empty()) return "failed";
    return signedPct(t->timeMedian) + " [" + signedPct(t->timeLo) + ", " + signedPct(t->timeHi) +
           "] (" + std::to_string(t->pairs) + " pairs, " + toString(verdictOf(*t)) + ")";
  }

  // Runs in the order they started (their start time, then their id): runs compared from
  // histories may come from other databases, whose ids collide with this one's.
  static std::pair<double, int> startOf(const RunData& r) {
    return {r.record.startedAt, r.record.id};
  }
  long sharedWithEarlier(const std::pair<double, int>& start) {
    long shared = 0;
    for (const auto& h : variantsOf_[start]) {
      shared += std::any_of(variantsOf_.begin(), variantsOf_.find(start),
                            [&](const auto& earlier) { return earlier.second.count(h) > 0; });
    }
    return shared;
  }

  // A run's held-out figures: the hypervolume there of the members the training hypervolume
  // counts (above the reference point on the training cases: a member the training figures call
  // worthless adds nothing however it does held out), the best member chosen there, the run's
  // training pick `pick` there (null without a pick or where it failed; the table says "n/a" or
  // "failed") and what is kept of it. NaN and "-" where the run was not measured held out.
  struct HeldOutFigures {
    double hv = NAN, best = NAN, kept = NAN;
    const HeldOutMember* pick = nullptr;
    std::string cost = "-", accuracy = "-";
  };
  HeldOutFigures heldOutFigures(const ComparedRun& cr, const Individual* pick) const {
    HeldOutFigures f;
    if (!cr.heldOutMeasured) return f;
    std::vector<Objectives> points;
    for (const auto& m : cr.heldOut) {
      if (m.member.objectives.cost > o_.referencePoint.cost &&
          m.member.objectives.accuracy > o_.referencePoint.accuracy)
        points.push_back(m.gains);
    }
    f.hv = hypervolume(points, o_.referencePoint);  // (dominated points add nothing)
    if (const HeldOutMember* best = bestAtNoAccuracyLoss(cr.heldOut)) f.best = best->gains.cost;
    f.pick = heldOutOf(cr, pick);
    f.kept = keptGain(f.pick);
    f.cost = f.accuracy = !pick ? "n/a" : "failed";
    if (f.pick) {
      f.cost = signedPct(f.pick->gains.cost);
      f.accuracy = signedPct(f.pick->gains.accuracy);
    }
    return f;
  }

  // The run's training front in fronts.dat and the figure's plot command.
  void frontOf(const std::string& label, const RunData& r) {
    frontsData_ += "# run " + label + "\n";
    for (const auto& m : r.front) {
      frontsData_ +=
          num(m.objectives.cost, "%.4f") + " " + num(m.objectives.accuracy, "%.4f") + "\n";
      shown_.push_back(m.objectives);
    }
    if (r.front.empty()) frontsData_ += "? ?\n";
    frontsData_ += "\n\n";
    plot_ += std::string(plot_.empty() ? "plot " : ", \\\n     ") + "'fronts.dat' index " +
             std::to_string(block_++) + " using 1:2 with linespoints pt 7 lw 2 title '" +
             r.record.method + " seed " + std::to_string(r.record.seed) + " (" + label + ")'";
  }

  void runRow(const ComparedRun& cr) {
    const RunData& r = cr.run;
    std::vector<Objectives> objs;
    double bestCost = NAN, bestAccuracy = NAN;
    for (const auto& m : r.front) {
      objs.push_back(m.objectives);
      bestCost = std::isnan(bestCost) ? m.objectives.cost : std::max(bestCost, m.objectives.cost);
      bestAccuracy = std::isnan(bestAccuracy) ? m.objectives.accuracy
                                              : std::max(bestAccuracy, m.objectives.accuracy);
    }
    const double hv = hypervolume(objs, o_.referencePoint);
    const Individual* pick = trainingPick(r);
    const double bestNoLoss = pick ? pick->objectives.cost : NAN;
    const HeldOutFigures h = heldOutFigures(cr, pick);
    const std::string& method = r.record.method;
    if (cr.heldOutMeasured) {
      ++pickedRuns_[method];
      keptRuns_[method] += keepsAccuracy(h.pick);
    }
    double timed = NAN;
    if (cr.timed && cr.timed->failure.empty()) {
      timed = cr.timed->timeMedian;
      ++timedRuns_[method];
      fasterRuns_[method] += verdictOf(*cr.timed) == Verdict::Faster;
    }
    hvByMethod_[method].push_back(hv);
    heldOutHvByMethod_[method].push_back(h.hv);
    timedByMethod_[method].push_back(timed);
    bestByMethod_[method].push_back(o_.heldOutCases.empty() ? bestNoLoss : h.kept);
    const long shared = sharedWithEarlier(startOf(r));
    sharedInAll_ += shared;
    const double cells = cellsReached(r);
    cellsByMethod_[method].push_back(cells);
    convergenceByMethod_[method].push_back(convergenceOf(r));
    const std::string label = cr.label.empty() ? std::to_string(r.record.id) : cr.label;
    const auto field = [](double v) { return std::isfinite(v) ? num(v, "%.4f") : std::string(); };
    const bool timedOk = cr.timed && cr.timed->failure.empty();
    csv_ += csvQuoted(label) + "," + csvQuoted(method) + "," + std::to_string(r.record.seed) + "," +
            std::to_string(r.generations.size()) + "," + std::to_string(r.evaluations) + "," +
            std::to_string(r.cacheHits) + "," + std::to_string(shared) + "," + num(cells, "%.0f") +
            "," + std::to_string(r.front.size()) + "," + field(hv) + "," + field(bestCost) + "," +
            field(bestAccuracy) + "," + field(bestNoLoss) + "," + (pick ? pick->hash : "") + "," +
            field(h.hv) + "," +
            (h.pick ? field(h.pick->gains.cost) + "," + field(h.pick->gains.accuracy)
                    : std::string(",")) +
            "," + field(h.kept) + "," + field(h.best) + "," +
            (timedOk ? field(cr.timed->timeMedian) + "," + field(cr.timed->timeLo) + "," +
                           field(cr.timed->timeHi) + "," + std::to_string(cr.timed->pairs) + "," +
                           toString(verdictOf(*cr.timed))
                     : std::string(cr.timed ? ",,,,failed" : ",,,,")) +
            "\n";
    md_ += "| " + label + " | " + method + " | " + std::to_string(r.record.seed) + " | " +
           std::to_string(r.generations.size()) + " | " + std::to_string(r.evaluations) + " | " +
           std::to_string(r.cacheHits) + " | " + std::to_string(shared) + " | " +
           num(cells, "%.0f") + " | " + std::to_string(r.front.size()) + " | " + num(hv, "%.3f") +
           " | " + signedPct(bestCost) + " | " + signedPct(bestAccuracy) + " | " +
           signedPct(bestNoLoss) + " | " +
           (cr.heldOutMeasured ? num(h.hv, "%.3f") : std::string("-")) + " | " + h.cost + " | " +
           h.accuracy + " | " + timing(cr.timed) + " |\n";
    frontOf(label, r);
  }

  void methodsTable() {
    md_ +=
        "\n## Methods\n\nMedian [first quartile, third quartile] over each method's runs; picks "
        "keeping " +
        A_ + ": of the runs measured on the held-out cases, those whose pick lost no " + A_ +
        " there; timed faster: of the runs whose pick was timed, those confirmed faster (the "
        "interval above " +
        signedPct(o_.minGain) + ").\n\n| method | runs | hypervolume | hypervolume (held out) | " +
        (o_.heldOutCases.empty() ? "best " + X_ + " at no " + A_ + " loss (train)"
                                 : "pick's " + X_ + " kept (held out)") +
        " | picks keeping " + A_ + " (held out) | timed " + X_ +
        " (held out) | timed faster | behaviour cells reached |\n| --- | --- | --- | --- | --- | "
        "--- | --- | --- | --- |\n";
    const auto kOfN = [](int k, int n) {
      return n ? std::to_string(k) + " of " + std::to_string(n) : std::string("-");
    };
    for (const auto& [m, hv] : hvByMethod_) {
      md_ += "| " + m + " | " + std::to_string(hv.size()) + " | " + medianIqr(hv, "%.3f", false) +
             " | " + medianIqr(heldOutHvByMethod_[m], "%.3f", false) + " | " +
             medianIqr(bestByMethod_[m], "", true) + " | " + kOfN(keptRuns_[m], pickedRuns_[m]) +
             " | " + medianIqr(timedByMethod_[m], "", true) + " | " +
             kOfN(fasterRuns_[m], timedRuns_[m]) + " | " +
             medianIqr(cellsByMethod_[m], "%.1f", false) + " |\n";
    }
  }

  const std::vector<ComparedRun>& runs_;
  const CompareOptions& o_;
  const std::string &X_, &A_;
  std::string md_, csv_, frontsData_, plot_;
  std::vector<Objectives> shown_;
  int block_ = 0;
  long sharedInAll_ = 0;
  std::map<std::pair<double, int>, std::set<std::string>> variantsOf_;
  ByMethod hvByMethod_, heldOutHvByMethod_, bestByMethod_, cellsByMethod_, timedByMethod_;
  std::map<std::string, int> timedRuns_, fasterRuns_;  // per method: runs timed, those faster
  std::map<std::string, int> pickedRuns_, keptRuns_;   // per method: runs held out, picks kept
  bool anyTimed_ = false;
  std::string timedMeasure_;
  std::map<std::string, std::vector<Convergence>> convergenceByMethod_;
};

}  // namespace

std::string writeComparison(const std::vector<ComparedRun>& runs, const CompareOptions& options) {
  return ComparisonWriter(runs, options).write();
}

}  // namespace kfgi
