#include "kfgi/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "kfgi/error.h"
#include "kfgi/executor.h"
#include "kfgi/patch.h"
#include "kfgi/run_folder.h"
#include "kfgi/stats.h"

namespace fs = std::filesystem;

namespace kfgi {

namespace {

std::string num(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "?";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string signedPct(double v) { return std::isfinite(v) ? num(v, "%+.2f") + " %" : "n/a"; }

std::string memberName(int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%03d", k);
  return buf;
}

const TestCase* findCase(const TargetConfig& cfg, const std::string& name) {
  for (const auto& c : cfg.cases) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// Mean gains over the held-out cases (test and full) that ran ok; NaN when none did.
Objectives meanHeldOut(const MemberResult& r, const TargetConfig& cfg) {
  std::vector<CaseGains> g;
  for (const auto& x : r.gains) {
    const TestCase* c = findCase(cfg, x.caseName);
    if (c && c->role != "train") g.push_back(x);
  }
  if (g.empty()) return {std::nan(""), std::nan("")};
  return meanGains(g);
}

// gnuplot ranges for points on (EXT, ATE), never below -100 %: a variant that ruins accuracy (a
// gain of -1e8 %) would squash everything else into a line. `hidden` counts those left out.
std::string axisRanges(const std::vector<Objectives>& points, int& hidden) {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  hidden = 0;
  for (const auto& o : points) {
    const double v[2] = {o.ext, o.ate};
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

const char* kPng = "set terminal pngcairo size 960,600 font 'sans,11'\n";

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

RunData loadRunData(const MutationDb& db, int runId) {
  RunData r;
  r.record = db.loadRun(runId);
  r.settings = settingsFromJson(r.record.settingsJson);
  const auto gens = db.generations(runId);
  if (gens.empty())
    throw Error(db.path() + ": run " + std::to_string(runId) + " has no completed generation yet");
  std::vector<Individual> valid;
  for (const auto& g : gens) {
    r.generations.push_back(individualsFromJson(g.evaluatedJson));
    for (const auto& i : r.generations.back()) {
      if (i.valid) valid.push_back(i);
    }
  }
  r.front = paretoOf(valid);
  std::set<std::string> seen;
  for (const auto& g : r.generations) {
    for (const auto& i : g) {
      if (i.hash.empty() || !seen.insert(i.hash).second) continue;
      for (const auto& c : r.settings.trainCases) {
        if (const auto rec = db.newestCaseResult(i.hash, c)) r.loads.push_back(rec->load);
      }
    }
  }
  r.evaluations = gens.back().evaluations;
  r.cacheHits = gens.back().cacheHits;
  r.wallSeconds = std::max(0.0, gens.back().completedAt - r.record.startedAt);
  return r;
}

std::vector<MemberResult> evaluateMembers(Evaluator& evaluator,
                                          const std::vector<Individual>& members,
                                          const std::vector<std::string>& cases, int buildSlots) {
  evaluator.ensureReference(cases);
  std::vector<Patch> patches;
  for (const auto& m : members) patches.push_back(m.patch);
  const auto evaluations = evaluator.evaluateBatch(patches, cases, buildSlots);
  std::vector<MemberResult> out;
  for (std::size_t k = 0; k < members.size(); ++k) {
    MemberResult r{members[k], evaluations[k], {}};
    for (const auto& c : r.evaluation.cases) {
      if (c.outcome == "ok")
        r.gains.push_back(gains(evaluator.reference(c.caseName), c.metrics, c.caseName,
                                evaluator.config().accuracyObjective.higherIsBetter));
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
         "and pareto.csv). A member is confirmed when its held-out time gain's 95 % interval lies above 0 and its "
         "accuracy gain's does not lie below 0.\n\n```\n" +
         text.str() + "```\n\n";
}
}  // namespace

std::vector<std::string> writeReport(const RunData& run, Evaluator& evaluator,
                                     const ReportOptions& options) {
  const TargetConfig& cfg = evaluator.config();
  const std::string& X = cfg.costObjective.name;  // the objectives as the config names them
  const std::string& A = cfg.accuracyObjective.name;
  const fs::path out = options.out;
  fs::create_directories(out);
  std::vector<std::string> cases = options.cases;
  if (cases.empty()) {
    for (const auto& c : cfg.cases) {
      if (c.role != "full" || options.full) cases.push_back(c.name);
    }
  }
  for (const auto& c : cases) {
    if (!findCase(cfg, c)) throw Error(cfg.path + ": no case named '" + c + "'");
  }
  const std::vector<MemberResult> members = evaluateMembers(evaluator, run.front, cases);
  std::vector<int> chosen = options.chosen;
  if (chosen.empty() && !run.front.empty()) {
    chosen.push_back(0);  // best cost gain (the front is sorted by it)
    int bestAte = 0;
    for (int k = 0; k < static_cast<int>(run.front.size()); ++k) {
      if (run.front[k].objectives.ate > run.front[bestAte].objectives.ate) bestAte = k;
    }
    if (bestAte != 0) chosen.push_back(bestAte);
  }
  for (int k : chosen) {
    if (k < 0 || k >= static_cast<int>(run.front.size())) {
      throw Error("member " + std::to_string(k) + ": the front has " +
                  std::to_string(run.front.size()) + " members");
    }
  }
  std::vector<std::string> files;

  // Figure 1: every valid individual, the front, the reference, the chosen members.
  {
    std::string all, front, marks;
    std::set<std::string> seen;
    std::vector<Objectives> shown;
    for (const auto& g : run.generations) {
      for (const auto& i : g) {
        if (!i.valid || !seen.insert(i.hash).second) continue;
        all += num(i.objectives.ext, "%.4f") + " " + num(i.objectives.ate, "%.4f") + "\n";
        shown.push_back(i.objectives);
      }
    }
    int hidden = 0;
    const std::string ranges = axisRanges(shown, hidden);
    for (const auto& m : run.front)
      front += num(m.objectives.ext, "%.4f") + " " + num(m.objectives.ate, "%.4f") + "\n";
    for (int k : chosen) {
      marks += num(run.front[k].objectives.ext, "%.4f") + " " +
               num(run.front[k].objectives.ate, "%.4f") + " " + memberName(k) + "\n";
    }
    writeTextFile(out / "front-all.dat", all.empty() ? "? ?\n" : all);
    writeTextFile(out / "front.dat", front.empty() ? "? ?\n" : front);
    writeTextFile(out / "front-chosen.dat", marks.empty() ? "? ? none\n" : marks);
    writeTextFile(
        out / "front.gp",
        std::string(kPng) +
            "set output 'front.png'\n"
            "set datafile missing '?'\n"
            "set title 'Run " +
            std::to_string(run.record.id) + " (" + run.record.method +
            "): valid individuals on the training cases" + hiddenNote(hidden) + "'\n" + ranges +
            "set xlabel 'mean " + X + " gain (%)'\nset ylabel 'mean " + A +
            " gain (%)'\nset grid\n"
            "set key outside right\n"
            "plot 'front-all.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#999999' title 'valid individuals', \\\n"
            "     'front.dat' using 1:2 with linespoints pt 7 ps 1.2 lw 2 lc rgb '#d62728' title 'Pareto front', \\\n"
            "     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'reference', \\\n"
            "     'front-chosen.dat' using 1:2 with points pt 6 ps 2.5 lw 2 lc rgb '#1f77b4' title 'chosen', \\\n"
            "     'front-chosen.dat' using 1:2:3 with labels offset 2,1 notitle\n"
            "0 0\ne\n");
    runGnuplot(out.string(), "front.gp");
    files.push_back((out / "front.png").string());
  }
  // Figure 2: convergence, the best EXT and ATE gains in each generation's population.
  {
    std::string data;
    for (std::size_t g = 0; g < run.generations.size(); ++g) {
      double ext = -INFINITY, ate = -INFINITY;
      for (const auto& i : run.generations[g]) {
        if (!i.valid) continue;
        ext = std::max(ext, i.objectives.ext);
        ate = std::max(ate, i.objectives.ate);
      }
      data += std::to_string(g + 1) + " " + num(ext, "%.4f") + " " + num(ate, "%.4f") + "\n";
    }
    writeTextFile(out / "convergence.dat", data);
    writeTextFile(out / "convergence.gp",
                  std::string(kPng) +
                      "set output 'convergence.png'\nset datafile missing '?'\n"
                      "set title 'Best gains in the population per generation (training cases)'\n"
                      "set xlabel 'generation'\nset ylabel 'gain (%)'\nset grid\nset key top left\n"
                      "plot 'convergence.dat' using 1:2 with linespoints pt 7 lw 2 title 'best " +
                      X +
                      " gain', \\\n"
                      "     'convergence.dat' using 1:3 with linespoints pt 5 lw 2 title 'best " +
                      A + " gain'\n");
    runGnuplot(out.string(), "convergence.gp");
    files.push_back((out / "convergence.png").string());
  }
  // Figures 3 and 4 for each chosen member: gains per case; time per frame of each pipeline.
  std::string memberSections;
  for (int k : chosen) {
    const MemberResult& r = members[static_cast<std::size_t>(k)];
    const std::string name = memberName(k);
    std::string gainsData, pipeData;
    double meanTrainExt = 0, meanTrainAte = 0, meanTestExt = 0, meanTestAte = 0;
    int nTrain = 0, nTest = 0;
    for (const auto& g : r.gains) {
      const std::string role = findCase(cfg, g.caseName)->role;
      gainsData += "\"" + g.caseName + "\\n(" + (role == "train" ? "training" : "held out") +
                   ")\" " + num(g.total, "%.4f") + " " + num(g.accuracy, "%.4f") + "\n";
      (role == "train" ? meanTrainExt : meanTestExt) += g.total;
      (role == "train" ? meanTrainAte : meanTestAte) += g.accuracy;
      (role == "train" ? nTrain : nTest) += 1;
    }
    for (const auto& c : r.evaluation.cases) {
      if (c.outcome != "ok") continue;
      const CaseMetrics ref = evaluator.reference(c.caseName);
      // Seconds shown as ms; with cost counts, instructions as millions.
      const double unit = evaluator.config().cost == "counts" ? 1e-6 : 1000;
      for (const auto& [pipe, v] : ref.pipelines) {
        const double refMs = unit * v / std::max(1L, ref.frames);
        const double varMs = unit *
                             (c.metrics.pipelines.count(pipe) ? c.metrics.pipelines.at(pipe) : 0) /
                             std::max(1L, c.metrics.frames);
        pipeData += "\"" + c.caseName + "\\n" + pipe + "\" " + num(refMs, "%.5f") + " " +
                    num(varMs, "%.5f") + "\n";
      }
    }
    writeTextFile(out / ("member-" + name + "-gains.dat"),
                  gainsData.empty() ? "\"none\" 0 0\n" : gainsData);
    writeTextFile(out / ("member-" + name + "-pipelines.dat"),
                  pipeData.empty() ? "\"none\" 0 0\n" : pipeData);
    std::string lines;
    if (nTrain)
      lines += "set arrow from graph 0, first " + num(meanTrainExt / nTrain, "%.4f") +
               " to graph 1, first " + num(meanTrainExt / nTrain, "%.4f") +
               " nohead dt 2 lw 2 lc rgb '#1f77b4'\n";
    if (nTest)
      lines += "set arrow from graph 0, first " + num(meanTestExt / nTest, "%.4f") +
               " to graph 1, first " + num(meanTestExt / nTest, "%.4f") +
               " nohead dt 3 lw 2 lc rgb '#2ca02c'\n";
    writeTextFile(
        out / ("member-" + name + "-gains.gp"),
        std::string(kPng) + "set output 'member-" + name +
            "-gains.png'\n"
            "set title 'Member " +
            name + ": gain per case (dashed: mean " + X +
            " gain, training; dotted: held out)'\n"
            "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
            "set boxwidth 0.9\nset ylabel 'gain (%)'\nset grid ytics\nset key top right\nset xtics nomirror\n"
            "set xzeroaxis lt -1\nset bmargin 4\n" +
            lines + "plot 'member-" + name + "-gains.dat' using 2:xtic(1) title '" + X +
            " gain' lc rgb '#1f77b4', \\\n"
            "     '' using 3 title '" +
            A + " gain' lc rgb '#ff7f0e'\n");
    runGnuplot(out.string(), "member-" + name + "-gains.gp");
    const bool counts = evaluator.config().cost == "counts";
    const std::string costWords = counts ? "cost per frame" : "time per frame";
    const std::string costUnit = counts ? "million weighted line executions" : "ms";
    writeTextFile(
        out / ("member-" + name + "-pipelines.gp"),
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
            "     '' using 3 title 'variant' lc rgb '#d62728'\n");
    runGnuplot(out.string(), "member-" + name + "-pipelines.gp");
    files.push_back((out / ("member-" + name + "-gains.png")).string());
    files.push_back((out / ("member-" + name + "-pipelines.png")).string());
    const Variant v = applyPatch(r.member.patch, evaluator.index());
    writeTextFile(out / ("member-" + name + ".patch"),
                  printPatch(r.member.patch, &evaluator.index()));
    writeTextFile(out / ("member-" + name + ".diff"), unifiedDiff(evaluator.index(), v));
    std::string picture;
    if (!cfg.renderArgs.empty()) {
      // The rendered reconstruction of the first held-out case shown (else the first case).
      std::string shownCase = cases.front();
      for (const auto& c : cases) {
        if (findCase(cfg, c)->role != "train") {
          shownCase = c;
          break;
        }
      }
      const std::string refPng = "render-" + shownCase + "-reference.png";
      if (!fs::exists(out / refPng))
        evaluator.renderPicture(Patch{}, shownCase, (out / refPng).string());
      const std::string varPng = "member-" + name + "-render-variant.png",
                        both = "member-" + name + "-render.png";
      try {
        evaluator.renderPicture(r.member.patch, shownCase, (out / varPng).string());
        writeTextFile(
            out / ("member-" + name + "-render.gp"),
            "set terminal pngcairo size 1300,560 font 'sans,11'\nset output '" + both +
                "'\n"
                "set multiplot layout 1,2 title 'Member " +
                name + ": rendered reconstruction, case " + shownCase +
                "'\n"
                "unset border\nunset tics\nunset key\nset size ratio -1\nset autoscale fix\n"
                "set title 'reference'\nplot '" +
                refPng +
                "' binary filetype=png with rgbimage\n"
                "set title 'variant'\nplot '" +
                varPng + "' binary filetype=png with rgbimage\nunset multiplot\n");
        runGnuplot(out.string(), "member-" + name + "-render.gp");
        files.push_back((out / both).string());
        picture = "![rendered reconstruction, reference and variant](" + both + ")\n\n";
      } catch (const Error& e) {
        picture =
            "No picture of the variant on " + shownCase + ": " + std::string(e.what()) + "\n\n";
      }
    }
    memberSections += "### Member " + name + " (variant `" + r.member.hash + "`, " +
                      std::to_string(r.member.patch.edits.size()) +
                      " edit(s))\n\n"
                      "Training: " +
                      X + " " + signedPct(nTrain ? meanTrainExt / nTrain : NAN) + ", " + A + " " +
                      signedPct(nTrain ? meanTrainAte / nTrain : NAN) + "; held out: " + X + " " +
                      signedPct(nTest ? meanTestExt / nTest : NAN) + ", " + A + " " +
                      signedPct(nTest ? meanTestAte / nTest : NAN) +
                      ". Outcome on the cases shown: " + r.evaluation.outcome +
                      (r.evaluation.outcome == "ok" ? "" : " (" + r.evaluation.detail + ")") +
                      ".\n\n"
                      "Patch: [member-" +
                      name + ".patch](member-" + name + ".patch), diff: [member-" + name +
                      ".diff](member-" + name +
                      ".diff).\n\n"
                      "![gains per case](member-" +
                      name + "-gains.png)\n\n![pipelines](member-" + name + "-pipelines.png)\n\n" +
                      picture;
  }

  // The run's figures.
  std::map<std::string, long> outcomes;
  long individuals = 0;
  for (const auto& g : run.generations) {
    for (const auto& i : g) {
      ++outcomes[i.outcome];
      ++individuals;
    }
  }
  const double compileRate =
      individuals ? 100.0 * (1.0 - static_cast<double>(outcomes["build_failed"]) / individuals) : 0;
  std::string failures;
  for (const auto& [o, n] : outcomes) {
    if (o != "ok") failures += (failures.empty() ? "" : ", ") + o + " " + std::to_string(n);
  }
  std::string md = "# kf-search run " + std::to_string(run.record.id) + ": " + run.record.method +
                   ", seed " + std::to_string(run.record.seed) + "\n\nTarget `" + cfg.name + "` (" +
                   cfg.path + "); run folder `" + run.record.folder +
                   "`.\n\n## The run\n\n| figure | value |\n| --- | --- |\n";
  auto row = [&](const std::string& k, const std::string& v) {
    md += "| " + k + " | " + v + " |\n";
  };
  row("generations",
      std::to_string(run.generations.size()) + " of " + std::to_string(run.settings.generations));
  row("population", std::to_string(run.settings.population));
  row("individuals", std::to_string(individuals));
  row("evaluations (built and run)", std::to_string(run.evaluations));
  row("cache hits", std::to_string(run.cacheHits));
  row("compile rate", num(compileRate, "%.1f") + " %");
  row("valid (ok on every training case)", std::to_string(outcomes["ok"]));
  row("failures by kind", failures.empty() ? "none" : failures);
  row("wall time", num(run.wallSeconds / 60, "%.1f") + " min");
  row("evaluations per hour",
      run.wallSeconds > 0
          ? num(3600.0 * static_cast<double>(run.evaluations) / run.wallSeconds, "%.0f")
          : "n/a");
  if (!run.loads.empty()) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const double maxLoad = *std::max_element(run.loads.begin(), run.loads.end());
    row("load average when timed",
        "median " + num(median(run.loads), "%.2f") + ", max " + num(maxLoad, "%.2f") + " on " +
            std::to_string(cores) + " cores here" +
            (maxLoad > 1.5 * cores
                 ? " (some runs were timed on a busy machine: confirm gains with kf-patch confirm)"
                 : ""));
  }
  md +=
      "\n## Pareto front (training cases)\n\n![front](front.png)\n\n| member | variant | edits | " +
      X + " (train, search) | " + A + " (train, search) |";
  for (const auto& c : cases)
    md += " " + c + " (" + findCase(cfg, c)->role + ") " + X + " / " + A + " |";
  md += " " + X + " (held out) | " + A + " (held out) |\n| --- | --- | --- | --- | --- |";
  for (std::size_t c = 0; c < cases.size() + 2; ++c) md += " --- |";
  md += "\n";
  for (std::size_t k = 0; k < members.size(); ++k) {
    const MemberResult& r = members[k];
    md += "| " + memberName(static_cast<int>(k)) + " | `" + r.member.hash + "` | " +
          std::to_string(r.member.patch.edits.size()) + " | " + signedPct(r.member.objectives.ext) +
          " | " + signedPct(r.member.objectives.ate) + " |";
    for (const auto& c : cases) {
      std::string cell;
      for (const auto& cr : r.evaluation.cases) {
        if (cr.caseName != c) continue;
        if (cr.outcome != "ok") cell = cr.outcome;
      }
      for (const auto& g : r.gains) {
        if (g.caseName == c) cell = signedPct(g.total) + " / " + signedPct(g.accuracy);
      }
      md.append(" ").append(cell.empty() ? "n/a" : cell).append(" |");
    }
    const Objectives test = meanHeldOut(r, cfg);
    md += " " + signedPct(test.ext) + " | " + signedPct(test.ate) + " |\n";
  }
  if (members.empty()) md += "\nNo valid individual: the front is empty.\n";
  md +=
      "\nEvery member was evaluated on every case shown (held-out ones too); results are stored in the "
      "mutation database like any evaluation. The search's columns are its gains against the reference as it was "
      "then; the per-case columns are against the reference as it is now (the median of its latest runs, re-timed "
      "as evaluations go), so the two differ by the machine's drift. Run-to-run noise is not shown here: "
      "`kf-patch confirm` measures it.\n\n" +
      confirmationSection(run.record.folder) +
      "## Convergence\n\n![convergence](convergence.png)\n\n## Chosen members\n\n" + memberSections;
  writeTextFile(out / "report.md", md);
  files.push_back((out / "report.md").string());
  return files;
}

double bestHeldOutExt(Evaluator& evaluator, const RunData& run,
                      const std::vector<std::string>& cases, double minAte) {
  double best = std::nan("");
  for (const auto& m : evaluateMembers(evaluator, run.front, cases)) {
    if (m.gains.size() != cases.size()) continue;  // failed on a held-out case
    const Objectives o = meanGains(m.gains);
    if (o.ate >= minAte) best = std::isnan(best) ? o.ext : std::max(best, o.ext);
  }
  return best;
}

std::string writeComparison(const std::vector<ComparedRun>& runs, const CompareOptions& options) {
  const std::string& X = options.costName;
  const std::string& A = options.accuracyName;
  const fs::path out = options.out;
  fs::create_directories(out);
  std::map<std::string, std::vector<double>> hvByMethod, bestByMethod;
  std::string md = "# Comparison of " + std::to_string(runs.size()) +
                   " runs\n\nHypervolume of each training front on "
                   "(mean " +
                   X + " gain, mean " + A + " gain) above the reference point (" +
                   num(options.referencePoint.ext) + " %, " + num(options.referencePoint.ate) +
                   " %).";
  if (!options.heldOutCases.empty()) {
    md += " Held out: the front's members re-measured on";
    for (const auto& c : options.heldOutCases) md += " " + c;
    md += "; best held-out " + X + " gain among members whose held-out " + A +
          " gain is at least the reference point's.";
  }
  md += "\n\n| run | method | seed | generations | evaluations | front | hypervolume | best " + X +
        " (train) | best " + A +
        " (train) |"
        " best " +
        X + " (held out) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::string frontsData, plot;
  std::vector<Objectives> shown;
  int block = 0;
  for (const auto& cr : runs) {
    const RunData& r = cr.run;
    std::vector<Objectives> objs;
    double bestExt = NAN, bestAte = NAN;
    for (const auto& m : r.front) {
      objs.push_back(m.objectives);
      bestExt = std::isnan(bestExt) ? m.objectives.ext : std::max(bestExt, m.objectives.ext);
      bestAte = std::isnan(bestAte) ? m.objectives.ate : std::max(bestAte, m.objectives.ate);
    }
    const double hv = hypervolume(objs, options.referencePoint);
    const double heldOut = cr.bestHeldOutExt;
    hvByMethod[r.record.method].push_back(hv);
    bestByMethod[r.record.method].push_back(options.heldOutCases.empty() ? bestExt : heldOut);
    md += "| " + std::to_string(r.record.id) + " | " + r.record.method + " | " +
          std::to_string(r.record.seed) + " | " + std::to_string(r.generations.size()) + " | " +
          std::to_string(r.evaluations) + " | " + std::to_string(r.front.size()) + " | " +
          num(hv, "%.3f") + " | " + signedPct(bestExt) + " | " + signedPct(bestAte) + " | " +
          signedPct(heldOut) + " |\n";
    frontsData += "# run " + std::to_string(r.record.id) + "\n";
    for (const auto& m : r.front) {
      frontsData += num(m.objectives.ext, "%.4f") + " " + num(m.objectives.ate, "%.4f") + "\n";
      shown.push_back(m.objectives);
    }
    if (r.front.empty()) frontsData += "? ?\n";
    frontsData += "\n\n";
    plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + "'fronts.dat' index " +
            std::to_string(block++) + " using 1:2 with linespoints pt 7 lw 2 title '" +
            r.record.method + " seed " + std::to_string(r.record.seed) + " (run " +
            std::to_string(r.record.id) + ")'";
  }
  md += "\n## Methods\n\n| method | runs | median hypervolume | median best " + X + " (" +
        std::string(options.heldOutCases.empty() ? "train" : "held out") +
        ") |\n| --- | --- | --- | --- |\n";
  for (const auto& [m, hv] : hvByMethod) {
    md += "| " + m + " | " + std::to_string(hv.size()) + " | " + num(median(hv), "%.3f") + " | " +
          signedPct(median(bestByMethod[m])) + " |\n";
  }
  md +=
      "\n## Mann-Whitney U between methods (two-sided)\n\n| methods | U (hypervolume) | p | U (best " +
      X +
      ") | p |\n"
      "| --- | --- | --- | --- | --- |\n";
  for (auto a = hvByMethod.begin(); a != hvByMethod.end(); ++a) {
    for (auto b = std::next(a); b != hvByMethod.end(); ++b) {
      const MannWhitney h = mannWhitneyU(a->second, b->second);
      std::vector<double> x, y;
      for (double v : bestByMethod[a->first])
        if (std::isfinite(v)) x.push_back(v);
      for (double v : bestByMethod[b->first])
        if (std::isfinite(v)) y.push_back(v);
      const MannWhitney e = mannWhitneyU(x, y);
      md += "| " + a->first + " vs " + b->first + " | " + num(h.u, "%.1f") + " | " +
            num(h.p, "%.3g") + " | " + num(e.u, "%.1f") + " | " + num(e.p, "%.3g") + " |\n";
    }
  }
  if (hvByMethod.size() < 2) md += "| (one method only: nothing to test) | | | | |\n";
  writeTextFile(out / "fronts.dat", frontsData);
  int hidden = 0;
  shown.push_back(options.referencePoint);
  const std::string ranges = axisRanges(shown, hidden);
  plot +=
      ", \\\n     '-' using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'hypervolume reference point'\n" +
      num(options.referencePoint.ext, "%.4f") + " " + num(options.referencePoint.ate, "%.4f") +
      "\ne";
  writeTextFile(out / "fronts.gp",
                std::string(kPng) + "set output 'fronts.png'\nset datafile missing '?'\n" + ranges +
                    "set title 'Pareto fronts of the runs (training cases)" + hiddenNote(hidden) +
                    "'\n"
                    "set xlabel 'mean " +
                    X + " gain (%)'\nset ylabel 'mean " + A +
                    " gain (%)'\nset grid\nset key outside right\n" + plot + "\n");
  runGnuplot(out.string(), "fronts.gp");
  md += "\n![fronts](fronts.png)\n";
  writeTextFile(out / "compare.md", md);
  return md;
}

}  // namespace kfgi
