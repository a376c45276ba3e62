#include "kfgi/run_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "kfgi/error.h"
#include "kfgi/patch.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

namespace {

// A timing's cells: pairs, then the time measure's and the accuracy's median and interval.
std::string timingCells(const FrontTiming* t) {
  if (!t) return ",0,,,,,,";
  if (!t->failure.empty()) {
    char b[32];
    std::snprintf(b, sizeof b, ",%d,,,,,,", t->pairs);
    return b;
  }
  char b[160];
  std::snprintf(b, sizeof b, ",%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f", t->pairs, t->timeMedian,
                t->timeLo, t->timeHi, t->accuracyMedian, t->accuracyLo, t->accuracyHi);
  return b;
}
const char* const kTimedColumns =
    ",timed.pairs,timed.time.median,timed.time.lo,timed.time.hi,timed.accuracy.median,timed.accuracy.lo,timed.accuracy.hi";

}  // namespace

namespace {
std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return in ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}
}  // namespace

RunFolder readRunFolder(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "run.json");
  if (!in) throw Error(dir + ": not a kf-search run folder (no run.json)");
  try {
    json r;
    in >> r;
    return {r.at("run_id").get<int>(),
            r.at("db").get<std::string>(),
            r.at("target_config").get<std::string>(),
            {}};
  } catch (const json::exception& e) {
    throw Error(dir + "/run.json: " + e.what());
  }
}

void writeRunFolder(const std::string& dir, const RunFolder& run) {
  replaceTextFile(
      fs::path(dir) / "run.json",
      json{{"run_id", run.runId}, {"db", run.db}, {"target_config", run.targetConfig}}.dump(2) +
          "\n");
}

void writeRunSettings(const std::string& dir, const SearchSettings& settings,
                      const std::string& targetConfig) {
  writeTextFile(fs::path(dir) / "settings.json",
                json::parse(settingsToJson(settings)).dump(2) + "\n");
  replaceTextFile(fs::path(dir) / "target.yaml", fileBytes(targetConfig));
}

ResumedConfig resumedTargetConfig(const std::string& dir, const RunFolder& run, bool acceptChange) {
  const fs::path copy = fs::path(dir) / "target.yaml";
  const std::string kept = fileBytes(copy);
  std::error_code ec;
  const bool originalThere = fs::is_regular_file(run.targetConfig, ec);
  if (kept.empty()) {  // the run's creation was cut short before its copy was written
    if (!originalThere)
      throw Error(dir + ": the run keeps no target.yaml and its target config " + run.targetConfig +
                  " is gone: nothing to resume with");
    return {run.targetConfig, "", "target.yaml was missing: copied from " + run.targetConfig,
            run.targetConfig};
  }
  if (!originalThere)
    return {copy.string(), run.targetConfig,
            run.targetConfig + " is gone: resuming with the run's copy " + copy.string() +
                " (its paths taken from where the original stood; a folder carried from another "
                "checkout: --target the config of this one)",
            ""};
  if (fileBytes(run.targetConfig) == kept) return {run.targetConfig, "", "", ""};
  if (!acceptChange) {
    throw Error(run.targetConfig +
                ": the target config changed since the run started (its copy: " + copy.string() +
                "); a resumed run goes on as it began: restore it (cp " + copy.string() + " " +
                run.targetConfig + "), or give --accept-config-change to go on with the new one");
  }
  return {run.targetConfig, "",
          "the target config " + run.targetConfig +
              " changed since the run started; going on with it (--accept-config-change)",
          run.targetConfig};
}

bool retargetRunFolder(const std::string& dir, RunFolder& run, const std::string& target,
                       bool acceptChange) {
  std::error_code ec;
  if (!fs::is_regular_file(target, ec)) throw Error(target + ": --target: no such target config");
  const std::string path = fs::absolute(target).lexically_normal().string();
  if (path == run.targetConfig) return false;
  const fs::path copy = fs::path(dir) / "target.yaml";
  const std::string kept = fileBytes(copy);
  if (!kept.empty() && kept != fileBytes(path) && !acceptChange)
    throw Error(target + ": --target: not the config the run started with (its copy: " +
                copy.string() + "); give --accept-config-change to go on with it");
  run.targetConfig = path;
  return true;
}

void commitResume(const std::string& dir, const RunFolder& before, const RunFolder& after,
                  const ResumedConfig& config) {
  if (!config.adopt.empty()) {
    const std::string bytes = fileBytes(config.adopt);
    if (bytes.empty()) throw Error(config.adopt + ": the target config is empty or unreadable");
    replaceTextFile(fs::path(dir) / "target.yaml", bytes);
  }
  if (after.runId != before.runId || after.db != before.db ||
      after.targetConfig != before.targetConfig)
    writeRunFolder(dir, after);
  std::vector<std::string> notes = after.notes;
  if (!config.note.empty()) notes.push_back(config.note);
  std::ofstream log(fs::path(dir) / "log.txt", std::ios::app);
  for (const auto& n : notes) {
    std::fprintf(stderr, "kf-search: %s\n", n.c_str());
    log << "resume: " << n << "\n";
  }
}

void repairRunSettings(const std::string& dir, const SearchSettings& settings) {
  const fs::path p = fs::path(dir) / "settings.json";
  if (!fileBytes(p).empty()) return;
  writeTextFile(p, json::parse(settingsToJson(settings)).dump(2) + "\n");
}

void lockRunFolder(const std::string& dir) {
  const fs::path p = fs::path(dir) / "lock";
  const int fd = open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(p.string() + ": cannot open the run's lock file");
  struct flock lk = {};
  lk.l_type = F_WRLCK;
  lk.l_whence = SEEK_SET;
  if (fcntl(fd, F_SETLK, &lk) != 0) {
    struct flock holder = lk;
    const bool known = fcntl(fd, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
    throw Error(dir + ": the run is in use by another kf-search (pid " +
                (known ? std::to_string(holder.l_pid) : std::string("unknown")) +
                "); wait for it to end or kill it, then --resume");
  }
  // fd stays open on purpose: the lock lives as long as this process.
}

namespace {
// MAP-Elites' map: elites.csv, one filled cell a line (its descriptor's bins joined by '-'), and
// elites.txt, the filled cells and the QD score (the sum of the elites' cost gains).
void writeElites(const fs::path& dir, const Search& search) {
  const TargetConfig& cfg = search.config();
  const auto elites = elitesOf(search.allValid());
  std::string csv = "cell,variant," + cfg.costObjective.column() + "," +
                    cfg.accuracyObjective.column() + ",edits\n";
  double qd = 0;
  for (const auto& e : elites) {
    std::string cell;
    for (int bin : e.descriptor) {
      if (!cell.empty()) cell += '-';
      cell += std::to_string(bin);
    }
    char b[96];
    std::snprintf(b, sizeof b, ",%.6f,%.6f,%zu\n", e.objectives.cost, e.objectives.accuracy,
                  e.patch.edits.size());
    csv += cell + "," + e.hash + b;
    qd += e.objectives.cost;
  }
  writeTextFile(dir / "elites.csv", csv);
  char line[160];
  std::snprintf(line, sizeof line,
                "filled cells %zu\nQD score %.6f (sum of the elites' %s gains)\n", elites.size(),
                qd, cfg.costObjective.name.c_str());
  writeTextFile(dir / "elites.txt", line);
}
}  // namespace

// The run folder's view of the Pareto front: pareto.csv and each member's patch and diff. A run
// that races (race_pairs) adds each member's A/B timing on the training cases to pareto.csv,
// and lists every timing, raced out or not, in front-timings.csv.
void writeFront(const std::string& folder, const Search& search, const Index& index) {
  const fs::path dir = folder;
  const auto front = search.paretoMembers();
  const bool raced = search.settings().racePairs > 0;
  fs::create_directories(dir / "pareto");
  for (const auto& e : fs::directory_iterator(dir / "pareto")) fs::remove(e.path());
  const TargetConfig& cfg = search.config();
  std::string csv =
      "member,variant," + cfg.costObjective.column() + "," + cfg.accuracyObjective.column();
  std::vector<std::string> pipes;
  if (!front.empty() && !front[0].gains.empty()) {
    for (const auto& [name, g] : front[0].gains[0].pipelines) pipes.push_back(name);
  }
  if (!front.empty()) {
    for (const auto& g : front[0].gains) {
      csv.append(",").append(g.caseName).append(".accuracy");
      for (const auto& p : pipes) csv.append(",").append(g.caseName).append(".").append(p);
    }
  }
  csv += std::string(",edits") + (raced ? kTimedColumns : "") + "\n";
  const auto& timings = search.frontTimings();
  int n = 0;
  for (const auto& m : front) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%03d", n);
    const std::string name = buf;
    writeTextFile(dir / "pareto" / (name + ".patch"), printPatch(m.patch, &index));
    writeTextFile(dir / "pareto" / (name + ".diff"),
                  unifiedDiff(index, applyPatch(m.patch, index)));
    csv.append(name).append(",").append(m.hash).append(",").append(
        std::to_string(m.objectives.cost));
    csv.append(",").append(std::to_string(m.objectives.accuracy));
    for (const auto& g : m.gains) {
      csv.append(",").append(std::to_string(g.accuracy));
      for (const auto& p : pipes)
        csv.append(",").append(std::to_string(g.pipelines.count(p) ? g.pipelines.at(p) : 0.0));
    }
    csv.append(",").append(std::to_string(m.patch.edits.size()));
    if (raced) {
      const auto t = timings.find(m.hash);
      csv += timingCells(t == timings.end() ? nullptr : &t->second);
    }
    csv += "\n";
    ++n;
  }
  writeTextFile(dir / "pareto.csv", csv);
  if (search.settings().method == "map-elites") writeElites(dir, search);
  if (!raced) return;
  // Ordered as timed; the cost gains come from the individuals the run has evaluated.
  std::map<std::string, const Individual*> byHash;
  for (const auto& i : search.allValid()) byHash.emplace(i.hash, &i);
  std::vector<const FrontTiming*> order;
  for (const auto& [hash, t] : timings) order.push_back(&t);
  std::sort(order.begin(), order.end(), [](const FrontTiming* a, const FrontTiming* b) {
    return a->generation != b->generation ? a->generation < b->generation : a->hash < b->hash;
  });
  std::string all = "variant,generation," + cfg.costObjective.column() + "," +
                    cfg.accuracyObjective.column() + ",measure" + kTimedColumns +
                    ",raced_out,failure\n";
  for (const FrontTiming* t : order) {
    const auto i = byHash.find(t->hash);
    char b[128];
    std::snprintf(b, sizeof b, ",%d,%.6f,%.6f,", t->generation,
                  i == byHash.end() ? 0.0 : i->second->objectives.cost,
                  i == byHash.end() ? 0.0 : i->second->objectives.accuracy);
    std::string failure = t->failure;
    std::replace(failure.begin(), failure.end(), ',', ';');
    std::replace(failure.begin(), failure.end(), '\n', ' ');
    all +=
        t->hash + b + t->measure + timingCells(t) + (t->racedOut ? ",1," : ",0,") + failure + "\n";
  }
  writeTextFile(dir / "front-timings.csv", all);
}

}  // namespace kfgi
