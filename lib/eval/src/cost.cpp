#include "kfgi/cost.h"

#include <cxxabi.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "kfgi/error.h"

using nlohmann::json;

namespace kfgi {

std::string mutatedFile(const std::string& path, const std::vector<std::string>& mutated) {
  for (const auto& m : mutated) {
    if (path == m ||
        (path.size() > m.size() && path.compare(path.size() - m.size(), m.size(), m) == 0 &&
         path[path.size() - m.size() - 1] == '/')) {
      return m;
    }
  }
  return "";
}

namespace {

// "PATH:LINE" (objdump's location lines, possibly followed by " (discriminator N)").
bool parseLocation(const std::string& text, std::string& path, int& line) {
  std::string s = text;
  const std::size_t disc = s.find(" (discriminator");
  if (disc != std::string::npos) s.erase(disc);
  const std::size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon + 1 >= s.size() || s[0] != '/') return false;
  for (std::size_t i = colon + 1; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  path = s.substr(0, colon);
  line = std::stoi(s.substr(colon + 1));
  return true;
}

// A mangled name demangled ("f" when it is not mangled) as the config names functions: without
// its parameter list, its template arguments or, for a function template, its return type
// ("bool ns::Tree<float, 3>::search<Set>(Set&) const" is "ns::Tree::search").
std::string plainName(const std::string& mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(
      abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status), std::free);
  const std::string full = status == 0 && d ? std::string(d.get()) : mangled;
  const std::string anon = "(anonymous namespace)";
  std::string name;
  int angle = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (full.compare(i, anon.size(), anon) == 0) {
      if (angle == 0) name += anon;
      i += anon.size() - 1;
    } else if (full[i] == '<' && !name.ends_with("operator") && !name.ends_with("operator<")) {
      ++angle;
    } else if (full[i] == '>' && angle > 0) {
      --angle;
    } else if (angle == 0) {
      if (full[i] == '(') break;  // the parameter list
      if (full[i] == ' ' && !name.ends_with("operator")) {
        name.clear();  // what came before was the return type
        continue;
      }
      name += full[i];
    }
  }
  return name;
}

// Debug information names an inlined function without its scope ("kdtree_get_pt" for
// "knn::Cloud::kdtree_get_pt"): such a name takes the pipeline of the config's entries whose
// last part it is, when they all agree; "other" when none does or they disagree.
std::string unqualifiedPipeline(const std::map<std::string, FunctionRole>& functions,
                                const std::string& name) {
  std::string pipeline;
  for (const auto& [key, role] : functions) {
    if (key.size() <= name.size() + 2 || !key.ends_with("::" + name)) continue;
    if (!pipeline.empty() && pipeline != role.pipeline) return "other";
    pipeline = role.pipeline;
  }
  return pipeline.empty() ? "other" : pipeline;
}

// The call sites an instruction shows: each link of its inline chain called the link inside it
// from its line; a direct call ("call 1630 <sym>", not a relocation's "<sym+0x46>") calls sym
// from the innermost line of a mutated file.
template <typename Chain>
void recordCalls(const Chain& chain, const std::string& insn,
                 const std::vector<std::string>& mutated,
                 std::map<std::string, std::map<int, std::set<std::string>>>& calls) {
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
    const std::string m = mutatedFile(chain[k + 1].path, mutated);
    if (!m.empty() && !chain[k].function.empty())
      calls[m][chain[k + 1].line].insert(chain[k].function);
  }
  if (insn.rfind("call", 0) != 0) return;
  const std::size_t open = insn.find('<'), close = insn.rfind('>');
  if (open == std::string::npos || close == std::string::npos || close < open) return;
  const std::string callee = insn.substr(open + 1, close - open - 1);
  if (callee.empty() || callee.find('+') != std::string::npos) return;
  for (const auto& f : chain) {
    const std::string m = mutatedFile(f.path, mutated);
    if (m.empty()) continue;
    calls[m][f.line].insert(callee);
    return;
  }
}

// The same function, as gcov, the symbol table and the line table name it (mangled or not,
// with its scope or without).
bool sameFunction(const std::string& a, const std::string& b) {
  auto plain = [](const std::string& n) {
    std::string s = plainName(n);
    const std::string anon = "(anonymous namespace)::";
    for (std::size_t p; (p = s.find(anon)) != std::string::npos;) s.erase(p, anon.size());
    return s;
  };
  const std::string x = plain(a), y = plain(b);
  return x == y || x.ends_with("::" + y) || y.ends_with("::" + x);
}

}  // namespace

double instructionWeight(const std::string& insn, const TargetConfig::InstructionWeights& weights) {
  if (!weights.given()) return 1;
  std::istringstream words(insn.substr(0, insn.find('#')));  // "# 1a2b <sym>": objdump's note
  std::string mnemonic, operands;
  static const std::set<std::string> kPrefixes = {"rep",  "repz", "repe",    "repnz", "repne",
                                                  "lock", "bnd",  "notrack", "data16"};
  while (words >> mnemonic && kPrefixes.count(mnemonic) > 0) {
  }
  std::getline(words, operands);
  std::string plain = mnemonic;
  if (plain.size() > 1 && plain[0] == 'v') plain.erase(0, 1);  // AVX's v-forms
  if (plain.size() > 1 && plain[0] == 'f') plain.erase(0, 1);  // x87's f-forms
  const bool divide =
      plain.rfind("div", 0) == 0 || plain.rfind("idiv", 0) == 0 || plain.rfind("sqrt", 0) == 0;
  bool memory = false;
  const std::size_t open = operands.find('(');
  if (open != std::string::npos && mnemonic.rfind("lea", 0) != 0 && mnemonic.rfind("nop", 0) != 0 &&
      mnemonic.rfind("prefetch", 0) != 0) {
    const std::string base = operands.substr(open + 1, 4);
    memory = base != "%rsp" && base != "%rip";
  }
  double w = 1;
  if (divide) w = std::max(w, weights.divide);
  if (memory) w = std::max(w, weights.memory);
  return w;
}

LineWeights lineWeights(const std::string& objdump, const std::vector<std::string>& mutated,
                        const TargetConfig::InstructionWeights& weights) {
  LineWeights w;
  std::map<std::pair<std::string, int>, double> instructions;
  std::map<std::pair<std::string, int>, std::set<std::string>> copies;
  std::map<std::pair<std::string, int>, std::string> functionOf;
  struct Link {
    std::string path;
    int line;
    std::string function;
  };
  std::vector<Link> chain;     // innermost first
  bool chainDone = true;       // the next location line starts a new chain
  std::string symbol, header;  // the object's symbol; the function of the innermost link
  std::istringstream in(objdump);
  for (std::string l; std::getline(in, l);) {
    if (l.empty()) continue;
    if (l.back() == ':' && l.find('<') != std::string::npos && l[0] != ' ') {  // "0000 <symbol>:"
      symbol = l.substr(l.find('<'));
      chain.clear();
      continue;
    }
    if (l.size() > 3 && l.compare(l.size() - 3, 3, "():") == 0 && l[0] != ' ' &&
        l[0] != '/') {  // "name():"
      header = l.substr(0, l.size() - 3);
      continue;
    }
    std::string path;
    int line = 0;
    if (l.rfind("inlined by ", 0) == 0) {
      const std::string rest = l.substr(11);
      if (chainDone && !chain.empty()) chain.resize(1);  // same innermost, new callers
      chainDone = false;
      const std::size_t open = rest.rfind(" (");
      std::string caller = open == std::string::npos ? "" : rest.substr(open + 2);
      if (!caller.empty() && caller.back() == ')') caller.pop_back();
      if (parseLocation(rest.substr(0, open), path, line)) chain.push_back({path, line, caller});
      continue;
    }
    if (parseLocation(l, path, line)) {
      chain.assign(1, Link{path, line, header});
      chainDone = false;
      continue;
    }
    // An instruction: "   1a:\tmov ..." (the address, a colon, a tab).
    const std::size_t tab = l.find(":\t");
    if (tab == std::string::npos || l[0] != ' ') continue;
    chainDone = true;
    const std::string insn = l.substr(tab + 2);
    if (insn.rfind("addq   $0x1,0x0(%rip)", 0) == 0) continue;  // a coverage counter update
    recordCalls(chain, insn, mutated, w.calls);
    bool weighed = false;
    for (const auto& f : chain) {
      const std::string m = mutatedFile(f.path, mutated);
      if (m.empty()) continue;
      if (!f.function.empty())
        functionOf[{m, f.line}] = f.function;  // every link says whose line it is
      if (weighed) continue;
      instructions[{m, f.line}] += instructionWeight(insn, weights);
      copies[{m, f.line}].insert(symbol);
      weighed = true;
    }
  }
  for (const auto& [key, n] : instructions)
    w.weight[key.first][key.second] = n / static_cast<double>(copies[key].size());
  for (const auto& [key, f] : functionOf) w.function[key.first][key.second] = f;
  return w;
}

namespace {

// gcov's lines of the mutated files that ran: each function's weighted cost, and each line's
// count and function.
struct RanLines {
  std::map<std::string, double> costOf;  // by function (gcov's or the line table's name)
  std::map<std::pair<std::string, int>, std::pair<double, std::string>> ran;  // count, function
};

RanLines ranLines(const json& j, const LineWeights& weights,
                  const std::vector<std::string>& mutated, LineCosts* lines) {
  RanLines out;
  try {
    for (const auto& f : j.at("files")) {
      const std::string m = mutatedFile(f.at("file").get<std::string>(), mutated);
      if (m.empty()) continue;
      const auto fileWeights = weights.weight.find(m);
      const auto fileFunctions = weights.function.find(m);
      for (const auto& line : f.at("lines")) {
        const double count = line.at("count").get<double>();
        if (count <= 0) continue;
        const int n = line.at("line_number").get<int>();
        double w = 1;
        if (fileWeights != weights.weight.end()) {
          const auto it = fileWeights->second.find(n);
          if (it != fileWeights->second.end()) w = it->second;
        }
        std::string fn = line.value("function_name", std::string());
        // (A line with no code of its own, such as a function's opening line, takes the
        // function of the next lines that have some.)
        for (int next = n; fn.empty() && fileFunctions != weights.function.end() && next <= n + 3;
             ++next) {
          const auto it = fileFunctions->second.find(next);
          if (it != fileFunctions->second.end()) fn = it->second;
        }
        out.costOf[fn] += count * w;
        out.ran[{m, n}] = {count, fn};
        if (lines) (*lines)[m][n] += count * w;
      }
    }
  } catch (const json::exception& e) {
    throw Error(std::string("gcov JSON: unexpected shape: ") + e.what());
  }
  return out;
}

// The extra costs added to the functions they were spent in: a line's to the function gcov (or
// else the line table) puts it in, a function's to itself.
void addExtra(const ExtraCosts& extra, const LineWeights& weights, RanLines& ran,
              LineCosts* lines) {
  for (const auto& [file, costs] : extra.lines) {
    const auto fileFunctions = weights.function.find(file);
    for (const auto& [line, c] : costs) {
      std::string fn;
      if (const auto it = ran.ran.find({file, line}); it != ran.ran.end()) {
        fn = it->second.second;
      } else if (fileFunctions != weights.function.end()) {
        const auto f = fileFunctions->second.find(line);
        if (f != fileFunctions->second.end()) fn = f->second;
      }
      ran.costOf[fn] += c;
      if (lines) (*lines)[file][line] += c;
    }
  }
  for (const auto& [fn, c] : extra.functions) ran.costOf[fn] += c;
}

// A run's extra cost from calibrated rates (extraFromRates), from its lines that ran.
ExtraCosts fromRates(
    const std::map<std::pair<std::string, int>, std::pair<double, std::string>>& ran,
    const LineRates& rates) {
  ExtraCosts extra;
  for (const auto& [at, run] : ran) {
    const auto& [file, line] = at;
    const auto fileRates = rates.perExecution.find(file);
    if (fileRates == rates.perExecution.end()) continue;
    int original = line;
    if (const auto map = rates.lineMaps.find(file); map != rates.lineMaps.end())
      original =
          line > 0 && static_cast<std::size_t>(line) < map->second.size() ? map->second[line] : 0;
    const auto rate = fileRates->second.find(original);
    if (rate != fileRates->second.end()) extra.lines[file][line] += run.first * rate->second;
  }
  return extra;
}

// Each function's share of pipelines: its own, or for a `callers` helper its call sites'
// (transitively, in proportion to how often each site ran).
class PipelineShares {
 public:
  PipelineShares(const LineWeights& weights, const RanLines& ran,
                 const std::map<std::string, FunctionRole>& functions)
      : weights_(weights), ran_(ran.ran), functions_(functions) {}

  std::map<std::string, double> of(const std::string& fn) {
    const std::string& own = fn.empty() ? std::string("other") : pipelineOf(fn);
    if (own != kCallersPipeline) return {{own, 1.0}};
    if (const auto known = shares_.find(fn); known != shares_.end()) return known->second;
    if (!resolving_.insert(fn).second) return {{"other", 1.0}};  // a cycle of helpers
    std::map<std::string, double> acc;
    double total = 0;
    for (const auto& [file, sites] : weights_.calls) {
      for (const auto& [line, callees] : sites) {
        const auto site = ran_.find({file, line});
        if (site == ran_.end() || site->second.second == fn ||
            std::none_of(callees.begin(), callees.end(),
                         [&](const std::string& c) { return sameFunction(c, fn); }))
          continue;
        const auto& [count, caller] = site->second;
        for (const auto& [p, s] : of(caller)) acc[p] += count * s;
        total += count;
      }
    }
    resolving_.erase(fn);
    if (total <= 0) return shares_[fn] = {{"other", 1.0}};
    for (auto& [p, s] : acc) s /= total;
    return shares_[fn] = acc;
  }

 private:
  // Mangled name -> pipeline, through the demangled name without its parameters: found once per
  // function, not once per line.
  const std::string& pipelineOf(const std::string& mangled) {
    const auto known = pipelineByFunction_.find(mangled);
    if (known != pipelineByFunction_.end()) return known->second;
    const std::string name = plainName(mangled);
    const FunctionRole role = roleOf(functions_, name);
    std::string pipeline = role.pipeline;
    if (pipeline.empty())
      pipeline =
          name.find("::") == std::string::npos ? unqualifiedPipeline(functions_, name) : "other";
    return pipelineByFunction_[mangled] = pipeline;
  }

  const LineWeights& weights_;
  const std::map<std::pair<std::string, int>, std::pair<double, std::string>>& ran_;
  const std::map<std::string, FunctionRole>& functions_;
  std::map<std::string, std::string> pipelineByFunction_;
  std::map<std::string, std::map<std::string, double>> shares_;
  std::set<std::string> resolving_;
};

}  // namespace

std::map<std::string, double> pipelineCosts(const std::string& gcovJson, const LineWeights& weights,
                                            const std::vector<std::string>& mutated,
                                            const std::map<std::string, FunctionRole>& functions,
                                            LineCosts* lines, const ExtraCosts* extra,
                                            const LineRates* rates) {
  json j;
  try {
    j = json::parse(gcovJson);
  } catch (const json::exception& e) {
    throw Error(std::string("gcov JSON: ") + e.what());
  }
  RanLines ran = ranLines(j, weights, mutated, lines);
  if (extra) addExtra(*extra, weights, ran, lines);
  if (rates) addExtra(fromRates(ran.ran, *rates), weights, ran, lines);
  PipelineShares shares(weights, ran, functions);
  std::map<std::string, double> cost;
  for (const auto& [fn, c] : ran.costOf) {
    for (const auto& [p, s] : shares.of(fn)) cost[p] += c * s;
  }
  return cost;
}

namespace {
// gcov's lines of the mutated files that ran: count and function (gcov's name, or else the line
// table's), by file and line.
std::map<std::pair<std::string, int>, std::pair<double, std::string>> countsOf(
    const std::string& gcovJson, const LineWeights& weights,
    const std::vector<std::string>& mutated) {
  json j;
  try {
    j = json::parse(gcovJson);
  } catch (const json::exception& e) {
    throw Error(std::string("gcov JSON: ") + e.what());
  }
  return ranLines(j, weights, mutated, nullptr).ran;
}
}  // namespace

LineCosts extraPerExecution(const std::string& gcovJson, const LineWeights& weights,
                            const std::vector<std::string>& mutated, const ExtraCosts& extra) {
  const auto ran = countsOf(gcovJson, weights, mutated);
  LineCosts rates;
  std::map<std::string, double> spread = extra.functions;  // by function: what lines cannot take
  for (const auto& [file, costs] : extra.lines) {
    const auto fileFunctions = weights.function.find(file);
    for (const auto& [line, c] : costs) {
      const auto it = ran.find({file, line});
      if (it != ran.end() && it->second.first > 0) {
        rates[file][line] += c / it->second.first;
      } else if (fileFunctions != weights.function.end() && fileFunctions->second.count(line)) {
        spread[fileFunctions->second.at(line)] += c;
      }
    }
  }
  auto weightOf = [&](const std::string& file, int line) {
    const auto f = weights.weight.find(file);
    if (f == weights.weight.end()) return 1.0;
    const auto w = f->second.find(line);
    return w == f->second.end() ? 1.0 : w->second;
  };
  for (const auto& [fn, c] : spread) {
    double total = 0;
    for (const auto& [at, run] : ran) {
      if (sameFunction(run.second, fn)) total += run.first * weightOf(at.first, at.second);
    }
    if (total <= 0) continue;
    for (const auto& [at, run] : ran) {
      if (sameFunction(run.second, fn))
        rates[at.first][at.second] += c * weightOf(at.first, at.second) / total;
    }
  }
  return rates;
}

ExtraCosts extraFromRates(const std::string& gcovJson, const std::vector<std::string>& mutated,
                          const LineCosts& rates,
                          const std::map<std::string, std::vector<int>>& lineMaps) {
  return fromRates(countsOf(gcovJson, {}, mutated), LineRates{rates, lineMaps});
}

}  // namespace kfgi
