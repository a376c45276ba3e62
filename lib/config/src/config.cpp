#include "kfgi/config.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "kfgi/error.h"
#include "kfgi/names.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;

namespace kfgi {

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxConfigBytes) {
    throw Error(path + ": " + std::to_string(bytes) + " bytes; a " + what + " may hold at most " +
                std::to_string(kMaxConfigBytes) + " (1 MiB)");
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot open " + what);
  } catch (const YAML::DeepRecursion& e) {
    throw Error(path + ": nested deeper than " + std::to_string(e.depth()) + " levels at line " +
                std::to_string(e.mark.line + 1) + "; a " + what + " may nest at most " +
                std::to_string(e.depth()) + " (lists and maps within each other)");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not valid YAML: " + e.what());
  }
}

std::string yamlString(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (!n) throw Error(file + ": missing '" + key + "' (a string)");
  if (!n.IsScalar()) throw Error(file + ": '" + key + "' must be a string");
  return n.as<std::string>();
}

std::string yamlName(const YAML::Node& n, const std::string& key, const std::string& file) {
  std::string name = yamlString(n, key, file);
  checkName(name, key, file);
  return name;
}

void checkName(const std::string& name, const std::string& key, const std::string& file) {
  if (name.size() > kMaxNameBytes)
    throw Error(file + ": '" + key + "' is " + std::to_string(name.size()) +
                " bytes long; a name may hold at most " + std::to_string(kMaxNameBytes) + " (" +
                shownText(name, 40) + ")");
  if (std::any_of(name.begin(), name.end(),
                  [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F; }))
    throw Error(file + ": '" + key + "' holds a control character ('" + shownText(name) + "')");
}

std::vector<std::string> yamlStrings(const YAML::Node& n, const std::string& key,
                                     const std::string& file) {
  if (!n.IsSequence()) throw Error(file + ": '" + key + "' must be a list of strings");
  std::vector<std::string> out;
  for (const auto& x : n) out.push_back(yamlString(x, key + "[]", file));
  return out;
}

double yamlNumber(const YAML::Node& n, const std::string& key, const std::string& file) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(file + ": '" + key + "' must be a number");
  }
  if (!std::isfinite(v))
    throw Error(file + ": '" + key + "' is " + shownText(n.as<std::string>()) +
                "; it must be a finite number");
  return v;
}

long long yamlInteger(const YAML::Node& n, const std::string& key, const std::string& file) {
  try {
    return n.as<long long>();
  } catch (const YAML::Exception&) {
    throw Error(file + ": '" + key + "' must be a whole number");
  }
}

int yamlInt(const YAML::Node& n, const std::string& key, const std::string& file) {
  const long long v = yamlInteger(n, key, file);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw Error(file + ": '" + key + "' is " + std::to_string(v) + ", out of range");
  return static_cast<int>(v);
}

std::uint64_t yamlUnsigned(const YAML::Node& n, const std::string& key, const std::string& file) {
  try {
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    throw Error(file + ": '" + key + "' must be a whole number of 0 or more");
  }
}

std::map<std::string, double> yamlNumbers(const YAML::Node& n, const std::string& key,
                                          const std::string& file) {
  if (!n.IsMap()) throw Error(file + ": '" + key + "' must map names to numbers");
  std::map<std::string, double> out;
  for (const auto& kv : n) {
    const std::string name = yamlName(kv.first, key + " (a name)", file);
    out[name] = yamlNumber(kv.second, key + "." + name, file);
  }
  return out;
}

void checkKeys(const YAML::Node& node, const std::string& where,
               const std::set<std::string>& allowed, const std::string& file) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const std::string what = where.empty() ? std::string("the file") : "'" + where + "'";
  if (!node || node.IsNull())
    throw Error(file + ": " + what + " is empty; expected a mapping with the keys " + list);
  if (!node.IsMap()) throw Error(file + ": " + what + " must be a mapping (keys: " + list + ")");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw Error(file + ": " + what + " has a key that is not a plain name");
    const std::string key = kv.first.as<std::string>();
    const std::string full = (where.empty() ? "" : where + ".") + key;
    if (!allowed.count(key))
      throw Error(file + ": unknown key '" + full + "' (expected one of: " + list + ")");
    if (!seen.insert(key).second) throw Error(file + ": key '" + full + "' is given twice");
  }
}

FunctionRole roleOf(const std::map<std::string, FunctionRole>& functions, std::string qualified) {
  const std::string anon = "(anonymous namespace)::";
  for (std::size_t p; (p = qualified.find(anon)) != std::string::npos;)
    qualified.erase(p, anon.size());
  std::string name = qualified;
  while (true) {
    const auto it = functions.find(name);
    if (it != functions.end()) return it->second;
    const auto p = name.find("::");
    if (p == std::string::npos) return {};
    name = name.substr(p + 2);
  }
}

bool isHeader(const std::string& path) {
  static const std::set<std::string> kHeaders = {".h",   ".hh",  ".hpp", ".hxx",
                                                 ".inl", ".ipp", ".tcc"};
  return kHeaders.count(fs::path(path).extension().string()) > 0;
}

std::string expand(const std::string& text, const std::map<std::string, std::string>& vars) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '{') {
      const std::size_t close = text.find('}', i);
      if (close != std::string::npos) {
        const auto it = vars.find(text.substr(i + 1, close - i - 1));
        if (it != vars.end()) {
          out += it->second;
          i = close + 1;
          continue;
        }
      }
    }
    out += text[i++];
  }
  return out;
}

namespace {

const std::array<std::string, 5>& roleWords() {
  static const std::array<std::string, 5> words = {"train", "test", "full", "screen", "validation"};
  return words;
}

// The {name} placeholders left in a command once root and build are expanded must be ones the
// command is given: a misspelt one would reach the program as it is.
void checkPlaceholders(const std::vector<std::string>& words, const std::set<std::string>& known,
                       const std::string& key, const std::string& path) {
  for (const auto& w : words) {
    for (std::size_t open = w.find('{'); open != std::string::npos; open = w.find('{', open + 1)) {
      const std::size_t close = w.find('}', open);
      if (close == std::string::npos) break;
      const std::string name = w.substr(open + 1, close - open - 1);
      const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
        return std::islower(static_cast<unsigned char>(ch)) || ch == '_';
      });
      if (word && !known.count(name)) {
        std::string all;
        for (const auto& k : known) all += (all.empty() ? "{" : ", {") + k + "}";
        throw Error(path + ": '" + key + "': unknown placeholder {" + name +
                    "} (known here: " + all + ", {root}, {build})");
      }
    }
  }
}

// Reads a target config section by section; every message names the file and the key.
class TargetConfigReader {
 public:
  explicit TargetConfigReader(std::string file, const std::string& placedAt = "")
      : path(std::move(file)), placed(placedAt.empty() ? path : placedAt) {}
  TargetConfig read() {
    load();
    readIndex();
    readBuild();
    readCases();
    readMetrics();
    readObjectives();
    readValid();
    readLimits();
    readRender();
    readEvaluation();
    readValidation();
    return c;
  }

 private:
  std::vector<std::string> expandAll(std::vector<std::string> v) const {
    for (auto& x : v) x = expand(x, vars);
    return v;
  }

  // the file, target, root and build folder
  void load() {
    root = loadYamlFile(path, "config");
    c.path = path;
    checkKeys(root, "",
              {"target", "root", "build_dir", "index", "build", "run", "check", "output", "cases",
               "metrics", "objectives", "valid", "limits", "evaluation", "render", "validation"},
              path);
    c.name = yamlName(root["target"], "target", path);
    const fs::path dir = fs::absolute(placed).parent_path();
    c.root = fs::weakly_canonical(
                 dir / (root["root"] ? yamlString(root["root"], "root", path) : std::string(".")))
                 .string();
    c.buildDir =
        fs::weakly_canonical(fs::path(c.root) /
                             (root["build_dir"] ? yamlString(root["build_dir"], "build_dir", path)
                                                : std::string("build")))
            .string();
    vars = {{"root", c.root}, {"build", c.buildDir}};
  }

  // index: the files to mutate and the functions' kernels and pipelines
  void readIndex() {
    const YAML::Node index = root["index"];
    if (!index) throw Error(path + ": missing 'index'");
    checkKeys(index, "index", {"files", "functions"}, path);
    if (!index["files"] || !index["files"].IsSequence() || index["files"].size() == 0) {
      throw Error(path + ": 'index.files' must be a non-empty list of paths");
    }
    for (const auto& f : index["files"]) c.files.push_back(yamlString(f, "index.files[]", path));
    if (const YAML::Node fns = index["functions"]) {
      if (!fns.IsMap())
        throw Error(path + ": 'index.functions' must map function names to {kernel, pipeline}");
      for (const auto& kv : fns) {
        const std::string name = yamlName(kv.first, "index.functions (a function's name)", path);
        const std::string where = "index.functions." + name;
        checkKeys(kv.second, where, {"kernel", "pipeline"}, path);
        FunctionRole role;
        role.kernel =
            kv.second["kernel"] ? yamlString(kv.second["kernel"], where + ".kernel", path) : name;
        role.pipeline = yamlName(kv.second["pipeline"], where + ".pipeline", path);
        c.functions[name] = role;
      }
    }
  }

  // build, run and check: the commands
  void readBuild() {
    if (const YAML::Node b = root["build"]) {
      checkKeys(b, "build", {"compile", "link", "prebuilt"}, path);
      if (!b["compile"] || !b["link"])
        throw Error(path + ": 'build' needs 'compile' and 'link' command lists");
      c.compile = expandAll(yamlStrings(b["compile"], "build.compile", path));
      c.link = expandAll(yamlStrings(b["link"], "build.link", path));
      if (b["prebuilt"]) c.prebuilt = expandAll(yamlStrings(b["prebuilt"], "build.prebuilt", path));
    }
    if (root["run"]) c.run = expandAll(yamlStrings(root["run"], "run", path));
    if (root["check"]) {
      c.check = expandAll(yamlStrings(root["check"], "check", path));
      if (c.check.empty()) throw Error(path + ": 'check' is an empty command");
    }
    if (root["output"]) {
      c.output = yamlString(root["output"], "output", path);
      const fs::path o(c.output);
      if (c.output.empty() || o.is_absolute() || o.lexically_normal().string().rfind("..", 0) == 0)
        throw Error(path + ": 'output' '" + c.output +
                    "': a file the program writes, relative to the folder it runs in");
      if (c.check.empty())
        throw Error(path + ": 'output' names what the check compares: give a 'check' too");
    }
    if (c.hasEvaluation() && c.run.empty())
      throw Error(path + ": 'build' is given but no 'run' command");
    checkPlaceholders(c.compile, {"source", "object"}, "build.compile", path);
    checkPlaceholders(c.link, {"object", "objects", "binary"}, "build.link", path);
    for (const auto& w : c.run) {
      if (w.find("{untracked_limit}") != std::string::npos)
        throw Error(path +
                    ": 'run': {untracked_limit} is gone; {valid_limit} is the bound of the "
                    "'valid' rule (valid: {metric: A/B, at_least: X})");
    }
    checkPlaceholders(c.run, {"binary", "input", "metrics", "valid_limit", "args"}, "run", path);
    checkPlaceholders(c.check, {"output", "expected"}, "check", path);
  }

  // cases: name, role, input, args, prepare
  void readCases() {
    if (const YAML::Node cases = root["cases"]) {
      if (!cases.IsSequence()) throw Error(path + ": 'cases' must be a list");
      for (const auto& n : cases) {
        checkKeys(n, "cases[]", {"name", "role", "input", "args", "prepare"}, path);
        TestCase t;
        t.name = yamlName(n["name"], "cases[].name", path);
        if (n["role"]) {
          const std::string word = yamlString(n["role"], "cases[].role", path);
          const auto role = enumOf<CaseRole>(roleWords(), word);
          if (!role) {
            throw Error(path + ": case '" + t.name + "': role must be " + wordList(roleWords()) +
                        ", not '" + word + "'");
          }
          t.role = *role;
        }
        // (No input: a program that reads none; then the run must not ask for {input}.)
        if (n["input"]) {
          t.input = expand(yamlString(n["input"], "cases[].input", path), vars);
          if (t.input.empty()) throw Error(path + ": case '" + t.name + "': 'input' is empty");
        } else if (std::any_of(c.run.begin(), c.run.end(), [](const std::string& w) {
                     return w.find("{input}") != std::string::npos;
                   })) {
          throw Error(path + ": case '" + t.name +
                      "' has no 'input', but 'run' passes {input} (give one, or drop {input})");
        }
        if (n["args"]) t.args = expandAll(yamlStrings(n["args"], "cases[].args", path));
        if (n["prepare"]) {
          if (t.input.empty())
            throw Error(path + ": case '" + t.name + "': 'prepare' makes the input: give 'input'");
          auto caseVars = vars;
          caseVars["input"] = t.input;
          for (const auto& x : yamlStrings(n["prepare"], "cases[].prepare", path))
            t.prepare.push_back(expand(x, caseVars));
        }
        for (const auto& other : c.cases) {
          if (other.name == t.name) throw Error(path + ": two cases are named '" + t.name + "'");
        }
        c.cases.push_back(t);
      }
    }
  }

  // metrics: where the program's metrics JSON keeps each figure, or none
  void readMetrics() {
    if (const YAML::Node m = root["metrics"]; m && m.IsScalar()) {
      if (m.as<std::string>() != "none")
        throw Error(path + ": metrics: expected a map of JSON paths, or none");
      c.metrics.fromProgram = false;
    } else if (m) {
      // (The two counts of configs from before 2026-12-18 are unknown keys here, like any
      // other; docs/targets.md says how a `valid` rule says the same.)
      checkKeys(m, "metrics", {"accuracy", "pipelines", "computation"}, path);
      if (m["accuracy"]) c.metrics.accuracy = yamlString(m["accuracy"], "metrics.accuracy", path);
      if (m["pipelines"])
        c.metrics.pipelines = yamlString(m["pipelines"], "metrics.pipelines", path);
      for (const char* key : {"accuracy", "pipelines"}) {
        if (m[key] && m[key].as<std::string>().empty())
          throw Error(path + ": metrics." + key + " is empty (a dotted path in the metrics JSON)");
      }
      if (const YAML::Node comp = m["computation"]) {
        if (!comp.IsSequence())
          throw Error(path + ": metrics.computation: expected a list of pipeline names");
        for (const auto& n : comp) {
          const std::string name = yamlString(n, "metrics.computation", path);
          if (std::find(c.metrics.computation.begin(), c.metrics.computation.end(), name) !=
              c.metrics.computation.end()) {
            throw Error(path + ": metrics.computation: '" + name + "' is listed twice");
          }
          c.metrics.computation.push_back(name);
        }
      }
    }
  }

  // objectives: the cost and the accuracy, their names and directions
  void readObjectives() {
    bool accuracyGiven = false;
    if (const YAML::Node m = root["metrics"]; m && m.IsMap() && m["accuracy"]) accuracyGiven = true;
    c.accuracyObjective.metric = c.metrics.fromProgram ? c.metrics.accuracy : "check";
    c.costObjective.metric = c.metrics.fromProgram ? c.metrics.pipelines : "pipelines";
    if (const YAML::Node o = root["objectives"]) {
      if (!o.IsSequence() || o.size() != 2) {
        throw Error(
            path +
            ": 'objectives' must list two: the cost (metric: the pipelines) and the accuracy");
      }
      Objective* slots[] = {&c.costObjective, &c.accuracyObjective};
      for (std::size_t i = 0; i < 2; ++i) {
        const std::string where = "objectives[" + std::to_string(i) + "]";
        checkKeys(o[i], where, {"name", "metric", "better"}, path);
        Objective& obj = *slots[i];
        obj.name = yamlString(o[i]["name"], where + ".name", path);
        if (obj.name.empty() ||
            obj.name.find_first_not_of(
                "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") !=
                std::string::npos) {
          throw Error(path + ": " + where + ".name '" + obj.name +
                      "': use letters, digits, _ and - only (it names CSV columns)");
        }
        obj.metric = yamlString(o[i]["metric"], where + ".metric", path);
        if (obj.metric.empty())
          throw Error(path + ": " + where + ".metric is empty (a dotted path in the metrics JSON)");
        const std::string better =
            o[i]["better"] ? yamlString(o[i]["better"], where + ".better", path) : "lower";
        if (better != "lower" && better != "higher") {
          throw Error(path + ": " + where + ".better is '" + better +
                      "'; it must be lower or higher");
        }
        obj.higherIsBetter = better == "higher";
      }
      if (c.costObjective.name == c.accuracyObjective.name)
        throw Error(path + ": the two objectives are both named '" + c.costObjective.name + "'");
      if (c.costObjective.higherIsBetter)
        throw Error(path + ": objectives[0] is the cost: better: lower");
      if (!c.metrics.fromProgram && c.costObjective.metric != "pipelines") {
        throw Error(
            path +
            ": objectives[0].metric must be pipelines with metrics: none (the engine measures the cost)");
      }
      c.metrics.pipelines = c.costObjective.metric;
      if (c.accuracyObjective.metric == "check") {
        if (c.check.empty())
          throw Error(path + ": objectives[1].metric is check, but there is no 'check' command");
      } else if (!c.metrics.fromProgram) {
        throw Error(
            path +
            ": objectives[1].metric must be check with metrics: none (there is no metrics JSON)");
      } else if (accuracyGiven && c.accuracyObjective.metric != c.metrics.accuracy) {
        throw Error(path + ": the accuracy is named twice: objectives[1].metric '" +
                    c.accuracyObjective.metric + "' and metrics.accuracy '" + c.metrics.accuracy +
                    "' (keep one)");
      } else {
        c.metrics.accuracy = c.accuracyObjective.metric;
      }
    }
  }

  // valid: the bound a run must keep to count
  void readValid() {
    if (const YAML::Node v = root["valid"]) {
      checkKeys(v, "valid", {"metric", "at_least", "at_most"}, path);
      if (!c.metrics.fromProgram)
        throw Error(path + ": 'valid' needs a metrics JSON (metrics: none has none)");
      const std::string metric = yamlString(v["metric"], "valid.metric", path);
      const std::size_t slash = metric.find('/');
      c.valid.numerator = metric.substr(0, slash);
      if (slash != std::string::npos) c.valid.denominator = metric.substr(slash + 1);
      if (c.valid.numerator.empty() ||
          (slash != std::string::npos && c.valid.denominator.empty()) ||
          c.valid.denominator.find('/') != std::string::npos) {
        throw Error(path + ": valid.metric '" + metric + "': expected a JSON path, or two as A/B");
      }
      if (v["at_least"] && v["at_most"])
        throw Error(path + ": 'valid' takes one of at_least and at_most, not both");
      if (!v["at_least"] && !v["at_most"])
        throw Error(path + ": 'valid' needs one of at_least and at_most");
      c.valid.atLeast = static_cast<bool>(v["at_least"]);
      const char* key = c.valid.atLeast ? "valid.at_least" : "valid.at_most";
      c.valid.bound = yamlNumber(v[c.valid.atLeast ? "at_least" : "at_most"], key, path);
      if (!std::isfinite(c.valid.bound))
        throw Error(path + ": '" + key + "' must be a finite number");
    }
    const bool limitUsed = std::any_of(c.run.begin(), c.run.end(), [](const std::string& w) {
      return w.find("{valid_limit}") != std::string::npos;
    });
    if (limitUsed && !c.valid.given())
      throw Error(path +
                  ": 'run' passes {valid_limit}, the bound of the 'valid' rule, but there "
                  "is no 'valid' rule");
    if (c.hasEvaluation() && c.metrics.fromProgram && c.accuracyObjective.metric.empty())
      throw Error(path +
                  ": no accuracy: name where the metrics JSON keeps it (metrics.accuracy, "
                  "a dotted path, or objectives[1].metric)");
  }

  // limits: the sandbox's
  void readLimits() {
    if (const YAML::Node l = root["limits"]) {
      checkKeys(l, "limits",
                {"timeout_factor", "timeout_margin_s", "first_timeout_s", "address_space_mb",
                 "cpu_s", "file_size_mb", "output_kb", "processes"},
                path);
      auto num = [&](const char* key, auto& field) {
        if (l[key])
          field = static_cast<std::decay_t<decltype(field)>>(
              yamlNumber(l[key], std::string("limits.") + key, path));
      };
      num("timeout_factor", c.limits.timeoutFactor);
      num("timeout_margin_s", c.limits.timeoutMarginSeconds);
      num("first_timeout_s", c.limits.firstTimeoutSeconds);
      num("address_space_mb", c.limits.addressSpaceMb);
      num("cpu_s", c.limits.cpuSeconds);
      num("file_size_mb", c.limits.fileSizeMb);
      num("output_kb", c.limits.outputKb);
      num("processes", c.limits.processes);
    }
  }

  // the work folder's default, and render: the picture of a run
  void readRender() {
    c.workdir = (fs::path(c.buildDir) / "kfgi-work").string();
    if (const YAML::Node r = root["render"]) {
      checkKeys(r, "render", {"args", "image", "title"}, path);
      c.renderArgs = expandAll(yamlStrings(r["args"], "render.args", path));
      c.renderImage = yamlString(r["image"], "render.image", path);
      if (r["title"]) c.renderTitle = yamlString(r["title"], "render.title", path);
      if (std::count(c.renderImage.begin(), c.renderImage.end(), '*') > 1 ||
          c.renderImage.find('/') != std::string::npos) {
        throw Error(path + ": 'render.image' must be a file name with at most one *");
      }
    }
  }

  // evaluation.instruction_weights: {memory: M, divide: D}, each a positive number.
  void readInstructionWeights(const YAML::Node& w) {
    const std::string where = "evaluation.instruction_weights";
    if (c.cost != "counts")
      throw Error(path + ": '" + where + "' weighs counted instructions; it needs 'cost: counts'");
    if (!w.IsMap())
      throw Error(path + ": '" + where + "' must be a mapping {memory: M, divide: D}");
    checkKeys(w, where, {"memory", "divide"}, path);
    auto weight = [&](const char* key, double& out) {
      if (!w[key]) return;
      out = yamlNumber(w[key], where + "." + key, path);
      if (!(out > 0) || !std::isfinite(out))
        throw Error(path + ": '" + where + "." + key + "' is " + w[key].as<std::string>() +
                    "; it must be a positive number");
    };
    weight("memory", c.instructionWeights.memory);
    weight("divide", c.instructionWeights.divide);
  }

  // evaluation.memory: {simulate: every_run | reference | none, calibration_args: [...],
  // miss_weights: {d1: W, ll: W}, valgrind: [...]}
  void readMemory(const YAML::Node& m) {
    const std::string where = "evaluation.memory";
    if (c.cost != "counts")
      throw Error(path + ": '" + where + "' adds to counted instructions; it needs 'cost: counts'");
    if (!m.IsMap())
      throw Error(path + ": '" + where +
                  "' must be a mapping {simulate: every_run, miss_weights: {d1: W, ll: W}}");
    checkKeys(m, where, {"simulate", "miss_weights", "valgrind", "calibration_args"}, path);
    const std::string simulate =
        m["simulate"] ? yamlString(m["simulate"], where + ".simulate", path) : "every_run";
    using S = TargetConfig::Memory::Simulate;
    if (simulate == "every_run")
      c.memory.simulate = S::EveryRun;
    else if (simulate == "reference")
      c.memory.simulate = S::Reference;
    else if (simulate != "none")
      throw Error(path + ": '" + where + ".simulate' is '" + shownText(simulate) +
                  "'; it must be every_run, reference or none");
    if (m["calibration_args"]) {
      if (!c.memory.calibrated())
        throw Error(path + ": '" + where +
                    ".calibration_args' shorten the reference's simulation; they need 'simulate: "
                    "reference'");
      c.memory.calibrationArgs =
          yamlStrings(m["calibration_args"], where + ".calibration_args", path);
    }
    if (const YAML::Node w = m["miss_weights"]) readMissWeights(w, where + ".miss_weights");
    if (m["valgrind"]) c.memory.valgrind = yamlStrings(m["valgrind"], where + ".valgrind", path);
    if (c.memory.valgrind.empty())
      throw Error(path + ": '" + where + ".valgrind' must name a program");
  }

  void readMissWeights(const YAML::Node& w, const std::string& where) {
    if (!w.IsMap()) throw Error(path + ": '" + where + "' must be a mapping {d1: W, ll: W}");
    checkKeys(w, where, {"d1", "ll"}, path);
    auto weight = [&](const char* key, double& out) {
      if (!w[key]) return;
      const std::string name = where + "." + key;
      out = yamlNumber(w[key], name, path);
      if (!(out >= 0) || !std::isfinite(out))
        throw Error(path + ": '" + name + "' is " + w[key].as<std::string>() +
                    "; it must be a number of instructions, 0 or more");
    };
    weight("d1", c.memory.d1Miss);
    weight("ll", c.memory.llMiss);
  }

  // validation: how far a variant's accuracy may fall on a validation case
  void readValidation() {
    const YAML::Node v = root["validation"];
    if (!v) return;
    if (!v.IsMap()) throw Error(path + ": 'validation' must be a mapping {accuracy_tolerance: P}");
    checkKeys(v, "validation", {"accuracy_tolerance"}, path);
    if (v["accuracy_tolerance"]) {
      c.validationTolerance =
          yamlNumber(v["accuracy_tolerance"], "validation.accuracy_tolerance", path);
      if (c.validationTolerance < 0 || c.validationTolerance > 100)
        throw Error(path + ": 'validation.accuracy_tolerance' is " +
                    std::to_string(c.validationTolerance) + "; it must be from 0 to 100 (%)");
    }
  }

  // evaluation: the cost, reference runs, work folder
  void readEvaluation() {
    if (const YAML::Node e = root["evaluation"]) {
      if (e["untracked_limit"])
        throw Error(path +
                    ": evaluation.untracked_limit is gone: say when a run counts with 'valid' (a "
                    "limit L on the share that failed is valid: {metric: SUCCEEDED/ALL, "
                    "at_least: 1 - L})");
      checkKeys(e, "evaluation",
                {"workdir", "reference_repeats", "reference_every", "cost", "gcov",
                 "instruction_weights", "memory"},
                path);
      if (e["cost"]) c.cost = yamlString(e["cost"], "evaluation.cost", path);
      if (c.cost != "metrics" && c.cost != "counts") {
        throw Error(path + ": 'evaluation.cost' is '" + c.cost + "'; it must be metrics or counts");
      }
      if (const YAML::Node w = e["instruction_weights"]) readInstructionWeights(w);
      if (const YAML::Node m = e["memory"]) readMemory(m);
      if (e["gcov"]) c.gcov = yamlStrings(e["gcov"], "evaluation.gcov", path);
      if (c.gcov.empty()) throw Error(path + ": 'evaluation.gcov' must name a program");
      if (e["workdir"])
        c.workdir =
            fs::weakly_canonical(fs::path(c.root) /
                                 expand(yamlString(e["workdir"], "evaluation.workdir", path), vars))
                .string();
      if (e["reference_repeats"])
        c.referenceRepeats = static_cast<int>(
            yamlNumber(e["reference_repeats"], "evaluation.reference_repeats", path));
      if (e["reference_every"])
        c.referenceEvery =
            static_cast<int>(yamlNumber(e["reference_every"], "evaluation.reference_every", path));
      if (c.referenceRepeats < 1)
        throw Error(path + ": 'evaluation.reference_repeats' must be at least 1");
    }
  }

  const std::string path, placed;
  YAML::Node root;
  TargetConfig c;
  std::map<std::string, std::string> vars;  // {root} and {build}
};

TargetConfig loadTargetConfigChecked(const std::string& path, const std::string& placedAt) {
  return TargetConfigReader(path, placedAt).read();
}
}  // namespace

TargetConfig loadTargetConfig(const std::string& path, const std::string& placedAt) {
  // Any YAML surprise the checks do not name (a key that is a list, say) still names the file.
  try {
    return loadTargetConfigChecked(path, placedAt);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": " + e.msg);
  }
}

std::string Objective::column() const {
  std::string c = name;
  for (char& ch : c) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return c + "_gain";
}

const std::string& toString(CaseRole role) { return wordOf(roleWords(), role); }

std::vector<std::string> casesWithRole(const TargetConfig& config, CaseRole role) {
  std::vector<std::string> out;
  for (const auto& c : config.cases) {
    if (c.role == role) out.push_back(c.name);
  }
  return out;
}

const TestCase* findCase(const TargetConfig& config, const std::string& name) {
  for (const auto& c : config.cases) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::string TargetConfig::pictureExtension() const {
  const auto extOf = [](const std::string& name) {
    std::string e = fs::path(name).extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char ch) { return std::tolower(ch); });
    return e;
  };
  if (!renderArgs.empty()) return extOf(renderImage);
  const std::string e = extOf(output);
  return e == ".png" || e == ".ppm" ? e : "";
}

}  // namespace kfgi
