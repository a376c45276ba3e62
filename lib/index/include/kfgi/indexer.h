// kf-index's engine: a Clang LibTooling pass that indexes every statement of the target's
// function bodies, with exact byte ranges and scope facts. The only code that includes Clang.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "kfgi/config.h"
#include "kfgi/index_model.h"

namespace kfgi {

struct IndexOptions {
  std::vector<std::string> paths;  // files, or folders (= the compile database's files under them)
  std::string buildDir;            // holds compile_commands.json; "" = none (flags from extraArgs)
  std::vector<std::string> extraArgs;  // after `--`
  std::string projectRoot;             // stored paths are relative to it
  std::string targetName;
  std::map<std::string, FunctionRole> functions;  // qualified or simple name -> role
  // Every name of `functions` must be a function the paths define (a misspelt name is an
  // error): true when the paths are the config's whole index.files, not a part of them.
  bool allFunctionsDefined = false;
  bool keepGoing = false;  // skip files that do not parse instead of failing
  int jobs = 0;            // files parsed at once; 0 = one per core
};

struct IndexReport {
  Index index;  // index.skipped: what could not be indexed, and why
  int filesIndexed = 0;
};

// Clang's diagnostics of files that do not parse go to stderr. Throws kfgi::Error naming the
// files when one does not parse (unless keepGoing) or when none could be indexed.
IndexReport indexSources(const IndexOptions& options);

}  // namespace kfgi
