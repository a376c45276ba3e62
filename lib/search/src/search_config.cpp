#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "kfgi/error.h"
#include "kfgi/search.h"

namespace fs = std::filesystem;

namespace kfgi {

namespace {
void onlyKeys(const YAML::Node& n, const std::string& where, const std::set<std::string>& allowed, const std::string& file) {
  if (!n.IsMap()) throw Error(file + ": '" + where + "' must be a mapping");
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) throw Error(file + ": unknown key '" + (where.empty() ? "" : where + ".") + key + "'");
  }
}
template <class T>
T get(const YAML::Node& n, const std::string& key, const std::string& file) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(file + ": '" + key + "' has the wrong type");
  }
}
}  // namespace

SearchConfig loadSearchConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot open search config");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not valid YAML: " + e.what());
  }
  onlyKeys(root, "", {"target", "method", "population", "generations", "budget", "time_limit_s", "seed", "descriptor",
                      "nearest", "parents", "crossover", "weights", "train_cases", "build_slots"}, path);
  SearchConfig c;
  SearchSettings& s = c.settings;
  if (!root["target"]) throw Error(path + ": missing 'target' (the target config, relative to this file)");
  c.targetConfig = (fs::absolute(path).parent_path() / get<std::string>(root["target"], "target", path)).lexically_normal().string();
  if (root["method"]) s.method = get<std::string>(root["method"], "method", path);
  if (root["population"]) s.population = get<int>(root["population"], "population", path);
  if (root["generations"]) s.generations = get<int>(root["generations"], "generations", path);
  if (root["budget"]) s.budget = get<long>(root["budget"], "budget", path);
  if (root["time_limit_s"]) s.timeLimitSeconds = get<double>(root["time_limit_s"], "time_limit_s", path);
  if (root["seed"]) s.seed = get<std::uint64_t>(root["seed"], "seed", path);
  if (const auto d = root["descriptor"]) {
    onlyKeys(d, "descriptor", {"lower", "increment", "bins"}, path);
    if (d["lower"]) s.descriptor.lower = get<double>(d["lower"], "descriptor.lower", path);
    if (d["increment"]) s.descriptor.increment = get<double>(d["increment"], "descriptor.increment", path);
    if (d["bins"]) s.descriptor.bins = get<int>(d["bins"], "descriptor.bins", path);
    if (s.descriptor.increment <= 0 || s.descriptor.bins < 1) throw Error(path + ": descriptor needs increment > 0 and bins >= 1");
  }
  if (root["nearest"]) s.nearest = get<int>(root["nearest"], "nearest", path);
  if (root["parents"]) s.parentShare = get<double>(root["parents"], "parents", path);
  if (root["crossover"]) s.crossoverShare = get<double>(root["crossover"], "crossover", path);
  if (const auto w = root["weights"]) {
    onlyKeys(w, "weights", {"delete", "insert", "replace", "pipelines"}, path);
    if (w["delete"]) s.weights.remove = get<double>(w["delete"], "weights.delete", path);
    if (w["insert"]) s.weights.insert = get<double>(w["insert"], "weights.insert", path);
    if (w["replace"]) s.weights.replace = get<double>(w["replace"], "weights.replace", path);
    if (w["pipelines"]) s.weights.pipeline = get<std::map<std::string, double>>(w["pipelines"], "weights.pipelines", path);
  }
  if (root["train_cases"]) s.trainCases = get<std::vector<std::string>>(root["train_cases"], "train_cases", path);
  if (root["build_slots"]) s.buildSlots = get<int>(root["build_slots"], "build_slots", path);
  return c;
}

}  // namespace kfgi
