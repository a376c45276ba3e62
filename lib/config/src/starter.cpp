#include "kfgi/starter.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "kfgi/config.h"
#include "kfgi/error.h"
#include "kfgi/shell.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

std::vector<std::string> splitCommand(const std::string& c) {
  std::vector<std::string> words;
  std::string w;
  bool inWord = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const char ch = c[i];
    if (ch == '\'') {
      const std::size_t end = c.find('\'', i + 1);
      if (end == std::string::npos) throw Error("unterminated ' in the command: " + c);
      w += c.substr(i + 1, end - i - 1);
      i = end;
      inWord = true;
    } else if (ch == '"') {
      for (++i; i < c.size() && c[i] != '"'; ++i) {
        if (c[i] == '\\' && i + 1 < c.size() && std::strchr("\"\\$`", c[i + 1])) ++i;
        w += c[i];
      }
      if (i >= c.size()) throw Error("unterminated \" in the command: " + c);
      inWord = true;
    } else if (ch == '\\' && i + 1 < c.size()) {
      w += c[++i];
      inWord = true;
    } else if (std::isspace(static_cast<unsigned char>(ch))) {
      if (inWord) words.push_back(w);
      w.clear();
      inWord = false;
    } else {
      w += ch;
      inWord = true;
    }
  }
  if (inWord) words.push_back(w);
  return words;
}

namespace {

struct Places {
  fs::path root, build;
};

fs::path absoluteIn(const std::string& p, const fs::path& dir) {
  return fs::weakly_canonical(fs::path(p).is_absolute() ? fs::path(p) : dir / p);
}

// A path as the config writes it: {build}/... under the build folder, else {root}/... under the
// root, else absolute (a system folder, say).
std::string placeholder(const fs::path& abs, const Places& at) {
  std::string a = abs.string();
  for (const auto& [dir, name] : {std::pair{at.build, "{build}"}, std::pair{at.root, "{root}"}}) {
    const std::string d = dir.string() + "/";
    if (a.rfind(d, 0) == 0) {
      std::string r = name;
      r += '/';
      r.append(a, d.size());
      return r;
    }
  }
  return a;
}

struct Entry {
  fs::path directory, file, output;
  std::vector<std::string> args;
};

std::vector<Entry> readCompileDatabase(const fs::path& build) {
  const std::string path = (build / "compile_commands.json").string();
  std::ifstream in(path);
  if (!in)
    throw Error(
        path +
        ": no compile database (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON, or name the build with -p)");
  std::vector<Entry> entries;
  try {
    const json j = json::parse(in);
    if (!j.is_array()) throw Error(path + ": not a list of commands");
    for (const auto& e : j) {
      Entry x;
      x.directory = e.at("directory").get<std::string>();
      x.file = absoluteIn(e.at("file").get<std::string>(), x.directory);
      if (e.contains("arguments")) {
        x.args = e["arguments"].get<std::vector<std::string>>();
      } else {
        x.args = splitCommand(e.at("command").get<std::string>());
      }
      for (std::size_t i = 0; i + 1 < x.args.size(); ++i) {
        if (x.args[i] == "-o") x.output = absoluteIn(x.args[i + 1], x.directory);
      }
      entries.push_back(std::move(x));
    }
  } catch (const json::exception& e) {
    throw Error(path + ": not a compile database: " + e.what());
  }
  return entries;
}

bool isFlag(const std::string& w) { return !w.empty() && w[0] == '-'; }

// The build's own compile command with the placeholders: {source}, {object}, paths under the
// root or build; dependency-file flags (written relative to the build) and a bare -Werror (an
// edit that only warns is still a variant) dropped.
std::vector<std::string> compileCommand(const Entry& e, const Places& at) {
  std::vector<std::string> out;
  const auto& a = e.args;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& w = a[i];
    const bool hasNext = i + 1 < a.size();
    if (w == "-MD" || w == "-MMD" || w == "-Werror") continue;
    if ((w == "-MT" || w == "-MF" || w == "-MQ") && hasNext) {
      ++i;
      continue;
    }
    if (w == "-o" && hasNext) {
      out.insert(out.end(), {"-o", "{object}"});
      ++i;
    } else if ((w == "-I" || w == "-isystem" || w == "-iquote" || w == "-idirafter" ||
                w == "-include") &&
               hasNext) {
      out.insert(out.end(), {w, placeholder(absoluteIn(a[++i], e.directory), at)});
    } else if (w.rfind("-I", 0) == 0 && w.size() > 2) {
      out.push_back("-I" + placeholder(absoluteIn(w.substr(2), e.directory), at));
    } else if (i > 0 && !w.empty() && !isFlag(w) && absoluteIn(w, e.directory) == e.file) {
      out.push_back("{source}");
    } else {
      out.push_back(w);
    }
  }
  return out;
}

std::string runOutput(const std::string& command, int& status) {
  std::string text;
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw Error("cannot run: " + command);
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  status = pclose(p);
  return text;
}

struct Link {
  fs::path directory;
  std::vector<std::string> args;
};

// The program's link command: given, or the last command ninja runs for the target, or CMake's
// link.txt of a Makefile build.
Link findLink(const StarterOptions& o, const Places& at) {
  if (!o.link.empty()) return {at.build, splitCommand(o.link)};
  if (o.program.empty()) {
    throw Error(
        "no program named: the build target that links the program finds its link command (--program NAME, or --link COMMAND)");
  }
  if (fs::exists(at.build / "build.ninja")) {
    int status = 0;
    const std::string text = runOutput("ninja -C " + shellQuote(at.build.string()) +
                                           " -t commands " + shellQuote(o.program) + " 2>&1",
                                       status);
    std::istringstream lines(text);
    std::string line, last;
    while (std::getline(lines, line)) {
      if (!line.empty()) last = line;
    }
    if (status != 0 || last.empty())
      throw Error(at.build.string() + ": ninja knows no target '" + o.program + "': " + last);
    return {at.build, splitCommand(last)};
  }
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(at.build, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.filename() == "link.txt" && p.parent_path().filename() == o.program + ".dir") {
      std::ifstream in(p);
      std::string line;
      std::getline(in, line);
      return {p.parent_path().parent_path().parent_path(), splitCommand(line)};
    }
  }
  throw Error(at.build.string() + ": no link command for '" + o.program +
              "' (neither build.ninja nor CMakeFiles/" + o.program +
              ".dir/link.txt; give --link COMMAND)");
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quoted(v[i]);
  return s + "]";
}

}  // namespace

namespace {

// The files to mutate as the index names them, and the build's translation units among them.
struct Units {
  std::vector<std::string> indexFiles;
  std::vector<const Entry*> units;
};
Units mutatedUnits(const StarterOptions& o, const Places& at, const std::vector<Entry>& entries) {
  Units u;
  for (const auto& f : o.files) {
    const fs::path abs = absoluteIn(f, at.root);
    if (!fs::exists(abs)) throw Error(f + ": no such file");
    u.indexFiles.push_back(fs::relative(abs, at.root).string());
    if (isHeader(abs.string())) continue;
    const Entry* unit = nullptr;
    for (const auto& e : entries) {
      if (e.file == abs) {
        unit = &e;
        break;
      }
    }
    if (!unit)
      throw Error(
          f + ": " + (at.build / "compile_commands.json").string() +
          " does not compile it (a file to mutate must be a translation unit of the build, or a header)");
    u.units.push_back(unit);
  }
  if (u.units.empty())
    throw Error("only headers given: name the translation unit that includes them too");
  return u;
}

// The link's words: the mutated units' objects become {objects}, the output {binary}, other
// files the prebuilt rest; a chain of commands (CMake's `: && cmd && :`) is cut to the link.
struct LinkTemplate {
  std::vector<std::string> words, prebuilt;
};
LinkTemplate linkTemplate(const StarterOptions& o, const Places& at,
                          const std::vector<const Entry*>& units) {
  const Link link = findLink(o, at);
  std::set<fs::path> mutatedObjects;
  for (const Entry* u : units) mutatedObjects.insert(u->output);
  LinkTemplate t;
  bool placed = false;
  std::vector<std::string> segment;
  std::vector<std::vector<std::string>> segments(1);
  for (const auto& w : link.args) {
    if (w == "&&" || w == ";") {
      segments.emplace_back();
    } else {
      segments.back().push_back(w);
    }
  }
  for (const auto& s : segments) {
    for (const auto& w : s) {
      if (!w.empty() && !isFlag(w) && mutatedObjects.count(absoluteIn(w, link.directory)))
        segment = s;
    }
  }
  if (segment.empty()) {
    throw Error("the link command of '" + (o.program.empty() ? std::string("--link") : o.program) +
                "' does not use " + units.front()->output.string() + ", the object of " +
                o.files.front() + " (is the file part of that program?)");
  }
  for (std::size_t i = 0; i < segment.size(); ++i) {
    const std::string& w = segment[i];
    if (w == "-o" && i + 1 < segment.size()) {
      t.words.insert(t.words.end(), {"-o", "{binary}"});
      ++i;
      continue;
    }
    if (w.rfind("-L", 0) == 0 && w.size() > 2) {
      t.words.push_back("-L" + placeholder(absoluteIn(w.substr(2), link.directory), at));
      continue;
    }
    if (i == 0 || w.empty() || isFlag(w)) {
      t.words.push_back(w);
      continue;
    }
    const fs::path abs = absoluteIn(w, link.directory);
    if (mutatedObjects.count(abs)) {
      if (!placed) t.words.push_back("{objects}");
      placed = true;
    } else if (fs::is_regular_file(abs)) {
      t.words.push_back(placeholder(abs, at));
      t.prebuilt.push_back(placeholder(abs, at));
    } else {
      t.words.push_back(w);
    }
  }
  return t;
}

}  // namespace

namespace {

// A command's program named by a relative path (./run.sh, tools/check) is written as the path
// it names from here, under {root} or {build}: the engine runs it from the variant's folder.
// A bare name (check.py) is looked up on PATH as a shell would, unless PATH has no such program
// and a file of that name is here: then it is that file (a user's script beside the project).
bool onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path dir = dirs.substr(start, end - start);
    std::error_code ec;
    if (!dir.empty() && fs::is_regular_file(dir / name, ec) &&
        access((dir / name).c_str(), X_OK) == 0)
      return true;
    start = end + 1;
  }
  return false;
}

std::vector<std::string> programPlaced(std::vector<std::string> words, const Places& at) {
  if (words.empty() || fs::path(words[0]).is_absolute() || words[0].find('{') != std::string::npos)
    return words;
  std::error_code ec;
  const bool bareHere = words[0].find('/') == std::string::npos && !onPath(words[0]) &&
                        fs::is_regular_file(words[0], ec);
  if (words[0].find('/') != std::string::npos || bareHere)
    words[0] = placeholder(absoluteIn(words[0], fs::current_path()), at);
  return words;
}

// The counted cost's gcov for the compiler of the compile command: gcc's gcov, or clang's
// llvm-cov gcov (of the same version suffix).
std::string countedCostSettings(const std::vector<std::string>& compile) {
  const std::string compiler = compile.empty() ? "" : fs::path(compile[0]).filename().string();
  if (compiler.rfind("clang", 0) != 0) return "{cost: counts}";
  const std::size_t dash = compiler.rfind('-');
  const std::string suffix = dash == std::string::npos ? "" : compiler.substr(dash);
  return "{cost: counts, gcov: [\"llvm-cov" + suffix + "\", gcov]}";
}

// What kf-init is told about the target itself: its name (a file name: configs/NAME.yaml and the
// database are named after it) and the cases (distinct names, inputs that exist, an input for
// each case when the run passes one).
void checkStarterOptions(const StarterOptions& o) {
  const bool nameOk =
      !o.name.empty() && o.name.find("..") == std::string::npos &&
      std::all_of(o.name.begin(), o.name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
      });
  if (!nameOk)
    throw Error("--name '" + o.name +
                "': use letters, digits, '-', '_' and '.' (it names the config and the database)");
  if (o.files.empty()) throw Error("no file to mutate given");
  if (o.trainCases.empty()) throw Error("no training case given (the search needs at least one)");
  std::set<std::string> names;
  const bool runTakesInput = o.run.find("{input}") != std::string::npos;
  for (const auto* cases : {&o.trainCases, &o.testCases}) {
    for (const auto& [name, input] : *cases) {
      if (!names.insert(name).second) throw Error("case '" + name + "' is given twice");
      if (input.empty() && runTakesInput)
        throw Error("case '" + name +
                    "' has no input, but the run command passes {input} (give NAME=INPUT, or a "
                    "--run without {input})");
      if (!input.empty() && !fs::exists(input))
        throw Error("case '" + name + "': input " + input + ": no such file or folder");
    }
  }
}

}  // namespace

std::string starterConfig(const StarterOptions& o) {
  const Places at{fs::weakly_canonical(o.root), fs::weakly_canonical(o.buildDir)};
  checkStarterOptions(o);
  const std::vector<Entry> entries = readCompileDatabase(at.build);
  const auto [indexFiles, units] = mutatedUnits(o, at, entries);
  const auto [linkWords, prebuilt] = linkTemplate(o, at, units);
  const fs::path configDir = fs::weakly_canonical(fs::absolute(o.configPath).parent_path());
  std::ostringstream y;
  y << "# kfgi target config of " << o.name << ", written by kf-init from "
    << (at.build / "compile_commands.json").string() << "\n# and the link command of "
    << (o.program.empty() ? std::string("--link") : o.program)
    << ". To check: index.functions (kernels and pipelines), run (the\n# runner's options), cases (inputs and roles). "
       "docs/targets.md has the contract.\n";
  y << "target: " << quoted(o.name) << "\n";
  y << "root: " << quoted(fs::relative(at.root, configDir).string()) << "\n";
  const std::string buildRel = fs::relative(at.build, at.root).string();
  y << "build_dir: " << quoted(buildRel.rfind("..", 0) == 0 ? at.build.string() : buildRel) << "\n";
  y << "index:\n  files: " << list(indexFiles) << "\n";
  y << "  # function name -> {kernel: K, pipeline: P}; a function not listed counts as pipeline \"other\".\n";
  y << "  functions: {}\n";
  y << "build:\n";
  y << "  # The build's own command for " << fs::relative(units.front()->file, at.root).string()
    << " (dependency-file flags and a bare -Werror dropped).\n";
  const std::vector<std::string> compile = compileCommand(*units.front(), at);
  y << "  compile: " << list(compile) << "\n";
  y << "  link: " << list(linkWords) << "\n";
  y << "  prebuilt: " << list(prebuilt) << "\n";
  y << "run: " << list(programPlaced(splitCommand(o.run), at)) << "\n";
  if (!o.check.empty()) y << "check: " << list(programPlaced(splitCommand(o.check), at)) << "\n";
  if (!o.output.empty()) {
    y << "# The file the program writes its result to (relative to the folder it runs in), kept\n"
         "# with the reference as its standard output would be; an image's megabytes need the\n"
         "# limit raised from its 1 MB default.\n";
    y << "output: " << quoted(o.output) << "\n";
    y << "limits: {output_kb: 16384}\n";
  }
  y << "cases:\n";
  const fs::path here = fs::current_path();
  for (const auto* cases : {&o.trainCases, &o.testCases}) {
    for (const auto& [name, input] : *cases) {
      y << "  - {name: " << quoted(name)
        << ", role: " << (cases == &o.trainCases ? "train" : "test");
      if (!input.empty()) y << ", input: " << quoted(placeholder(absoluteIn(input, here), at));
      y << "}\n";
    }
  }
  if (o.noMetrics) {
    y << "# No metrics JSON: the cost is the run's CPU time (or its counts), the accuracy the check's.\n";
    y << "metrics: none\n";
  } else {
    y << "# Where the metrics JSON keeps the accuracy (lower is better) and each pipeline's cost.\n";
    y << "metrics: {accuracy: " << quoted(o.accuracy) << ", pipelines: pipelines}\n";
    y << "# When a run counts, if not every run that exits 0 does, e.g.:\n";
    y << "# valid: {metric: solved/attempts, at_least: 0.9}\n";
  }
  y << "# The search's cost: execution counts of the mutated files (gcov) weighted by each line's\n"
       "# instructions, which no load on the machine can move (times can: confirmation measures\n"
       "# them). 'cost: metrics' ranks by the program's own timings (or its CPU time) instead.\n";
  y << "evaluation: " << countedCostSettings(compile) << "\n";
  return y.str();
}

}  // namespace kfgi
