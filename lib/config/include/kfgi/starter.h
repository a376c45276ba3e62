#pragma once
// A starter target config for a program, from its build's compile database and link command
// (what kf-init writes): the compile command of the files to mutate, the link of the program
// with the rest prebuilt, a run command and the cases. The user then names kernels and
// pipelines (index.functions) and checks the run command against the runner's options.
#include <string>
#include <utility>
#include <vector>

namespace kfgi {

struct StarterOptions {
  std::string name;                // the target's name
  std::string root;                // the project folder (absolute)
  std::string buildDir;            // holds compile_commands.json (absolute)
  std::string configPath;          // where the config will be written (root is made relative to it)
  std::vector<std::string> files;  // the files to mutate, relative to the root or absolute
  std::string program;             // the build-system target that links the program
  std::string link;        // the link command, when not found from the build (run in buildDir)
  std::string run;         // the run command, placeholders allowed
  bool noMetrics = false;  // the program writes no metrics JSON (`metrics: none`)
  std::string accuracy = "accuracy";  // where its metrics JSON keeps the accuracy (dotted path)
  std::string output;  // the file the program writes its result to (`output:`), or empty
  std::string check;   // a check command comparing {output} with {expected}, or empty
  std::vector<std::pair<std::string, std::string>> trainCases, testCases;  // name, input
};

// The config's YAML text. Throws kfgi::Error naming the input at fault: a file the compile
// database does not build, a program whose link command cannot be found, a link that does not
// use a mutated file's object, no training case.
std::string starterConfig(const StarterOptions& options);

// Splits a shell command line into words ('...', "..." and backslash escapes as sh reads them).
std::vector<std::string> splitCommand(const std::string& command);

}  // namespace kfgi
