#include "kfgi/memory.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>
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

// What a run spent outside the mutated files, as a call graph: each function's own cost and its
// calls (callee, inclusive cost, whether the callee lies in a mutated file). A call out of the
// mutated files that comes back into them (std::function's invoker calling a kernel, a
// comparator given to std::sort) is charged only for the part spent outside: the mutated lines
// it reaches count themselves.
class CallGraph {
 public:
  void self(const std::string& fn, double cost) { self_[fn] += cost; }
  void call(const std::string& caller, const std::string& callee, bool intoMutated, double cost) {
    calls_[caller].push_back({callee, intoMutated, cost});
  }
  void mutatedFunction(const std::string& fn) { mutated_.insert(fn); }
  bool isMutated(const std::string& fn) const { return mutated_.count(fn) > 0; }

  // The share of fn's inclusive cost that lies in mutated code, through the calls it makes
  // (transitively; a cycle counts as none of it).
  double mutatedShare(const std::string& fn) {
    if (const auto known = share_.find(fn); known != share_.end()) return known->second;
    if (!resolving_.insert(fn).second) return 0;
    double total = self_.count(fn) ? self_.at(fn) : 0, inMutated = 0;
    if (const auto c = calls_.find(fn); c != calls_.end()) {
      for (const Call& k : c->second) {
        total += k.cost;
        inMutated +=
            k.intoMutated || isMutated(k.callee) ? k.cost : k.cost * mutatedShare(k.callee);
      }
    }
    resolving_.erase(fn);
    return share_[fn] = total > 0 ? std::min(1.0, inMutated / total) : 0;
  }

 private:
  struct Call {
    std::string callee;
    bool intoMutated;
    double cost;
  };
  std::map<std::string, double> self_;
  std::map<std::string, std::vector<Call>> calls_;
  std::set<std::string> mutated_;
  std::map<std::string, double> share_;
  std::set<std::string> resolving_;
};

// A call from mutated code out of the mutated files: where it was made (file and line, or the
// function alone when its line lies in a header) and what it cost in all.
struct CallSite {
  std::string file;
  int line;
  std::string fn, callee;
  double cost;
};

void refuseCompressed(const std::string& l, int lineNo) {
  const std::size_t eq = l.find('=');
  if (eq != std::string::npos && eq + 2 < l.size() && l[eq + 1] == '(' &&
      std::isdigit(static_cast<unsigned char>(l[eq + 2])) != 0 &&
      l.find_first_not_of("abcdefghijklmnopqrstuvwxyz") == eq)
    throw Error("callgrind output, line " + std::to_string(lineNo) +
                ": a compressed name (written without --compress-strings=no)");
  if (l[0] == '+' || l[0] == '-' || l[0] == '*')
    throw Error("callgrind output, line " + std::to_string(lineNo) +
                ": a relative position (written without --compress-pos=no)");
}

// Reads a callgrind file line by line into the mutated lines' own misses, the call sites out
// of the mutated files and the call graph outside them.
class CallgrindReader {
 public:
  CallgrindReader(const std::vector<std::string>& mutated, const TargetConfig::Memory& memory)
      : mutated_(mutated), memory_(memory) {}

  void read(const std::string& text) {
    std::istringstream in(text);
    int lineNo = 0;
    for (std::string l; std::getline(in, l);) {
      ++lineNo;
      if (l.empty() || l[0] == '#') continue;
      refuseCompressed(l, lineNo);
      std::string value;
      if (field(l, "events: ", value)) {
        weights_.emplace(value, memory_);
      } else if (field(l, "fl=", value)) {
        fnFile_ = file_ = value;
      } else if (field(l, "fi=", value) || field(l, "fe=", value)) {
        file_ = value;
      } else if (field(l, "fn=", value)) {
        fn_ = value;
        file_ = fnFile_;
        if (!mutatedFile(fnFile_, mutated_).empty()) graph_.mutatedFunction(fn_);
      } else if (field(l, "cfi=", value) || field(l, "cfl=", value)) {
        calleeFile_ = value;
      } else if (field(l, "cfn=", value)) {
        callee_ = value;
      } else if (l.rfind("calls=", 0) == 0) {
        call_ = true;
      } else if (l[0] >= '0' && l[0] <= '9') {
        cost(l, lineNo);
      }
      // (ob=, cob=, jump=, positions:, summary:, totals: and the header change nothing here.)
    }
    if (!weights_) throw Error("callgrind output: no 'events:' line (not a callgrind file?)");
  }

  MemoryCosts costs() {
    for (const CallSite& s : sites_) {
      if (graph_.isMutated(s.callee)) continue;  // counted there, by its own lines
      const double c = s.cost * (1 - graph_.mutatedShare(s.callee));
      if (c <= 0) continue;
      if (!s.file.empty())
        out_.lines[s.file][s.line] += c;
      else
        out_.functions[s.fn] += c;
    }
    return std::move(out_);
  }

 private:
  void cost(const std::string& l, int lineNo) {
    if (!weights_)
      throw Error("callgrind output, line " + std::to_string(lineNo) +
                  ": a cost before the 'events:' line");
    const bool isCall = call_;
    const std::string calleeFile = calleeFile_.empty() ? fnFile_ : calleeFile_;
    call_ = false;
    calleeFile_.clear();
    const std::string m = mutatedFile(file_, mutated_);
    const bool inMutated = !m.empty() || graph_.isMutated(fn_);
    // A mutated line's own instructions are counted already: its misses only.
    const bool missesOnly = !isCall && inMutated;
    int line = 0;
    double c = 0;
    if (!costLine(l, missesOnly ? weights_->missesOnly : weights_->withInstructions, line, c))
      throw Error("callgrind output, line " + std::to_string(lineNo) + ": not a cost line: " +
                  l.substr(0, 80) + " (was it written with --compress-pos=no?)");
    if (c == 0) return;
    if (isCall) {
      const bool intoMutated = !mutatedFile(calleeFile, mutated_).empty();
      graph_.call(fn_, callee_, intoMutated, c);
      if (inMutated && !intoMutated) sites_.push_back({m, line, fn_, callee_, c});
    } else if (!m.empty()) {
      out_.lines[m][line] += c;
    } else if (inMutated) {
      out_.functions[fn_] += c;
    } else {
      graph_.self(fn_, c);
    }
  }

  const std::vector<std::string>& mutated_;
  const TargetConfig::Memory& memory_;
  std::optional<EventWeights> weights_;
  std::string fnFile_, file_, fn_, calleeFile_,
      callee_;         // fl=, fi=/fe= (else fl=), fn=, cfi=, cfn=
  bool call_ = false;  // the next cost line is a call's total
  CallGraph graph_;
  std::vector<CallSite> sites_;
  MemoryCosts out_;
};

}  // namespace

MemoryCosts callgrindCosts(const std::string& callgrindOut, const std::vector<std::string>& mutated,
                           const TargetConfig::Memory& memory) {
  CallgrindReader reader(mutated, memory);
  reader.read(callgrindOut);
  return reader.costs();
}

}  // namespace kfgi
