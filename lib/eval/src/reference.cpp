// The unmodified program's runs: measured, stored, and their medians as the reference.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eval_internal.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/sandbox.h"
#include "kfgi/stats.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

void Evaluator::ensureReference(const std::vector<std::string>& caseNames) {
  for (const TestCase* c : withScreens(caseNames)) {  // screen cases need theirs for a timeout
    if (db_.referenceRuns(referenceKey(c->name), 1).empty())
      measureReference({c->name}, config_.referenceRepeats);
  }
}

void Evaluator::measureReference(const std::vector<std::string>& caseNames, int repeats) {
  const auto cases = selectCases(caseNames);
  const Variant v = applyPatch(Patch{}, index_);
  const Built b = build(v, counting());
  if (b.outcome != Outcome::Ok) throw Error("the unmodified target does not build: " + b.detail);
  if (counting() && config_.memory.calibrated()) {
    for (const TestCase* c : cases) calibrateMemory(b, *c);
  }
  for (int r = 0; r < repeats; ++r) {
    for (const TestCase* c : cases) {
      const CaseResult res =
          runCase(b, *c, (fs::path(b.workspace) / ("ref-" + c->name)).string(), {}, true);
      if (res.outcome != Outcome::Ok) {
        throw Error("the unmodified target fails on case '" + c->name +
                    "': " + toString(res.outcome) + " " + res.detail);
      }
      db_.storeReferenceRun({referenceKey(c->name), Outcome::Ok, "", metricsToJson(res.metrics),
                             res.sandbox, res.runSeconds, res.load});
    }
  }
}

std::vector<PairedRuns> Evaluator::measurePairs(const Patch& patch,
                                                const std::vector<std::string>& caseNames,
                                                int pairs, const Patch& against) {
  const auto cases = selectCases(caseNames);
  const Variant rv = applyPatch(against, index_), vv = applyPatch(patch, index_);
  const bool base = !against.edits.empty();
  const std::string refName = base ? "the base " + rv.hash : std::string("the unmodified target");
  const Built ref = build(rv, false);  // A/B pairs measure time
  if (ref.outcome != Outcome::Ok) throw Error(refName + " does not build: " + ref.detail);
  const Built var = build(vv, false);
  if (var.outcome != Outcome::Ok) {
    throw VariantFailed("the variant " + vv.hash + " does not build: " + var.detail);
  }
  std::vector<PairedRuns> out;
  for (const TestCase* c : cases) {
    PairedRuns pr;
    pr.caseName = c->name;
    for (int i = 0; i < pairs; ++i) {
      for (int k = 0; k < 2; ++k) {
        const bool isVariant = (k == 0) == (i % 2 == 1);  // R V, V R, R V, ...
        const Built& b = isVariant ? var : ref;
        const CaseResult r = runCase(b, *c, (fs::path(b.workspace) / ("ab-" + c->name)).string());
        if (r.outcome != Outcome::Ok) {
          const std::string what = " fails on case '" + c->name + "' in A/B pair " +
                                   std::to_string(i + 1) + ": " + toString(r.outcome) + " " +
                                   r.detail;
          if (isVariant) throw VariantFailed("the variant " + vv.hash + what);
          throw Error(refName + what);
        }
        db_.storeAbRun(
            vv.hash, i, isVariant ? "variant" : (base ? "base" : "reference"),
            {c->name, Outcome::Ok, "", metricsToJson(r.metrics), r.sandbox, r.runSeconds, r.load});
        (isVariant ? pr.variant : pr.reference).push_back(r.metrics);
      }
    }
    out.push_back(std::move(pr));
  }
  return out;
}

void Evaluator::renderPicture(const Patch& patch, const std::string& caseName,
                              const std::string& outPath) {
  if (config_.pictureExtension().empty()) {
    throw Error(config_.path +
                ": no 'render' section (args and image) and no image 'output' (.png, .ppm) for "
                "pictures");
  }
  const TestCase* c = selectCases({caseName}).front();
  const Variant v = applyPatch(patch, index_);
  const Built b = build(v, false);
  if (b.outcome != Outcome::Ok) throw Error("variant " + v.hash + " does not build: " + b.detail);
  const fs::path runDir = fs::path(b.workspace) / ("render-" + c->name),
                 renderDir = runDir / "render";
  fs::create_directories(renderDir);
  if (config_.renderArgs.empty()) {  // the image the program writes as its output
    const CaseResult r = runCase(b, *c, runDir.string(), {});
    const std::string written = outputPath(runDir.string());
    if (!fs::exists(written)) {
      throw Error("case " + c->name + ": variant " + v.hash + " wrote no " + config_.output + " (" +
                  toString(r.outcome) + (r.detail.empty() ? "" : ": " + r.detail) + ")");
    }
    fs::copy_file(written, outPath, fs::copy_options::overwrite_existing);
    return;
  }
  std::vector<std::string> extra;
  for (const auto& a : config_.renderArgs)
    extra.push_back(expand(a, {{"render", renderDir.string()}}));
  const CaseResult r = runCase(b, *c, runDir.string(), extra);
  const std::string& pattern = config_.renderImage;
  const std::size_t star = pattern.find('*');
  std::string found;
  for (const auto& e : fs::directory_iterator(renderDir)) {
    const std::string name = e.path().filename().string();
    const bool match = star == std::string::npos
                           ? name == pattern
                           : name.size() >= pattern.size() - 1 &&
                                 name.compare(0, star, pattern, 0, star) == 0 &&
                                 name.compare(name.size() - (pattern.size() - star - 1),
                                              std::string::npos, pattern, star + 1) == 0;
    if (match && name > fs::path(found).filename().string()) found = e.path().string();
  }
  if (found.empty()) {
    throw Error("case " + c->name + ": variant " + v.hash + " wrote no image matching '" + pattern +
                "' (" + toString(r.outcome) + (r.detail.empty() ? "" : ": " + r.detail) + ")");
  }
  fs::copy_file(found, outPath, fs::copy_options::overwrite_existing);
}

CaseMetrics Evaluator::reference(const std::string& caseName) const {
  const auto runs = db_.referenceRuns(referenceKey(caseName), config_.referenceRepeats);
  if (runs.empty())
    throw Error("no reference runs of case '" + caseName + "' (kf-eval --reference)");
  std::vector<CaseMetrics> ms;
  for (const auto& r : runs) ms.push_back(metricsFromJson(r.metricsJson));
  CaseMetrics med;
  std::vector<double> acc;
  for (const auto& m : ms) acc.push_back(m.accuracy);
  med.accuracy = median(acc);
  for (const auto& [name, s] : ms.front().pipelines) {
    std::vector<double> v;
    for (const auto& m : ms) v.push_back(m.pipelines.count(name) ? m.pipelines.at(name) : 0);
    med.pipelines[name] = median(v);
  }
  for (const auto& m : ms) {
    if (med.lines.empty()) med.lines = m.lines;
  }
  return med;
}

bool Evaluator::costRepeats(const std::string& caseName) const {
  if (counting()) return true;
  const auto runs = db_.referenceRuns(referenceKey(caseName), config_.referenceRepeats);
  if (runs.size() < 2) return false;
  const auto first = metricsFromJson(runs.front().metricsJson).pipelines;
  return std::all_of(runs.begin(), runs.end(), [&](const auto& r) {
    return metricsFromJson(r.metricsJson).pipelines == first;
  });
}

namespace {
// The first sanitizer report in a run's standard error (AddressSanitizer's ERROR line or UBSan's
// "runtime error"), with the lines after it that hold the stack; empty when there is none.
std::string sanitizerReport(const std::string& stderrFile) {
  std::ifstream in(stderrFile);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].find("ERROR: AddressSanitizer") == std::string::npos &&
        lines[k].find("runtime error:") == std::string::npos)
      continue;
    std::string out;
    for (std::size_t j = k; j < lines.size() && j < k + 12; ++j) out += lines[j] + "\n";
    return out;
  }
  return "";
}
}  // namespace

std::vector<SanitizedRun> Evaluator::sanitize(const Patch& patch,
                                              const std::vector<std::string>& caseNames) {
  if (config_.compile.empty() || safetyFlags(config_.compile.front()).empty())
    throw Error(config_.path + ": the sanitizers need g++ or clang (build.compile runs '" +
                (config_.compile.empty() ? std::string() : config_.compile.front()) + "')");
  const std::vector<std::string> names =
      caseNames.empty() ? casesWithRole(config_, CaseRole::Test) : caseNames;
  if (names.empty()) throw Error(config_.path + ": no case has role test; name the cases (--case)");
  const auto cases = selectCases(names);
  if (!config_.check.empty()) ensureReference(names);  // a variant's output is checked against it
  const Variant v = applyPatch(patch, index_);
  const Built b = build(v, false, true);
  std::vector<SanitizedRun> out;
  for (const TestCase* c : cases) {
    SanitizedRun s;
    s.caseName = c->name;
    if (b.outcome != Outcome::Ok) {
      s.detail = "does not build with the sanitizers: " + b.detail;
      out.push_back(s);
      continue;
    }
    const fs::path runDir = fs::path(b.workspace) / ("sanitize-" + c->name);
    const CaseResult r = runCase(b, *c, runDir.string(), {});
    s.detail = sanitizerReport((runDir / "stderr.txt").string());
    s.reported = !s.detail.empty();
    s.clean = !s.reported && r.outcome == Outcome::Ok;
    if (!s.reported && !s.clean)
      s.detail = "no sanitizer report, but the run ended " + toString(r.outcome) +
                 (r.detail.empty() ? "" : ": " + r.detail);
    out.push_back(s);
  }
  return out;
}

}  // namespace kfgi
