// Target configs (configs/*.yaml): everything the engine knows of a target. Unknown keys and
// wrong types are errors naming the file, the key and what was expected.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace kfgi {

struct FunctionRole {
  std::string kernel;    // the kernel this function is, or belongs to
  std::string pipeline;  // the pipeline it is timed in
};

struct TargetConfig {
  std::string path;  // the config file
  std::string name;  // target name: the default database is mutation-db/<name>.sqlite
  std::string root;  // project root, absolute
  std::vector<std::string> files;                 // files to index, relative to root
  std::map<std::string, FunctionRole> functions;  // function name -> role
};

TargetConfig loadTargetConfig(const std::string& path);

}  // namespace kfgi
