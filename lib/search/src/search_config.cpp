#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "kfgi/config.h"
#include "kfgi/error.h"
#include "kfgi/search.h"
#include "kfgi/text_file.h"
#include "method.h"

namespace fs = std::filesystem;

namespace kfgi {

void checkSettings(const SearchSettings& s, const TargetConfig& target, const std::string& where) {
  auto refuse = [&](const std::string& what) { throw Error(where + ": " + what); };
  auto range = [&](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "'" << name << "' is " << v << "; it must be from " << lo << " to " << hi;
      refuse(m.str());
    }
  };
  if (!isMethod(s.method))
    refuse("unknown search method '" + s.method + "' (" + methodNames() + ")");
  range("population", s.population, 2, 100000);
  range("generations", s.generations, 1, 10000000);
  range("budget", static_cast<double>(s.budget), 0, 1e12);
  range("time_limit_s", s.timeLimitSeconds, 0, 1e9);
  range("nearest", s.nearest, 0, 1e9);
  range("parents", s.parentShare, 1e-9, 1);
  range("crossover", s.crossoverShare, 0, 1);
  range("build_slots", s.buildSlots, 1, 1024);
  range("max_edits", s.maxEdits, 0, 100000);
  range("local_min_gain", s.localMinGain, 0, 1e9);
  if (s.racePairs != 0 && !(s.racePairs >= 2 && s.racePairs <= 1000)) {
    refuse("'race_pairs' is " + std::to_string(s.racePairs) +
           "; it must be 0 (no timing during the search) or from 2 to 1000");
  }
  range("descriptor.increment", s.descriptor.increment, 1e-9, 1e9);
  range("descriptor.lower", s.descriptor.lower, -1e9, 1e9);
  range("descriptor.bins", s.descriptor.bins, 1, 1000);
  range("weights.delete", s.weights.remove, 0, 1e9);
  range("weights.insert", s.weights.insert, 0, 1e9);
  range("weights.replace", s.weights.replace, 0, 1e9);
  range("weights.literal", s.weights.literal, 0, 1e9);
  range("weights.operator", s.weights.op, 0, 1e9);
  range("weights.hot", s.weights.hot, 0, 1);
  if (s.weights.hot > 0 && target.cost != "counts") {
    refuse(
        "'weights.hot' aims draws by the reference's line costs, which only cost counts measures (" +
        target.path + " has cost " + target.cost + ")");
  }
  if (s.weights.remove + s.weights.insert + s.weights.replace <= 0)
    refuse("'weights': delete, insert and replace are all 0");
  // The pipelines statements are drawn by: index.functions', and "" for the functions it does
  // not list (whose costs count as "other").
  std::set<std::string> pipelines = {""};
  for (const auto& [function, role] : target.functions) pipelines.insert(role.pipeline);
  for (const auto& [pipeline, w] : s.weights.pipeline) {
    if (!pipelines.count(pipeline)) {
      std::string known;
      for (const auto& p : pipelines)
        known += (known.empty() ? "" : ", ") + (p.empty() ? "\"\" (functions not listed)" : p);
      refuse("'weights.pipelines' names '" + shownText(pipeline) + "', no pipeline of " +
             target.path + "'s index.functions (pipelines: " + known + ")");
    }
    range(("weights.pipelines." + pipeline).c_str(), w, 0, 1e9);
  }
  std::set<std::string> seen;
  for (const auto& name : s.trainCases) {
    if (!seen.insert(name).second) refuse("'train_cases' names '" + shownText(name) + "' twice");
  }
  for (const auto& name : s.trainCases) {
    const bool known = std::any_of(target.cases.begin(), target.cases.end(),
                                   [&](const TestCase& c) { return c.name == name; });
    if (!known) {
      std::string all;
      for (const auto& c : target.cases) all += (all.empty() ? "" : ", ") + c.name;
      refuse("train case '" + shownText(name) + "' is not a case of " + target.path +
             " (cases: " + all + ")");
    }
  }
  if (s.trainCases.empty() && casesWithRole(target, CaseRole::Train).empty())
    refuse(target.path + ": no case has role train");
}

namespace {
// sweep_kinds: a list of literal, operator, delete, condition, each once.
std::vector<std::string> sweepKindsOf(const YAML::Node& node, const std::string& path) {
  std::vector<std::string> kinds = yamlStrings(node, "sweep_kinds", path);
  if (kinds.empty())
    throw Error(
        path +
        ": 'sweep_kinds' is empty; name at least one of literal, operator, delete, condition");
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (kinds[k] != "literal" && kinds[k] != "operator" && kinds[k] != "delete" &&
        kinds[k] != "condition")
      throw Error(path + ": 'sweep_kinds' holds '" + kinds[k] +
                  "'; each must be literal, operator, delete or condition");
    if (std::find(kinds.begin(), kinds.begin() + static_cast<long>(k), kinds[k]) !=
        kinds.begin() + static_cast<long>(k))
      throw Error(path + ": 'sweep_kinds' names '" + kinds[k] + "' twice");
  }
  return kinds;
}

// The settings of one method each: local search's acceptance, the sweep's kinds and singles.
void readMethodSettings(const YAML::Node& root, const std::string& path, SearchSettings& s) {
  if (root["local_accept"]) {
    const std::string a = yamlString(root["local_accept"], "local_accept", path);
    if (a != "first" && a != "best")
      throw Error(path + ": 'local_accept' is '" + a + "'; it must be first or best");
    s.localBest = a == "best";
  }
  if (root["local_min_gain"])
    s.localMinGain = yamlNumber(root["local_min_gain"], "local_min_gain", path);
  if (root["local_accuracy"]) {
    const std::string a = yamlString(root["local_accuracy"], "local_accuracy", path);
    if (a != "incumbent" && a != "each_case")
      throw Error(path + ": 'local_accuracy' is '" + a + "'; it must be incumbent or each_case");
    s.localEachCase = a == "each_case";
  }
  if (root["sweep_kinds"]) s.sweepKinds = sweepKindsOf(root["sweep_kinds"], path);
  if (root["sweep_singles"]) {
    s.sweepSingles = yamlInteger(root["sweep_singles"], "sweep_singles", path);
    if (s.sweepSingles < 0)
      throw Error(path + ": 'sweep_singles' is " + std::to_string(s.sweepSingles) +
                  "; it must be 0 (all) or more");
  }
}

SearchConfig loadSearchConfigChecked(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "search config");
  // A target config given where a search config is asked for (it has a run command and cases):
  // the search's default settings on that target, so a first search needs no second file.
  if (root["run"] && root["cases"]) {
    SearchConfig c;
    c.targetConfig = fs::absolute(path).lexically_normal().string();
    return c;
  }
  checkKeys(root, "",
            {"target",       "method",         "population",   "generations",    "budget",
             "time_limit_s", "seed",           "descriptor",   "nearest",        "parents",
             "crossover",    "weights",        "train_cases",  "build_slots",    "race_pairs",
             "max_edits",    "cost_pipelines", "local_accept", "local_min_gain", "local_accuracy",
             "sweep_kinds",  "sweep_singles"},
            path);
  SearchConfig c;
  SearchSettings& s = c.settings;
  if (!root["target"])
    throw Error(path + ": missing 'target' (the target config, relative to this file)");
  c.targetConfig = (fs::absolute(path).parent_path() / yamlString(root["target"], "target", path))
                       .lexically_normal()
                       .string();
  if (root["method"]) {
    s.method = yamlString(root["method"], "method", path);
    if (!isMethod(s.method))
      throw Error(path + ": unknown search method '" + shownText(s.method) + "' (" + methodNames() +
                  ")");
    c.method = s.method;
  }
  if (root["population"]) s.population = yamlInt(root["population"], "population", path);
  if (root["generations"]) s.generations = yamlInt(root["generations"], "generations", path);
  if (root["budget"]) s.budget = yamlInteger(root["budget"], "budget", path);
  if (root["time_limit_s"])
    s.timeLimitSeconds = yamlNumber(root["time_limit_s"], "time_limit_s", path);
  if (root["seed"]) s.seed = yamlUnsigned(root["seed"], "seed", path);
  if (const auto d = root["descriptor"]) {
    checkKeys(d, "descriptor", {"lower", "increment", "bins"}, path);
    if (d["lower"]) s.descriptor.lower = yamlNumber(d["lower"], "descriptor.lower", path);
    if (d["increment"])
      s.descriptor.increment = yamlNumber(d["increment"], "descriptor.increment", path);
    if (d["bins"]) s.descriptor.bins = yamlInt(d["bins"], "descriptor.bins", path);
    if (s.descriptor.increment <= 0 || s.descriptor.bins < 1)
      throw Error(path + ": descriptor needs increment > 0 and bins >= 1");
  }
  if (root["nearest"]) s.nearest = yamlInt(root["nearest"], "nearest", path);
  if (root["parents"]) s.parentShare = yamlNumber(root["parents"], "parents", path);
  if (root["crossover"]) s.crossoverShare = yamlNumber(root["crossover"], "crossover", path);
  if (const auto w = root["weights"]) {
    checkKeys(w, "weights",
              {"delete", "insert", "replace", "literal", "operator", "hot", "pipelines"}, path);
    if (w["delete"]) s.weights.remove = yamlNumber(w["delete"], "weights.delete", path);
    if (w["insert"]) s.weights.insert = yamlNumber(w["insert"], "weights.insert", path);
    if (w["replace"]) s.weights.replace = yamlNumber(w["replace"], "weights.replace", path);
    if (w["literal"]) s.weights.literal = yamlNumber(w["literal"], "weights.literal", path);
    if (w["operator"]) s.weights.op = yamlNumber(w["operator"], "weights.operator", path);
    if (w["hot"]) s.weights.hot = yamlNumber(w["hot"], "weights.hot", path);
    if (w["pipelines"]) s.weights.pipeline = yamlNumbers(w["pipelines"], "weights.pipelines", path);
  }
  if (root["train_cases"]) {
    s.trainCases = yamlStrings(root["train_cases"], "train_cases", path);
    for (const auto& name : s.trainCases) checkName(name, "train_cases[]", path);
  }
  if (root["build_slots"]) s.buildSlots = yamlInt(root["build_slots"], "build_slots", path);
  if (root["race_pairs"]) s.racePairs = yamlInt(root["race_pairs"], "race_pairs", path);
  if (root["max_edits"]) s.maxEdits = yamlInt(root["max_edits"], "max_edits", path);
  if (root["cost_pipelines"])
    s.costPipelines = yamlStrings(root["cost_pipelines"], "cost_pipelines", path);
  readMethodSettings(root, path, s);
  return c;
}
}  // namespace

SearchConfig loadSearchConfig(const std::string& path) {
  // Any YAML surprise the checks do not name (a key that is a list, say) still names the file.
  try {
    return loadSearchConfigChecked(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": " + e.msg);
  }
}

}  // namespace kfgi
