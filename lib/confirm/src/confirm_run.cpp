// The confirmation of a run folder's front: confirmed.csv, confirmed.txt and pareto.csv's
// confirmation columns (kf-search --confirm RUN, and --pairs at the end of a run).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kfgi/config.h"
#include "kfgi/confirm.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/run_folder.h"
#include "kfgi/stats.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

namespace {

// pareto.csv with the confirmation beside the cost gains: the time measure's and the accuracy's
// held-out median and 95 % interval, and whether the member is confirmed (yes; no; raced, dropped
// after the first pairs; failed on a case; untimed, no positive cost gain). A second
// confirmation replaces them.
const char* const kConfirmedColumns =
    ",confirmed.measure,confirmed.time.median,confirmed.time.lo,confirmed.time.hi,confirmed.accuracy.median,"
    "confirmed.accuracy.lo,confirmed.accuracy.hi,confirmed";
void annotateFront(const fs::path& csvPath, const std::vector<ConfirmedMember>& confirmed,
                   bool heldOut) {
  std::ifstream in(csvPath);
  std::string header, out;
  std::getline(in, header);
  const std::size_t old = header.find(",confirmed.measure,");
  const std::string added = kConfirmedColumns;
  const auto columns = static_cast<std::size_t>(std::count(added.begin(), added.end(), ','));
  if (old != std::string::npos) header.erase(old);
  out = header + kConfirmedColumns + "\n";
  for (std::string line; std::getline(in, line);) {
    if (old != std::string::npos) {
      for (std::size_t k = 0, p; k < columns && (p = line.rfind(',')) != std::string::npos; ++k)
        line.erase(p);
    }
    const std::string name = line.substr(0, line.find(','));
    const auto c = std::find_if(confirmed.begin(), confirmed.end(),
                                [&](const ConfirmedMember& m) { return m.name == name; });
    if (c == confirmed.end()) {
      out += line + ",,,,,,,,untimed\n";
      continue;
    }
    if (!c->failure.empty()) {
      out += line + "," + c->timeMeasure + ",,,,,,,failed\n";
      continue;
    }
    const Confirmation& h = heldOut ? c->heldOut : c->train;
    char cells[256];
    const GainEstimate& t = h.find("mean", c->timeMeasure);
    const GainEstimate& a = h.find("mean", "accuracy");
    std::snprintf(cells, sizeof cells, ",%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%s",
                  c->timeMeasure.c_str(), t.median, t.interval.lo, t.interval.hi, a.median,
                  a.interval.lo, a.interval.hi,
                  c->confirmed ? "yes"
                  : c->raced   ? "raced"
                               : "no");
    out += line + cells + "\n";
  }
  replaceTextFile(csvPath, out);
}

}  // namespace

namespace {
// The run folder's front: pareto.csv's members with their patches (checked against the index).
std::vector<FrontMember> readFront(const fs::path& runDir, const Index& index,
                                   const MutationDb& db) {
  std::ifstream csv(runDir / "pareto.csv");
  if (!csv)
    throw Error((runDir / "pareto.csv").string() +
                ": no front to confirm (has the run finished a generation?)");
  std::vector<FrontMember> front;
  std::string line;
  std::getline(csv, line);  // header: member,variant,<cost>_gain,<accuracy>_gain,...
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = csvFields(line);
    if (f.size() < 4)
      throw Error((runDir / "pareto.csv").string() + ": malformed row '" + line + "'");
    FrontMember m;
    m.name = f[0];
    m.searched = {std::stod(f[2]), std::stod(f[3])};
    m.patch = loadCheckedPatch((runDir / "pareto" / (f[0] + ".patch")).string(), index, db);
    front.push_back(std::move(m));
  }
  return front;
}

// confirmed.txt: each member's training gains, pairs and held-out intervals, and the rank
// correlation of the search's cost gains with the timed ones.
std::string confirmedText(const fs::path& runDir, const TargetConfig& cfg,
                          const std::vector<ConfirmedMember>& confirmed,
                          const std::vector<std::string>& heldOut, int firstPairs, int pairs,
                          double minGain) {
  std::ostringstream out;
  const std::string measure = confirmed.empty() ? "total" : confirmed[0].timeMeasure;
  out << "A/B confirmation of the front of " << runDir.string()
      << ": members with a positive cost gain, " << firstPairs << " interleaved pairs each, up to "
      << pairs << " for those not raced out; held-out cases";
  for (const auto& c : heldOut) out << " " << c;
  char floor[32];
  std::snprintf(floor, sizeof floor, "%+.2f", minGain);
  out << "; median gain % [95 % bootstrap interval]; confirmed: the " << measure
      << " gain's interval above " << floor
      << " % (--min-gain) and the accuracy's not below 0; front p: the one-sided Wilcoxon p of "
         "the "
      << measure << " gain, Holm-adjusted over the members timed\n";
  // The time measure's column, the total's unless the measure is the total, the accuracy's: of
  // the held-out cases, or of the training ones when there are none.
  const std::string on = heldOut.empty() ? "train " : "held-out ";
  std::vector<std::string> measures = {measure};
  if (measure != "total") measures.emplace_back("total");
  measures.emplace_back("accuracy");
  char row[512];
  std::snprintf(row, sizeof row, "%-7s %9s %9s %6s  ", "member",
                ("search " + cfg.costObjective.name).c_str(),
                ("search " + cfg.accuracyObjective.name).c_str(), "pairs");
  out << row;
  for (const auto& m : measures) {
    std::snprintf(row, sizeof row, "%-32s ",
                  (on + (m == "accuracy" ? cfg.accuracyObjective.name : m)).c_str());
    out << row;
  }
  out << "front p   confirmed\n";
  std::vector<double> cost, time;
  int confirmedCount = 0, holding = 0;
  for (const auto& c : confirmed) {
    if (!c.failure.empty()) {
      std::snprintf(row, sizeof row, "%-7s %+8.2f%% %+8.2f%% %6s  failed: ", c.name.c_str(),
                    c.searched.cost, c.searched.accuracy, "-");
      out << row << c.failure << "\n";
      continue;
    }
    const Confirmation& h = heldOut.empty() ? c.train : c.heldOut;
    auto cell = [&](const std::string& m) {
      const GainEstimate& e = h.find("mean", m);
      char b[64];
      std::snprintf(b, sizeof b, "%+7.2f [%+7.2f, %+7.2f]", e.median, e.interval.lo, e.interval.hi);
      return std::string(b);
    };
    std::snprintf(row, sizeof row, "%-7s %+8.2f%% %+8.2f%% %6d  ", c.name.c_str(), c.searched.cost,
                  c.searched.accuracy, h.pairs);
    out << row;
    for (const auto& m : measures) {
      std::snprintf(row, sizeof row, "%-32s ", cell(m).c_str());
      out << row;
    }
    std::snprintf(row, sizeof row, "%-9.4g %s\n", c.frontP,
                  c.confirmed ? "yes"
                  : c.raced   ? "no (raced out)"
                              : "no");
    out << row;
    confirmedCount += c.confirmed ? 1 : 0;
    holding += c.confirmed && c.frontP < 0.05 ? 1 : 0;
    cost.push_back(c.searched.cost);
    time.push_back(h.find("mean", measure).median);
  }
  out << confirmedCount << " of " << cost.size() << " member(s) timed confirmed; " << holding
      << " of them with front p < 0.05 (their gain holds with the whole front tested at once)\n";
  const double rho = spearman(cost, time);
  out << "rank correlation (Spearman) of the search's " << cfg.costObjective.name
      << " gain and held-out " << measure << " gain over " << cost.size()
      << " member(s): " << (std::isnan(rho) ? std::string("n/a") : std::to_string(rho)) << "\n";
  return out.str();
}
}  // namespace

std::string confirmRunFolder(const std::string& folder, const std::string& dbOverride,
                             int firstPairs, int pairs, bool withTrain, double minGain) {
  checkMinGain(minGain);  // (before anything is measured or written)
  const fs::path runDir = folder;
  const RunFolder r = readRunFolder(runDir.string());
  lockRunFolder(runDir.string());
  const TargetConfig cfg = loadTargetConfig(r.targetConfig);
  MutationDb db = MutationDb::open(dbOverride.empty() ? r.db : dbOverride, false);
  const Index index = db.loadIndex();
  Evaluator evaluator(cfg, index, db);
  std::vector<std::string> train = casesWithRole(cfg, CaseRole::Train);
  {
    std::ifstream in(runDir / "settings.json");
    if (in) {
      const json s = json::parse(in);
      if (s.contains("train_cases") && !s["train_cases"].empty())
        train = s["train_cases"].get<std::vector<std::string>>();
    }
  }
  if (!withTrain) train.clear();
  // (A case the run trained on is not held out, whatever its role.)
  std::vector<std::string> heldOut;
  for (const auto& c : casesWithRole(cfg, CaseRole::Test)) {
    if (std::find(train.begin(), train.end(), c) == train.end()) heldOut.push_back(c);
  }
  if (train.empty() && heldOut.empty())
    throw Error(r.targetConfig + ": no case to confirm on (no role train or test)");
  const std::vector<FrontMember> front = readFront(runDir, index, db);
  const auto confirmed = confirmFront(
      evaluator, front, train, heldOut, firstPairs, pairs, minGain,
      [](const std::string& line) { std::fprintf(stderr, "confirm: %s\n", line.c_str()); });
  replaceTextFile(runDir / "confirmed.csv", confirmedCsv(confirmed, cfg));
  annotateFront(runDir / "pareto.csv", confirmed, !heldOut.empty());
  const std::string out =
      confirmedText(runDir, cfg, confirmed, heldOut, firstPairs, pairs, minGain);
  replaceTextFile(runDir / "confirmed.txt", out);
  return out;
}

}  // namespace kfgi
