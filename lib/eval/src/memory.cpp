#include "kfgi/memory.h"

#include <cctype>
#include <optional>
#include <sstream>

#include "kfgi/error.h"

namespace kfgi {

std::vector<std::string> callgrindArgs(const TargetConfig::Memory& memory,
                                       const std::string& outFile) {
  std::vector<std::string> argv = memory.valgrind;
  argv.insert(argv.end(), {"--tool=callgrind", "--cache-sim=yes", "--I1=32768,8,64",
                           "--D1=32768,8,64", "--LL=8388608,16,64", "--compress-strings=no",
                           "--compress-pos=no", "--callgrind-out-file=" + outFile, "-q"});
  return argv;
}

double MemoryCosts::total() const {
  double t = 0;
  for (const auto& [file, lines] : this->lines) {
    for (const auto& [line, c] : lines) t += c;
  }
  for (const auto& [fn, c] : functions) t += c;
  return t;
}

namespace {

// The events of a callgrind file ("events: Ir Dr Dw I1mr D1mr ...") as weights of a cost line:
// what its numbers weigh in instructions, once with the instructions (a call's total) and once
// without (a line's own misses: its instructions are counted already).
struct EventWeights {
  std::vector<double> withInstructions, missesOnly;

  EventWeights(const std::string& header, const TargetConfig::Memory& memory) {
    std::istringstream words(header);
    for (std::string e; words >> e;) {
      double miss = 0;
      if (e == "D1mr" || e == "D1mw") miss = memory.d1Miss;
      if (e == "DLmr" || e == "DLmw") miss = memory.llMiss;
      withInstructions.push_back(e == "Ir" ? 1 : miss);
      missesOnly.push_back(miss);
    }
  }
};

// "LINE n1 n2 ..." -> the line and the numbers weighed by `w`; false when it is not one.
bool costLine(const std::string& l, const std::vector<double>& w, int& line, double& cost) {
  std::istringstream in(l);
  long long position = 0;
  if (!(in >> position)) return false;
  line = static_cast<int>(position);
  cost = 0;
  double n = 0;
  for (std::size_t k = 0; k < w.size() && in >> n; ++k) cost += n * w[k];
  return true;
}

// The value after "key=" when `l` starts with it.
bool field(const std::string& l, const char* key, std::string& value) {
  const std::size_t n = std::char_traits<char>::length(key);
  if (l.compare(0, n, key) != 0) return false;
  value = l.substr(n);
  return true;
}

}  // namespace

MemoryCosts callgrindCosts(const std::string& callgrindOut, const std::vector<std::string>& mutated,
                           const TargetConfig::Memory& memory) {
  MemoryCosts out;
  std::istringstream in(callgrindOut);
  std::optional<EventWeights> weights;
  std::string fnFile, file, fn, calleeFile, value;  // fl=, fi=/fe= (else fl=), fn=, cfi=/cfl=
  bool call = false;                                // the next cost line is a call's total
  int lineNo = 0;
  for (std::string l; std::getline(in, l);) {
    ++lineNo;
    if (l.empty() || l[0] == '#') continue;
    const std::size_t eq = l.find('=');
    if (eq != std::string::npos && eq + 2 < l.size() && l[eq + 1] == '(' &&
        std::isdigit(static_cast<unsigned char>(l[eq + 2])) != 0 &&
        l.find_first_not_of("abcdefghijklmnopqrstuvwxyz") == eq)
      throw Error("callgrind output, line " + std::to_string(lineNo) +
                  ": a compressed name (written without --compress-strings=no)");
    if (field(l, "events: ", value)) {
      weights.emplace(value, memory);
    } else if (field(l, "fl=", value)) {
      fnFile = file = value;
    } else if (field(l, "fi=", value) || field(l, "fe=", value)) {
      file = value;
    } else if (field(l, "fn=", value)) {
      fn = value;
      file = fnFile;
    } else if (field(l, "cfi=", value) || field(l, "cfl=", value)) {
      calleeFile = value;
    } else if (l.rfind("calls=", 0) == 0) {
      call = true;
    } else if (l[0] == '+' || l[0] == '-' || l[0] == '*') {
      throw Error("callgrind output, line " + std::to_string(lineNo) +
                  ": a relative position (written without --compress-pos=no)");
    } else if (l[0] >= '0' && l[0] <= '9') {
      if (!weights)
        throw Error("callgrind output, line " + std::to_string(lineNo) +
                    ": a cost before the 'events:' line");
      const bool isCall = call;
      const std::string callee = calleeFile.empty() ? fnFile : calleeFile;
      call = false;
      calleeFile.clear();
      int line = 0;
      double cost = 0;
      if (!costLine(l, isCall ? weights->withInstructions : weights->missesOnly, line, cost))
        throw Error("callgrind output, line " + std::to_string(lineNo) + ": not a cost line: " +
                    l.substr(0, 80) + " (was it written with --compress-pos=no?)");
      // A call into a mutated file is counted there, by its own lines.
      if (cost == 0 || (isCall && !mutatedFile(callee, mutated).empty())) continue;
      const std::string m = mutatedFile(file, mutated);
      if (!m.empty())
        out.lines[m][line] += cost;
      else if (!mutatedFile(fnFile, mutated).empty())
        out.functions[fn] += cost;
    }
    // (ob=, cob=, cfn=, jump=, positions:, summary:, totals: and the header change nothing here.)
  }
  if (!weights) throw Error("callgrind output: no 'events:' line (not a callgrind file?)");
  return out;
}

}  // namespace kfgi
