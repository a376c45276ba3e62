#include "kfgi/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "figures.h"
#include "kfgi/error.h"
#include "kfgi/patch.h"
#include "kfgi/run_folder.h"
#include "kfgi/shell.h"
#include "kfgi/stats.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;

namespace kfgi {

namespace figures {

std::string num(double v, const char* f) {
  if (!std::isfinite(v)) return "?";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string signedPct(double v) { return std::isfinite(v) ? num(v, "%+.2f") + " %" : "n/a"; }

std::string axisRanges(const std::vector<Objectives>& points, int& hidden) {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  hidden = 0;
  for (const auto& o : points) {
    const double v[2] = {o.cost, o.accuracy};
    hidden += v[0] < -100 || v[1] < -100;
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], std::max(v[a], -100.0));
      hi[a] = std::max(hi[a], v[a]);
    }
  }
  std::string ranges;
  for (int a = 0; a < 2; ++a) {
    const double pad = std::max(1.0, 0.05 * (hi[a] - lo[a]));
    ranges += std::string(a ? "set yrange [" : "set xrange [") + num(lo[a] - pad, "%.3f") + ":" +
              num(hi[a] + pad, "%.3f") + "]\n";
  }
  return ranges;
}

std::string hiddenNote(int hidden) {
  return hidden ? " (" + std::to_string(hidden) + " beyond -100 % not shown)" : std::string();
}

const char* const kPng = "set terminal pngcairo size 960,600 font 'sans,11'\n";

}  // namespace figures

using figures::axisRanges;
using figures::hiddenNote;
using figures::kPng;
using figures::num;
using figures::signedPct;

namespace {

std::string memberName(int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%03d", k);
  return buf;
}

// Mean gains over the held-out cases (test and full) that ran ok; NaN when none did.
Objectives meanHeldOut(const MemberResult& r, const TargetConfig& cfg) {
  std::vector<CaseGains> g;
  for (const auto& x : r.gains) {
    const TestCase* c = findCase(cfg, x.caseName);
    if (c && c->role != CaseRole::Train) g.push_back(x);
  }
  if (g.empty()) return {std::nan(""), std::nan("")};
  return meanGains(g);
}

}  // namespace

void runGnuplot(const std::string& dir, const std::string& script) {
  const std::string err = script + ".err";
  const std::string cmd =
      "cd " + shellQuote(dir) + " && gnuplot " + shellQuote(script) + " 2> " + shellQuote(err);
  const int rc = std::system(cmd.c_str());
  std::ifstream in(fs::path(dir) / err);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(fs::path(dir) / err);
  if (rc != 0) {
    throw Error("gnuplot failed on " + (fs::path(dir) / script).string() +
                (text.str().empty()
                     ? std::string(" (is gnuplot installed? scripts/install-deps.sh)")
                     : ": " + text.str()));
  }
}

namespace {
// What loadRunData and loadRunHistory read alike: the generations' individuals, the front,
// the counts and the run's wall time.
void addGenerations(RunData& r, const std::vector<MutationDb::GenerationRecord>& gens) {
  std::vector<Individual> valid;
  for (const auto& g : gens) {
    r.generations.push_back(individualsFromJson(g.evaluatedJson));
    r.evaluationsAfter.push_back(g.evaluations);
    for (const auto& i : r.generations.back()) {
      if (i.valid) valid.push_back(i);
    }
  }
  r.front = paretoOf(valid);
  r.evaluations = gens.back().evaluations;
  r.cacheHits = gens.back().cacheHits;
  r.wallSeconds = std::max(0.0, gens.back().completedAt - r.record.startedAt);
}
constexpr const char* kHistorySchema = "kfgi-run-history 1";

// The machine's load during the training runs of each variant (by hash, in the order evaluated;
// a variant met again is counted once).
std::vector<double> loadsOf(const MutationDb& db, const SearchSettings& settings,
                            const std::vector<std::string>& hashes) {
  std::vector<double> loads;
  std::set<std::string> seen;
  for (const auto& h : hashes) {
    if (h.empty() || !seen.insert(h).second) continue;
    for (const auto& c : settings.trainCases) {
      if (const auto rec = db.newestCaseResult(h, c)) loads.push_back(rec->load);
    }
  }
  return loads;
}
}  // namespace

RunData loadRunData(const MutationDb& db, int runId) {
  RunData r;
  r.record = db.loadRun(runId);
  r.settings = settingsFromJson(r.record.settingsJson);
  const auto gens = db.generations(runId);
  if (gens.empty())
    throw Error(db.path() + ": run " + std::to_string(runId) + " has no completed generation yet");
  addGenerations(r, gens);
  std::vector<std::string> hashes;
  for (const auto& g : r.generations) {
    for (const auto& i : g) hashes.push_back(i.hash);
  }
  r.loads = loadsOf(db, r.settings, hashes);
  return r;
}

void writeRunHistory(const MutationDb& db, int runId, const std::string& file) {
  const MutationDb::RunRecord record = db.loadRun(runId);
  const SearchSettings settings = settingsFromJson(record.settingsJson);
  const auto gens = db.generations(runId);
  if (gens.empty())
    throw Error(db.path() + ": run " + std::to_string(runId) + " has no completed generation yet");
  // Each generation's record parsed once: copied into the history as it is, and read for the
  // variants whose loads the history keeps (no front is computed: a reader computes it).
  nlohmann::json generations = nlohmann::json::array();
  std::vector<std::string> hashes;
  // What --resume reads of the last generation (importRunHistory): kept for it alone, since
  // the archive grows with every generation.
  const auto& last = gens.back();
  const nlohmann::json resume = {{"generation", last.generation},
                                 {"archive", nlohmann::json::parse(last.archiveJson)},
                                 {"next", nlohmann::json::parse(last.nextJson)},
                                 {"rng", last.rngState}};
  for (const auto& g : gens) {
    nlohmann::json evaluated = nlohmann::json::parse(g.evaluatedJson);
    for (const auto& i : evaluated) hashes.push_back(i.at("hash").get<std::string>());
    generations.push_back({{"generation", g.generation},
                           {"evaluations", g.evaluations},
                           {"cache_hits", g.cacheHits},
                           {"completed_at", g.completedAt},
                           {"search_seconds", g.searchSeconds},
                           {"evaluated", std::move(evaluated)}});
  }
  // (its id in its database: the order of the runs, which a comparison's "shared" follows)
  const nlohmann::json j = {{"schema", kHistorySchema},
                            {"run", record.id},
                            {"method", record.method},
                            {"seed", record.seed},
                            {"started_at", record.startedAt},
                            {"settings", nlohmann::json::parse(record.settingsJson)},
                            {"loads", loadsOf(db, settings, hashes)},
                            {"generations", std::move(generations)},
                            {"resume", resume}};
  // Written whole under another name and renamed: a reader never sees half a history.
  const std::string part = file + ".part";
  writeTextFile(part, j.dump() + "\n");  // (compact: about half the indented size)
  fs::rename(part, file);
}

namespace {
nlohmann::json readHistory(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(file + ": cannot read the run's history");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(file + ": not a run history (" + e.what() + ")");
  }
  if (!j.is_object() || j.value("schema", "") != kHistorySchema)
    throw Error(file + ": not a run history of schema '" + kHistorySchema + "'");
  return j;
}
}  // namespace

namespace {
// A generation of a history as the database stores it (its archive and next population empty).
MutationDb::GenerationRecord generationOfHistory(const nlohmann::json& g) {
  MutationDb::GenerationRecord rec;
  rec.generation = g.at("generation").get<int>();
  rec.evaluations = g.at("evaluations").get<long>();
  rec.cacheHits = g.at("cache_hits").get<long>();
  rec.completedAt = g.at("completed_at").get<double>();
  rec.searchSeconds = g.value("search_seconds", 0.0);  // (histories written before it have none)
  rec.evaluatedJson = g.at("evaluated").dump();
  rec.archiveJson = rec.nextJson = "[]";
  return rec;
}

// Whether run `runId` of `db` is the run the history holds (same method, seed and start).
bool historyIsRun(const MutationDb& db, int runId, const nlohmann::json& j) {
  MutationDb::RunRecord r;
  try {
    r = db.loadRun(runId);
  } catch (const Error&) {
    return false;  // no such run here
  }
  return r.method == j.at("method").get<std::string>() &&
         r.seed == j.at("seed").get<std::uint64_t>() &&
         static_cast<long long>(r.startedAt) ==
             static_cast<long long>(j.at("started_at").get<double>());
}

int importRunHistory(MutationDb& db, const nlohmann::json& j, const std::string& folder) {
  if (!j.contains("resume"))
    throw Error(
        "it was written before histories kept what a resumed run needs (the last "
        "generation's archive, next population and generator state)");
  const nlohmann::json& resume = j.at("resume");
  MutationDb::RunRecord run;
  run.method = j.at("method").get<std::string>();
  run.seed = j.at("seed").get<std::uint64_t>();
  run.startedAt = j.at("started_at").get<double>();
  run.settingsJson = j.at("settings").dump();
  run.folder = folder;
  settingsFromJson(run.settingsJson);  // refused here rather than on resume
  std::vector<MutationDb::ImportedGeneration> gens;
  for (const auto& g : j.at("generations")) {
    MutationDb::ImportedGeneration ig;
    ig.record = generationOfHistory(g);  // (only the last generation's archive is ever read)
    ig.individuals = individualRows(individualsFromJson(ig.record.evaluatedJson));
    gens.push_back(std::move(ig));
  }
  if (gens.empty()) throw Error("it holds no generation");
  MutationDb::GenerationRecord& last = gens.back().record;
  if (resume.at("generation").get<int>() != last.generation)
    throw Error("its resume state is of generation " +
                std::to_string(resume.at("generation").get<int>()) + ", its last is " +
                std::to_string(last.generation));
  last.archiveJson = resume.at("archive").dump();
  last.nextJson = resume.at("next").dump();
  last.rngState = resume.at("rng").get<std::string>();
  return db.importRun(run, gens);
}
}  // namespace

HistoryRun runOfHistory(MutationDb& db, int runId, const std::string& file,
                        const std::string& folder) {
  const nlohmann::json j = readHistory(file);
  try {
    if (historyIsRun(db, runId, j)) return {runId, false};
    return {importRunHistory(db, j, folder), true};
  } catch (const std::exception& e) {
    throw Error(file + ": cannot be resumed from: " + e.what());
  }
}

RunData loadRunHistory(const std::string& file) {
  const nlohmann::json j = readHistory(file);
  try {
    RunData r;
    r.record.id = j.at("run").get<int>();
    r.record.method = j.at("method").get<std::string>();
    r.record.seed = j.at("seed").get<std::uint64_t>();
    r.record.startedAt = j.at("started_at").get<double>();
    r.record.settingsJson = j.at("settings").dump();
    r.record.folder = fs::absolute(fs::path(file).parent_path()).string();
    r.settings = settingsFromJson(r.record.settingsJson);
    r.loads = j.at("loads").get<std::vector<double>>();
    std::vector<MutationDb::GenerationRecord> gens;
    for (const auto& g : j.at("generations")) gens.push_back(generationOfHistory(g));
    if (gens.empty()) throw Error("it holds no generation");
    addGenerations(r, gens);
    return r;
  } catch (const std::exception& e) {
    throw Error(file + ": a malformed run history: " + e.what());
  }
}

std::vector<MemberResult> evaluateMembers(Evaluator& evaluator,
                                          const std::vector<Individual>& members,
                                          const std::vector<std::string>& cases,
                                          const std::vector<std::string>& costPipelines,
                                          int buildSlots) {
  evaluator.ensureReference(cases);
  std::vector<Patch> patches;
  for (const auto& m : members) patches.push_back(m.patch);
  const auto evaluations = evaluator.evaluateBatch(patches, cases, buildSlots);
  std::vector<MemberResult> out;
  for (std::size_t k = 0; k < members.size(); ++k) {
    MemberResult r{members[k], evaluations[k], {}};
    for (const auto& c : r.evaluation.cases) {
      if (c.outcome == Outcome::Ok)
        r.gains.push_back(gains(evaluator.reference(c.caseName), c.metrics, c.caseName,
                                evaluator.config().accuracyObjective.higherIsBetter,
                                costPipelines));
    }
    out.push_back(std::move(r));
  }
  return out;
}

namespace {
// The front's confirmation by interleaved A/B timing (kf-search --confirm wrote confirmed.txt in
// the run folder), or how to make it.
std::string confirmationSection(const std::string& folder) {
  std::string md = "## Confirmation (interleaved A/B timing)\n\n";
  std::ifstream in(fs::path(folder) / "confirmed.txt");
  if (folder.empty() || !in) {
    return md + "Not confirmed yet: `kf-search --confirm " +
           (folder.empty() ? std::string("RUN") : folder) +
           "` times every member with a positive cost gain against the reference (confirmed.csv; pareto.csv gets the "
           "medians and intervals beside the cost gains).\n\n";
  }
  std::stringstream text;
  text << in.rdbuf();
  return md + "From `" + folder +
         "/confirmed.txt` (`kf-search --confirm`; the per-member numbers are in confirmed.csv "
         "and pareto.csv). A member is confirmed when its held-out time gain's 95 % interval lies above the "
         "smallest gain claimed (`--min-gain`, confirmed.txt's first line says it) and its "
         "accuracy gain's does not lie below 0.\n\n```\n" +
         text.str() + "```\n\n";
}
}  // namespace

namespace {

// A gnuplot plot clause for a picture file: a PNG as gnuplot reads it; a binary PPM (P6, 8-bit)
// as its raw rows after the header, top row first. Throws Error for anything else.
std::string imagePlot(const fs::path& file) {
  const std::string name = file.filename().string();
  if (file.extension() != ".ppm") return "'" + name + "' binary filetype=png with rgbimage";
  std::ifstream in(file, std::ios::binary);
  std::string magic;
  long w = 0, h = 0, maxval = 0;
  // The header: magic, width, height and maxval, separated by whitespace (comments: '#' lines).
  const auto word = [&](std::string& s) {
    s.clear();
    char ch = 0;
    while (in.get(ch)) {
      if (ch == '#') {
        std::string rest;
        std::getline(in, rest);
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(ch))) {
        if (s.empty()) continue;
        return true;
      }
      s += ch;
    }
    return !s.empty();
  };
  std::string ws, hs, ms;
  if (!word(magic) || (magic != "P6" && magic != "P3") || !word(ws) || !word(hs) || !word(ms))
    throw Error(file.string() + ": not a PPM (P6, binary, or P3, ASCII)");
  try {
    w = std::stol(ws), h = std::stol(hs), maxval = std::stol(ms);
  } catch (const std::exception&) {
    throw Error(file.string() + ": the PPM header's size is not a number");
  }
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || maxval < 1 || maxval > 65535 ||
      (magic == "P6" && maxval != 255))
    throw Error(file.string() + ": a " + magic + " PPM of " + ws + "x" + hs + " and maxval " + ms +
                " (shown: 8-bit P6, and P3 of any maxval)");
  if (magic == "P3") {
    // ASCII samples, scaled to 8 bits and written beside it as the P6 gnuplot reads.
    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(w * h * 3));
    std::string sample;
    for (long k = 0; k < w * h * 3; ++k) {
      long v = -1;
      try {
        v = word(sample) ? std::stol(sample) : -1;
      } catch (const std::exception&) {
        v = -1;
      }
      if (v < 0 || v > maxval)
        throw Error(file.string() + ": sample " + std::to_string(k + 1) + " of the P3 PPM is '" +
                    shownText(sample, 20) + "', not a number from 0 to " + ms);
      bytes += static_cast<char>((v * 255 + maxval / 2) / maxval);
    }
    fs::path binary = file;
    binary.replace_extension(".p6.ppm");
    writeTextFile(binary, "P6\n" + ws + " " + hs + "\n255\n" + bytes);
    return imagePlot(binary);
  }
  const auto skip = static_cast<long>(in.tellg());
  std::error_code ec;
  if (static_cast<long>(fs::file_size(file, ec)) < skip + w * h * 3)
    throw Error(file.string() + ": shorter than its header says");
  return "'" + name + "' binary array=(" + std::to_string(w) + "," + std::to_string(h) +
         ") skip=" + std::to_string(skip) + " format='%uchar%uchar%uchar' flipy with rgbimage";
}

// One report being written: what every figure and section of it needs.
class ReportWriter {
 public:
  ReportWriter(const RunData& run, Evaluator& evaluator, const ReportOptions& options)
      : run_(run),
        ev_(evaluator),
        cfg_(evaluator.config()),
        X_(cfg_.costObjective.name),
        A_(cfg_.accuracyObjective.name),
        out_(options.out),
        cases_(shownCases(options)),
        chosen_(chosenMembers(options)) {}

  std::vector<std::string> write() {
    fs::create_directories(out_);
    members_ = evaluateMembers(ev_, run_.front, cases_, run_.settings.costPipelines);
    frontFigure();
    convergenceFigure();
    std::string memberSections;
    for (int k : chosen_) memberSections += memberSection(k);
    const std::string md =
        heading() + runTable() + frontTable() +
        "\nEvery member was evaluated on every case shown (held-out ones too); results are stored in the "
        "mutation database like any evaluation. The search's columns are its gains against the reference as it was "
        "then; the per-case columns are against the reference as it is now (the median of its latest runs, re-timed "
        "as evaluations go), so the two differ by the machine's drift. Run-to-run noise is not shown here: "
        "`kf-patch confirm` measures it.\n\n" +
        confirmationSection(run_.record.folder) +
        "## Convergence\n\n![convergence](convergence.png)\n\n## Chosen members\n\n" +
        memberSections;
    writeTextFile(out_ / "report.md", md);
    files_.push_back((out_ / "report.md").string());
    return files_;
  }

 private:
  // The cases members are shown on: those asked for, else every train and test case (and the
  // full-length ones when asked).
  std::vector<std::string> shownCases(const ReportOptions& options) const {
    std::vector<std::string> cases = options.cases;
    if (cases.empty()) {
      for (const auto& c : cfg_.cases) {
        if (c.role != CaseRole::Full || options.full) cases.push_back(c.name);
      }
    }
    for (const auto& c : cases) {
      if (!findCase(cfg_, c)) throw Error(cfg_.path + ": no case named '" + c + "'");
    }
    return cases;
  }

  // The members shown in detail: those asked for, else what a user would merge: the best cost
  // gain at no accuracy loss, and the best accuracy gain at no cost loss (the front's extremes,
  // a variant that draws nothing or one 1.5x slower, are no one's pick). A front with no such
  // member shows its best cost gain.
  std::vector<int> chosenMembers(const ReportOptions& options) const {
    std::vector<int> chosen = options.chosen;
    if (chosen.empty() && !run_.front.empty()) {
      const auto& f = run_.front;
      int cost = -1, accuracy = -1;
      for (int k = 0; k < static_cast<int>(f.size()); ++k) {
        const Objectives& o = f[k].objectives;
        if (o.accuracy >= 0 && (cost < 0 || o.cost > f[cost].objectives.cost)) cost = k;
        if (o.cost >= 0 && (accuracy < 0 || o.accuracy > f[accuracy].objectives.accuracy))
          accuracy = k;
      }
      chosen.push_back(cost >= 0 ? cost : 0);  // (the front is sorted by cost gain)
      if (accuracy >= 0 && accuracy != chosen.front()) chosen.push_back(accuracy);
    }
    for (int k : chosen) {
      if (k < 0 || k >= static_cast<int>(run_.front.size())) {
        throw Error("member " + std::to_string(k) + ": the front has " +
                    std::to_string(run_.front.size()) + " members");
      }
    }
    return chosen;
  }

  // Writes a gnuplot script, runs it, and keeps the picture it makes among the files written.
  void plot(const std::string& script, const std::string& text, const std::string& png) {
    writeTextFile(out_ / script, text);
    runGnuplot(out_.string(), script);
    files_.push_back((out_ / png).string());
  }

  // Figure 1: every valid individual, the front, the reference, the chosen members.
  void frontFigure() {
    std::string all, front, marks;
    std::set<std::string> seen;
    std::vector<Objectives> shown;
    for (const auto& g : run_.generations) {
      for (const auto& i : g) {
        if (!i.valid || !seen.insert(i.hash).second) continue;
        all += num(i.objectives.cost, "%.4f") + " " + num(i.objectives.accuracy, "%.4f") + "\n";
        shown.push_back(i.objectives);
      }
    }
    int hidden = 0;
    const std::string ranges = axisRanges(shown, hidden);
    for (const auto& m : run_.front)
      front += num(m.objectives.cost, "%.4f") + " " + num(m.objectives.accuracy, "%.4f") + "\n";
    for (int k : chosen_) {
      marks += num(run_.front[k].objectives.cost, "%.4f") + " " +
               num(run_.front[k].objectives.accuracy, "%.4f") + " " + memberName(k) + "\n";
    }
    writeTextFile(out_ / "front-all.dat", all.empty() ? "? ?\n" : all);
    writeTextFile(out_ / "front.dat", front.empty() ? "? ?\n" : front);
    writeTextFile(out_ / "front-chosen.dat", marks.empty() ? "? ? none\n" : marks);
    plot(
        "front.gp",
        std::string(kPng) +
            "set output 'front.png'\n"
            "set datafile missing '?'\n"
            "set title 'Run " +
            std::to_string(run_.record.id) + " (" + run_.record.method +
            "): valid individuals on the training cases" + hiddenNote(hidden) + "'\n" + ranges +
            "set xlabel 'mean " + X_ + " gain (%)'\nset ylabel 'mean " + A_ +
            " gain (%)'\nset grid\n"
            "set key outside right\n"
            "plot 'front-all.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#999999' title 'valid individuals', \\\n"
            "     'front.dat' using 1:2 with linespoints pt 7 ps 1.2 lw 2 lc rgb '#d62728' title 'Pareto front', \\\n"
            "     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'reference', \\\n"
            "     'front-chosen.dat' using 1:2 with points pt 6 ps 2.5 lw 2 lc rgb '#1f77b4' title 'chosen', \\\n"
            "     'front-chosen.dat' using 1:2:3 with labels offset 2,1 notitle\n"
            "0 0\ne\n",
        "front.png");
  }

  // Figure 2: convergence, the best gains on both objectives in each generation's population.
  void convergenceFigure() {
    std::string data;
    for (std::size_t g = 0; g < run_.generations.size(); ++g) {
      double cost = -INFINITY, accuracy = -INFINITY;
      for (const auto& i : run_.generations[g]) {
        if (!i.valid) continue;
        cost = std::max(cost, i.objectives.cost);
        accuracy = std::max(accuracy, i.objectives.accuracy);
      }
      data += std::to_string(g + 1) + " " + num(cost, "%.4f") + " " + num(accuracy, "%.4f") + "\n";
    }
    writeTextFile(out_ / "convergence.dat", data);
    plot("convergence.gp",
         std::string(kPng) +
             "set output 'convergence.png'\nset datafile missing '?'\n"
             "set title 'Best gains in the population per generation (training cases)'\n"
             "set xlabel 'generation'\nset ylabel 'gain (%)'\nset grid\nset key top left\n"
             "plot 'convergence.dat' using 1:2 with linespoints pt 7 lw 2 title 'best " +
             X_ +
             " gain', \\\n"
             "     'convergence.dat' using 1:3 with linespoints pt 5 lw 2 title 'best " +
             A_ + " gain'\n",
         "convergence.png");
  }

  // A member's mean gains on the training and on the held-out cases.
  struct MemberMeans {
    double trainExt = 0, trainAte = 0, testExt = 0, testAte = 0;
    int nTrain = 0, nTest = 0;
  };

  // Figure 3 of a member: its gains on each case, with the means as lines.
  MemberMeans memberGainsFigure(const MemberResult& r, const std::string& name) {
    MemberMeans m;
    std::string data;
    for (const auto& g : r.gains) {
      const bool train = findCase(cfg_, g.caseName)->role == CaseRole::Train;
      data += "\"" + g.caseName + "\\n(" + (train ? "training" : "held out") + ")\" " +
              num(g.total, "%.4f") + " " + num(g.accuracy, "%.4f") + "\n";
      (train ? m.trainExt : m.testExt) += g.total;
      (train ? m.trainAte : m.testAte) += g.accuracy;
      (train ? m.nTrain : m.nTest) += 1;
    }
    writeTextFile(out_ / ("member-" + name + "-gains.dat"), data.empty() ? "\"none\" 0 0\n" : data);
    std::string lines;
    if (m.nTrain)
      lines += "set arrow from graph 0, first " + num(m.trainExt / m.nTrain, "%.4f") +
               " to graph 1, first " + num(m.trainExt / m.nTrain, "%.4f") +
               " nohead dt 2 lw 2 lc rgb '#1f77b4'\n";
    if (m.nTest)
      lines += "set arrow from graph 0, first " + num(m.testExt / m.nTest, "%.4f") +
               " to graph 1, first " + num(m.testExt / m.nTest, "%.4f") +
               " nohead dt 3 lw 2 lc rgb '#2ca02c'\n";
    plot(
        "member-" + name + "-gains.gp",
        std::string(kPng) + "set output 'member-" + name +
            "-gains.png'\n"
            "set title 'Member " +
            name + ": gain per case (dashed: mean " + X_ +
            " gain, training; dotted: held out)'\n"
            "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
            "set boxwidth 0.9\nset ylabel 'gain (%)'\nset grid ytics\nset key top right\nset xtics nomirror\n"
            "set xzeroaxis lt -1\nset bmargin 4\n" +
            lines + "plot 'member-" + name + "-gains.dat' using 2:xtic(1) title '" + X_ +
            " gain' lc rgb '#1f77b4', \\\n"
            "     '' using 3 title '" +
            A_ + " gain' lc rgb '#ff7f0e'\n",
        "member-" + name + "-gains.png");
    return m;
  }

  // Figure 4 of a member: the cost of each pipeline per run of a case, reference against variant.
  void memberPipelinesFigure(const MemberResult& r, const std::string& name) {
    const bool counts = cfg_.cost == "counts";
    const double unit = counts ? 1e-6 : 1000;  // seconds as ms; instruction counts as millions
    std::string data;
    for (const auto& c : r.evaluation.cases) {
      if (c.outcome != Outcome::Ok) continue;
      const CaseMetrics ref = ev_.reference(c.caseName);
      for (const auto& [pipe, v] : ref.pipelines) {
        const double refMs = unit * v;
        const double varMs =
            unit * (c.metrics.pipelines.count(pipe) ? c.metrics.pipelines.at(pipe) : 0);
        data += "\"" + c.caseName + "\\n" + pipe + "\" " + num(refMs, "%.5f") + " " +
                num(varMs, "%.5f") + "\n";
      }
    }
    writeTextFile(out_ / ("member-" + name + "-pipelines.dat"),
                  data.empty() ? "\"none\" 0 0\n" : data);
    const std::string costWords = counts ? "cost per run" : "time per run";
    const std::string costUnit = counts ? "million weighted line executions" : "ms";
    plot(
        "member-" + name + "-pipelines.gp",
        std::string("set terminal pngcairo size 1200,600 font 'sans,10'\n") +
            "set output 'member-" + name +
            "-pipelines.png'\n"
            "set title 'Member " +
            name + ": " + costWords +
            " of each pipeline, reference against variant'\n"
            "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
            "set boxwidth 0.9\nset ylabel '" +
            costWords + " (" + costUnit +
            ")'\nset yrange [0:*]\nset grid ytics\nset key top right\n"
            "set xtics rotate by -45 nomirror\nset bmargin 7\n"
            "plot 'member-" +
            name +
            "-pipelines.dat' using 2:xtic(1) title 'reference (median)' lc rgb '#999999', \\\n"
            "     '' using 3 title 'variant' lc rgb '#d62728'\n",
        "member-" + name + "-pipelines.png");
  }

  // Figure 5 of a member (targets that render, or whose output is an image): the picture of the
  // first held-out case shown (else the first case), reference beside variant. Returns its
  // markdown.
  std::string memberRender(const MemberResult& r, const std::string& name) {
    const std::string ext = cfg_.pictureExtension();
    if (ext.empty()) return "";
    const std::string what = cfg_.renderArgs.empty() ? "output image" : cfg_.renderTitle;
    std::string shownCase = cases_.front();
    for (const auto& c : cases_) {
      if (findCase(cfg_, c)->role != CaseRole::Train) {
        shownCase = c;
        break;
      }
    }
    const std::string refPic = "render-" + shownCase + "-reference" + ext;
    const std::string varPic = "member-" + name + "-render-variant" + ext,
                      both = "member-" + name + "-render.png";
    try {
      if (!fs::exists(out_ / refPic))
        ev_.renderPicture(Patch{}, shownCase, (out_ / refPic).string());
      ev_.renderPicture(r.member.patch, shownCase, (out_ / varPic).string());
      plot("member-" + name + "-render.gp",
           "set terminal pngcairo size 1300,560 font 'sans,11'\nset output '" + both +
               "'\n"
               "set multiplot layout 1,2 title 'Member " +
               name + ": " + what + ", case " + shownCase +
               "'\n"
               "unset border\nunset tics\nunset key\nset size ratio -1\nset autoscale fix\n"
               "set title 'reference'\nplot " +
               imagePlot(out_ / refPic) +
               "\n"
               "set title 'variant'\nplot " +
               imagePlot(out_ / varPic) + "\nunset multiplot\n",
           both);
      return "![" + what + ", reference and variant](" + both + ")\n\n";
    } catch (const Error& e) {
      return "No picture of the variant on " + shownCase + ": " + std::string(e.what()) + "\n\n";
    }
  }

  // A chosen member's section: its figures, patch and diff.
  std::string memberSection(int k) {
    const MemberResult& r = members_[static_cast<std::size_t>(k)];
    const std::string name = memberName(k);
    const MemberMeans m = memberGainsFigure(r, name);
    memberPipelinesFigure(r, name);
    const Variant v = applyPatch(r.member.patch, ev_.index());
    writeTextFile(out_ / ("member-" + name + ".patch"), printPatch(r.member.patch, &ev_.index()));
    writeTextFile(out_ / ("member-" + name + ".diff"), unifiedDiff(ev_.index(), v));
    const std::string picture = memberRender(r, name);
    return "### Member " + name + " (variant `" + r.member.hash + "`, " +
           std::to_string(r.member.patch.edits.size()) +
           " edit(s))\n\n"
           "Training: " +
           X_ + " " + signedPct(m.nTrain ? m.trainExt / m.nTrain : NAN) + ", " + A_ + " " +
           signedPct(m.nTrain ? m.trainAte / m.nTrain : NAN) + "; held out: " + X_ + " " +
           signedPct(m.nTest ? m.testExt / m.nTest : NAN) + ", " + A_ + " " +
           signedPct(m.nTest ? m.testAte / m.nTest : NAN) +
           ". Outcome on the cases shown: " + toString(r.evaluation.outcome) +
           (r.evaluation.outcome == Outcome::Ok ? "" : " (" + r.evaluation.detail + ")") +
           ".\n\n"
           "Patch: [member-" +
           name + ".patch](member-" + name + ".patch), diff: [member-" + name + ".diff](member-" +
           name +
           ".diff).\n\n"
           "![gains per case](member-" +
           name + "-gains.png)\n\n![pipelines](member-" + name + "-pipelines.png)\n\n" + picture;
  }

  std::string heading() const {
    return "# kf-search run " + std::to_string(run_.record.id) + ": " + run_.record.method +
           ", seed " + std::to_string(run_.record.seed) + "\n\nTarget `" + cfg_.name + "` (" +
           cfg_.path + "); run folder `" + run_.record.folder + "`.\n\n";
  }

  // The run's figures: its size, compile rate, failures, time and load.
  std::string runTable() const {
    std::map<std::string, long> outcomes;  // by word, so the table lists them alphabetically
    long individuals = 0;
    for (const auto& g : run_.generations) {
      for (const auto& i : g) {
        ++outcomes[toString(i.outcome)];
        ++individuals;
      }
    }
    const double compileRate =
        individuals ? 100.0 * (1.0 - static_cast<double>(outcomes[toString(Outcome::BuildFailed)]) /
                                         individuals)
                    : 0;
    std::string failures;
    for (const auto& [o, n] : outcomes) {
      if (o != toString(Outcome::Ok))
        failures += (failures.empty() ? "" : ", ") + o + " " + std::to_string(n);
    }
    std::string md = "## The run\n\n| figure | value |\n| --- | --- |\n";
    auto row = [&](const std::string& k, const std::string& v) {
      md += "| " + k + " | " + v + " |\n";
    };
    row("generations", std::to_string(run_.generations.size()) + " of " +
                           std::to_string(run_.settings.generations));
    row("population", std::to_string(run_.settings.population));
    row("individuals", std::to_string(individuals));
    row("evaluations (built and run)", std::to_string(run_.evaluations));
    row("cache hits", std::to_string(run_.cacheHits));
    row("compile rate", num(compileRate, "%.1f") + " %");
    row("valid (ok on every training case)", std::to_string(outcomes[toString(Outcome::Ok)]));
    row("failures by kind", failures.empty() ? "none" : failures);
    row("wall time", num(run_.wallSeconds / 60, "%.1f") + " min");
    row("evaluations per hour",
        run_.wallSeconds > 0
            ? num(3600.0 * static_cast<double>(run_.evaluations) / run_.wallSeconds, "%.0f")
            : "n/a");
    if (!run_.loads.empty()) {
      const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
      const double maxLoad = *std::max_element(run_.loads.begin(), run_.loads.end());
      row("load average when timed",
          "median " + num(median(run_.loads), "%.2f") + ", max " + num(maxLoad, "%.2f") + " on " +
              std::to_string(cores) + " cores here" +
              (maxLoad > 1.5 * cores
                   ? " (some runs were timed on a busy machine: confirm gains with kf-patch confirm)"
                   : ""));
    }
    return md;
  }

  // The front: each member's gains in the search and on each case shown.
  std::string frontTable() const {
    std::string md =
        "\n## Pareto front (training cases)\n\n![front](front.png)\n\n| member | variant | edits | " +
        X_ + " (train, search) | " + A_ + " (train, search) |";
    for (const auto& c : cases_)
      md += " " + c + " (" + toString(findCase(cfg_, c)->role) + ") " + X_ + " / " + A_ + " |";
    md += " " + X_ + " (held out) | " + A_ + " (held out) |\n| --- | --- | --- | --- | --- |";
    for (std::size_t c = 0; c < cases_.size() + 2; ++c) md += " --- |";
    md += "\n";
    for (std::size_t k = 0; k < members_.size(); ++k) {
      const MemberResult& r = members_[k];
      md += "| " + memberName(static_cast<int>(k)) + " | `" + r.member.hash + "` | " +
            std::to_string(r.member.patch.edits.size()) + " | " +
            signedPct(r.member.objectives.cost) + " | " + signedPct(r.member.objectives.accuracy) +
            " |";
      for (const auto& c : cases_) md.append(" ").append(caseCell(r, c)).append(" |");
      const Objectives test = meanHeldOut(r, cfg_);
      md.append(" ").append(signedPct(test.cost)).append(" | ").append(signedPct(test.accuracy));
      md += " |\n";  // (appended piece by piece: GCC 12 warns falsely on a + chain here)
    }
    if (members_.empty()) md += "\nNo valid individual: the front is empty.\n";
    return md;
  }

  // A member's gains on one case, or the outcome when it failed there.
  static std::string caseCell(const MemberResult& r, const std::string& c) {
    std::string cell;
    for (const auto& cr : r.evaluation.cases) {
      if (cr.caseName == c && cr.outcome != Outcome::Ok) cell = toString(cr.outcome);
    }
    for (const auto& g : r.gains) {
      if (g.caseName == c) cell = signedPct(g.total) + " / " + signedPct(g.accuracy);
    }
    return cell.empty() ? "n/a" : cell;
  }

  const RunData& run_;
  Evaluator& ev_;
  const TargetConfig& cfg_;
  const std::string X_, A_;  // the objectives as the config names them
  const fs::path out_;
  const std::vector<std::string> cases_;
  const std::vector<int> chosen_;
  std::vector<MemberResult> members_;
  std::vector<std::string> files_;
};

}  // namespace

std::vector<std::string> writeReport(const RunData& run, Evaluator& evaluator,
                                     const ReportOptions& options) {
  return ReportWriter(run, evaluator, options).write();
}

}  // namespace kfgi
