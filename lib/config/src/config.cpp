#include "kfgi/config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "kfgi/error.h"

namespace fs = std::filesystem;

namespace kfgi {

namespace {

void onlyKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed,
              const std::string& file) {
  if (!node.IsMap()) throw Error(file + ": '" + where + "' must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error(file + ": unknown key '" + (where.empty() ? "" : where + ".") + key + "' (expected one of: " + list + ")");
    }
  }
}

std::string str(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (!n || !n.IsScalar()) throw Error(file + ": '" + key + "' must be a string");
  return n.as<std::string>();
}

}  // namespace

TargetConfig loadTargetConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot open config");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not valid YAML: " + e.what());
  }
  TargetConfig c;
  c.path = path;
  onlyKeys(root, "", {"target", "root", "index"}, path);
  c.name = str(root["target"], "target", path);
  const fs::path dir = fs::absolute(path).parent_path();
  c.root = fs::weakly_canonical(dir / (root["root"] ? str(root["root"], "root", path) : std::string(".")))
               .string();
  const YAML::Node index = root["index"];
  if (!index) throw Error(path + ": missing 'index'");
  onlyKeys(index, "index", {"files", "functions"}, path);
  if (!index["files"] || !index["files"].IsSequence() || index["files"].size() == 0) {
    throw Error(path + ": 'index.files' must be a non-empty list of paths");
  }
  for (const auto& f : index["files"]) c.files.push_back(str(f, "index.files[]", path));
  if (const YAML::Node fns = index["functions"]) {
    if (!fns.IsMap()) throw Error(path + ": 'index.functions' must map function names to {kernel, pipeline}");
    for (const auto& kv : fns) {
      const std::string name = kv.first.as<std::string>();
      const std::string where = "index.functions." + name;
      onlyKeys(kv.second, where, {"kernel", "pipeline"}, path);
      FunctionRole role;
      role.kernel = kv.second["kernel"] ? str(kv.second["kernel"], where + ".kernel", path) : name;
      role.pipeline = str(kv.second["pipeline"], where + ".pipeline", path);
      c.functions[name] = role;
    }
  }
  return c;
}

}  // namespace kfgi
