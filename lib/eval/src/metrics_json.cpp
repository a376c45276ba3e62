// The evaluator's results as JSON (the database, the workers, the run folder) and the gains.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eval_internal.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/sandbox.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace kfgi {

using namespace detail;

double CaseMetrics::totalCost() const {
  double t = 0;
  for (const auto& [name, s] : pipelines) t += s;
  return t;
}

double gain(double reference, double variant, bool higherIsBetter) {
  if (!higherIsBetter) {
    if (reference == 0) return variant == 0 ? 0 : -100;
    return (reference - variant) / reference * 100.0;
  }
  if (reference == 0) return variant == 0 ? 0 : (variant > 0 ? 100 : -100);
  return (variant - reference) / std::fabs(reference) * 100.0;
}

namespace {
// The summed cost of the named pipelines.
double costOf(const CaseMetrics& m, const std::vector<std::string>& pipelines) {
  double sum = 0;
  for (const auto& p : pipelines) {
    const auto it = m.pipelines.find(p);
    if (it != m.pipelines.end()) sum += it->second;
  }
  return sum;
}
}  // namespace

void checkCostPipelines(const std::vector<std::string>& costPipelines, const CaseMetrics& reference,
                        const std::string& what) {
  for (const auto& p : costPipelines) {
    if (reference.pipelines.count(p)) continue;
    std::string all;
    for (const auto& [q, cost] : reference.pipelines) all += (all.empty() ? "" : ", ") + q;
    throw Error(what + " names '" + p +
                "', which the reference's cost does not have (pipelines: " + all + ")");
  }
}

CaseGains gains(const CaseMetrics& ref, const CaseMetrics& var, const std::string& caseName,
                bool accuracyHigherIsBetter, const std::vector<std::string>& costPipelines) {
  CaseGains g;
  g.caseName = caseName;
  g.accuracy = gain(ref.accuracy, var.accuracy, accuracyHigherIsBetter);
  for (const auto& [name, s] : ref.pipelines) {
    const auto it = var.pipelines.find(name);
    g.pipelines[name] = gain(s, it == var.pipelines.end() ? 0 : it->second);
  }
  g.total = costPipelines.empty() ? gain(ref.totalCost(), var.totalCost())
                                  : gain(costOf(ref, costPipelines), costOf(var, costPipelines));
  return g;
}

namespace {

// Bytes as hex digits (an output need not be UTF-8, which JSON strings must be).
std::string toHex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string h;
  h.reserve(bytes.size() * 2);
  for (unsigned char b : bytes) {
    h += digits[b >> 4];
    h += digits[b & 15];
  }
  return h;
}

std::string fromHex(const std::string& hex) {
  auto value = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw Error("metrics JSON: output_hex holds a non-hex character");
  };
  if (hex.size() % 2) throw Error("metrics JSON: output_hex has an odd length");
  std::string bytes(hex.size() / 2, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<char>(value(hex[2 * i]) * 16 + value(hex[2 * i + 1]));
  return bytes;
}

}  // namespace

std::string caseGainsToJson(const CaseGains& g) {
  return json{{"case", g.caseName},
              {"accuracy", g.accuracy},
              {"pipelines", g.pipelines},
              {"total", g.total}}
      .dump();
}

CaseGains caseGainsFromJson(const std::string& text) {
  const json j = json::parse(text);
  CaseGains g;
  g.caseName = j.at("case").get<std::string>();
  g.accuracy = j.at("accuracy").get<double>();
  g.pipelines = j.at("pipelines").get<std::map<std::string, double>>();
  g.total = j.at("total").get<double>();
  return g;
}

std::string metricsToJson(const CaseMetrics& m) {
  json j{{"accuracy", m.accuracy}, {"pipelines", m.pipelines}};
  if (!m.output.empty()) j["output_hex"] = toHex(m.output);
  if (!m.lines.empty()) {
    json lines = json::object();
    for (const auto& [file, byLine] : m.lines) {
      for (const auto& [line, cost] : byLine) lines[file][std::to_string(line)] = cost;
    }
    j["lines"] = lines;
  }
  return j.dump();
}

CaseMetrics metricsFromJson(const std::string& text) {
  try {
    const json j = json::parse(text);
    CaseMetrics m;
    if (!j.is_object()) throw Error("metrics JSON: not an object");
    // (Databases from before the engine dropped frames and tracked keep them: not read.)
    m.accuracy = j.value("accuracy", 0.0);
    if (j.contains("pipelines")) m.pipelines = j["pipelines"].get<std::map<std::string, double>>();
    if (j.contains("output_hex")) m.output = fromHex(j["output_hex"].get<std::string>());
    if (j.contains("lines")) {
      for (const auto& [file, byLine] : j["lines"].items()) {
        for (const auto& [line, cost] : byLine.items())
          m.lines[file][std::stoi(line)] = cost.get<double>();
      }
    }
    return m;
  } catch (const json::exception& ex) {
    throw Error(std::string("metrics JSON: ") + ex.what());
  }
}

namespace {

json caseResultsToJson(const std::vector<CaseResult>& results) {
  json out = json::array();
  for (const auto& c : results) {
    out.push_back({{"case", c.caseName},
                   {"outcome", toString(c.outcome)},
                   {"detail", printableUtf8(c.detail)},
                   {"sandbox", c.sandbox},
                   {"metrics", json::parse(metricsToJson(c.metrics))},
                   {"run_s", c.runSeconds},
                   {"load", c.load},
                   {"cached", c.cached}});
  }
  return out;
}

std::vector<CaseResult> caseResultsFromJson(const json& results, const std::string& hash) {
  std::vector<CaseResult> out;
  for (const auto& c : results) {
    CaseResult r;
    r.caseName = c.value("case", "");
    r.outcome =
        outcomeFrom(c.value("outcome", ""), "evaluation JSON of " + hash + ", case " + r.caseName);
    r.detail = c.value("detail", "");
    r.sandbox = c.value("sandbox", "");
    r.metrics = metricsFromJson(c.value("metrics", json::object()).dump());
    r.runSeconds = c.value("run_s", 0.0);
    r.load = c.value("load", 0.0);
    r.cached = c.value("cached", false);
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::string evaluationToJson(const Evaluation& e) {
  json j{{"variant", e.hash},
         {"outcome", toString(e.outcome)},
         {"detail", printableUtf8(e.detail)},
         {"compile_s", e.compileSeconds},
         {"link_s", e.linkSeconds},
         {"other_s", e.otherSeconds},
         {"cached", e.cached},
         {"cases", caseResultsToJson(e.cases)}};
  if (!e.screen.empty()) j["screen"] = caseResultsToJson(e.screen);
  return j.dump();
}

Evaluation evaluationFromJson(const std::string& text) {
  try {
    const json j = json::parse(text);
    Evaluation e;
    e.hash = j.value("variant", "");
    e.outcome = outcomeFrom(j.value("outcome", ""), "evaluation JSON of " + e.hash);
    e.detail = j.value("detail", "");
    e.compileSeconds = j.value("compile_s", 0.0);
    e.linkSeconds = j.value("link_s", 0.0);
    e.otherSeconds = j.value("other_s", 0.0);
    e.cached = j.value("cached", false);
    e.cases = caseResultsFromJson(j.value("cases", json::array()), e.hash);
    e.screen = caseResultsFromJson(j.value("screen", json::array()), e.hash);
    return e;
  } catch (const json::exception& ex) {
    throw Error(std::string("evaluation JSON: ") + ex.what());
  }
}

}  // namespace kfgi
