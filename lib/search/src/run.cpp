#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "kfgi/error.h"
#include "kfgi/search.h"
#include "method.h"

using nlohmann::json;

namespace kfgi {

namespace {

json gainsJson(const CaseGains& g) { return json::parse(caseGainsToJson(g)); }
CaseGains gainsFrom(const json& j) { return caseGainsFromJson(j.dump()); }

json individualJson(const Individual& i) {
  json gains = json::array();
  for (const auto& g : i.gains) gains.push_back(gainsJson(g));
  return {{"patch", printPatch(i.patch)},
          {"hash", i.hash},
          {"outcome", toString(i.outcome)},
          {"valid", i.valid},
          {"gains", gains},
          {"cost_gain", i.objectives.cost},
          {"accuracy_gain", i.objectives.accuracy},
          {"descriptor", i.descriptor},
          {"novelty", i.novelty}};
}

Individual individualFrom(const json& j) {
  Individual i;
  i.patch = parsePatch(j.at("patch").get<std::string>(), "stored individual");
  i.hash = j.at("hash").get<std::string>();
  i.outcome = outcomeFrom(j.at("outcome").get<std::string>(), "stored individual " + i.hash);
  i.valid = j.at("valid").get<bool>();
  for (const auto& g : j.at("gains")) i.gains.push_back(gainsFrom(g));
  // (Stored before schema 9 as "ext" and "ate".)
  const bool neutral = j.contains("cost_gain");
  i.objectives = {j.at(neutral ? "cost_gain" : "ext").get<double>(),
                  j.at(neutral ? "accuracy_gain" : "ate").get<double>()};
  i.descriptor = j.at("descriptor").get<BehaviourDescriptor>();
  i.novelty = j.at("novelty").get<double>();
  return i;
}

json patchesJson(const std::vector<Patch>& ps) {
  json a = json::array();
  for (const auto& p : ps) a.push_back(printPatch(p));
  return a;
}

std::vector<Patch> patchesFrom(const json& a) {
  std::vector<Patch> out;
  for (const auto& t : a) out.push_back(parsePatch(t.get<std::string>(), "stored population"));
  return out;
}

}  // namespace

std::vector<Individual> individualsFromJson(const std::string& text) {
  std::vector<Individual> out;
  for (const auto& j : json::parse(text)) out.push_back(individualFrom(j));
  return out;
}

std::vector<MutationDb::IndividualRecord> individualRows(const std::vector<Individual>& evaluated) {
  std::vector<MutationDb::IndividualRecord> rows;
  for (std::size_t k = 0; k < evaluated.size(); ++k) {
    const Individual& i = evaluated[k];
    rows.push_back({static_cast<int>(k), printPatch(i.patch), i.hash, i.outcome, i.valid,
                    i.objectives.cost, i.objectives.accuracy, i.novelty});
  }
  return rows;
}

std::string settingsToJson(const SearchSettings& s) {
  return json{{"method", s.method},
              {"population", s.population},
              {"generations", s.generations},
              {"budget", s.budget},
              {"time_limit_s", s.timeLimitSeconds},
              {"seed", s.seed},
              {"descriptor",
               {{"lower", s.descriptor.lower},
                {"increment", s.descriptor.increment},
                {"bins", s.descriptor.bins}}},
              {"nearest", s.nearest},
              {"parents", s.parentShare},
              {"crossover", s.crossoverShare},
              {"weights",
               {{"delete", s.weights.remove},
                {"insert", s.weights.insert},
                {"replace", s.weights.replace},
                {"literal", s.weights.literal},
                {"operator", s.weights.op},
                {"hot", s.weights.hot},
                {"pipelines", s.weights.pipeline}}},
              {"train_cases", s.trainCases},
              {"build_slots", s.buildSlots},
              {"race_pairs", s.racePairs},
              {"max_edits", s.maxEdits},
              {"cost_pipelines", s.costPipelines},
              {"local_accept", s.localBest ? "best" : "first"},
              {"local_min_gain", s.localMinGain},
              {"local_accuracy", s.localEachCase ? "each_case" : "incumbent"},
              {"sweep_kinds", s.sweepKinds},
              {"sweep_singles", s.sweepSingles},
              {"base", s.base}}
      .dump();
}

SearchSettings settingsFromJson(const std::string& text) {
  const json j = json::parse(text);
  SearchSettings s;
  s.method = j.at("method");
  s.population = j.at("population");
  s.generations = j.at("generations");
  s.budget = j.at("budget");
  s.timeLimitSeconds = j.at("time_limit_s");
  s.seed = j.at("seed");
  s.descriptor = {j["descriptor"].at("lower"), j["descriptor"].at("increment"),
                  j["descriptor"].at("bins")};
  s.nearest = j.at("nearest");
  s.parentShare = j.at("parents");
  s.crossoverShare = j.at("crossover");
  s.weights.remove = j["weights"].at("delete");
  s.weights.insert = j["weights"].at("insert");
  s.weights.replace = j["weights"].at("replace");
  s.weights.literal = j["weights"].value("literal", 0.0);  // runs from before site edits: none
  s.weights.op = j["weights"].value("operator", 0.0);
  s.weights.hot = j["weights"].value("hot", 0.0);
  s.weights.pipeline = j["weights"].at("pipelines").get<std::map<std::string, double>>();
  s.trainCases = j.at("train_cases").get<std::vector<std::string>>();
  s.buildSlots = j.at("build_slots");
  s.racePairs = j.value("race_pairs", 0);  // runs from before the race: none
  s.maxEdits = j.value("max_edits", 0);    // runs from before the bound: none
  s.costPipelines = j.value("cost_pipelines", std::vector<std::string>{});
  s.base = j.value("base", "");
  s.localBest = j.value("local_accept", "first") == "best";  // runs from before: first
  s.localMinGain = j.value("local_min_gain", 0.0);
  s.localEachCase = j.value("local_accuracy", "incumbent") == "each_case";
  s.sweepKinds = j.value("sweep_kinds", std::vector<std::string>{"literal"});  // before: literal
  s.sweepSingles = j.value("sweep_singles", 0L);                               // before: all
  return s;
}

Search::Search(const TargetConfig& config, const Index& index, MutationDb& db, Evaluator& evaluator)
    : config_(config), index_(index), db_(db), evaluator_(evaluator) {}

int Search::start(const SearchSettings& settings, const std::string& folder) {
  const int id = create(settings, folder);
  resume(id);
  return id;
}

int Search::create(const SearchSettings& settings, const std::string& folder) {
  checkSettings(settings, config_, "search settings");
  settings_ = settings;
  if (settings_.trainCases.empty()) settings_.trainCases = casesWithRole(config_, CaseRole::Train);
  if (settings_.trainCases.empty()) throw Error(config_.path + ": no case has role train");
  if (!settings_.costPipelines.empty()) {  // refused before the run exists
    evaluator_.ensureReference(settings_.trainCases);
    checkCostPipelines(settings_.costPipelines, evaluator_.reference(settings_.trainCases.front()),
                       "search settings: cost_pipelines");
  }
  runId_ = db_.createRun(settings_.method, settings_.seed, settingsToJson(settings_), folder);
  return runId_;
}

void Search::resume(int runId) {
  const MutationDb::RunRecord run = db_.loadRun(runId);
  runId_ = runId;
  settings_ = settingsFromJson(run.settingsJson);
  trainCases_ = settings_.trainCases;
  // The reference every gain of this run is taken against (measured now if there is none).
  reference_.clear();
  evaluator_.ensureReference(trainCases_);
  for (const auto& c : trainCases_) reference_[c] = evaluator_.reference(c);
  base_ = Patch{};
  if (!settings_.base.empty()) {
    // A base whose ids the index no longer has is refused like any stale patch.
    base_ = parsePatch(settings_.base, "the run's base patch");
    const auto problems = checkPatch(base_, index_, "the run's base patch");
    if (!problems.empty()) {
      std::string all;
      for (const auto& p : problems) all += "\n  " + p;
      throw Error("the run's base patch (--from) no longer fits the index:" + all);
    }
  }
  // A reference stored before line costs were kept has none: weights.hot needs them, measure it.
  if (settings_.weights.hot > 0 &&
      std::any_of(reference_.begin(), reference_.end(),
                  [](const auto& r) { return r.second.lines.empty(); })) {
    evaluator_.measureReference(trainCases_, 1);
    for (const auto& c : trainCases_) reference_[c] = evaluator_.reference(c);
  }
  // Hot code, for weights.hot: each line's cost in the reference, summed over the training cases
  // (cost counts; checkSettings refuses weights.hot with any other cost).
  LineHeat heat;
  for (const auto& [c, m] : reference_) {
    for (const auto& [file, lines] : m.lines) {
      for (const auto& [line, cost] : lines) heat[file][line] += cost;
    }
  }
  mutator_ = std::make_unique<Mutator>(index_, settings_.weights, heat);
  mutator_->setLengthBound(base_.edits.size(), static_cast<std::size_t>(settings_.maxEdits));
  if (!base_.edits.empty()) measureBase();
  pipelines_.clear();
  for (const auto& [name, s] : reference_.begin()->second.pipelines) pipelines_.push_back(name);
  checkCostPipelines(settings_.costPipelines, reference_.begin()->second,
                     "search settings: cost_pipelines");
  archive_ = Archive();
  allValid_.clear();
  timings_.clear();
  for (auto& t : db_.frontTimings(runId)) timings_[t.hash] = t;
  const auto records = db_.generations(runId);
  if (records.empty()) {
    rng_ = Rng(settings_.seed);
    Breeding b = breeding(-1);
    population_ = makeMethod(settings_.method)->first(settings_, b);
    generation_ = 0;
    evaluations_ = cacheHits_ = individuals_ = buildFailures_ = 0;
    priorSeconds_ = 0;
    seen_.clear();
    return;
  }
  individuals_ = buildFailures_ = 0;
  seen_.clear();
  for (const auto& r : records) {
    for (const auto& j : json::parse(r.evaluatedJson)) {
      Individual i = individualFrom(j);
      seen_.insert(i.hash);
      ++individuals_;
      buildFailures_ += i.outcome == Outcome::BuildFailed;
      if (i.valid) allValid_.push_back(std::move(i));
    }
  }
  const auto& last = records.back();
  for (const auto& d : json::parse(last.archiveJson)) archive_.add(d.get<BehaviourDescriptor>());
  population_ = patchesFrom(json::parse(last.nextJson));
  rng_.restore(last.rngState);
  generation_ = last.generation + 1;
  evaluations_ = last.evaluations;
  cacheHits_ = last.cacheHits;
  priorSeconds_ = last.searchSeconds;
}

void Search::measureBase() {
  const auto results = batch_
                           ? batch_({base_}, trainCases_)
                           : evaluator_.evaluateBatch({base_}, trainCases_, settings_.buildSlots);
  if (results.size() != 1 || results[0].outcome != Outcome::Ok) {
    throw Error("the run's base patch (--from) does not evaluate ok on the training cases" +
                (results.empty() ? std::string()
                                 : ": " + toString(results[0].outcome) + " " + results[0].detail));
  }
  for (const auto& c : results[0].cases) reference_[c.caseName] = c.metrics;
}

Patch Search::randomPatch(int edits) {
  Patch p = base_;
  for (int k = 0; k < edits; ++k) p = mutator_->mutate(p, rng_);
  return p;
}

std::vector<Individual> Search::evaluate(const std::vector<Patch>& patches) {
  const auto results = batch_
                           ? batch_(patches, trainCases_)
                           : evaluator_.evaluateBatch(patches, trainCases_, settings_.buildSlots);
  if (results.size() != patches.size())
    throw Error("the batch evaluation returned the wrong number of evaluations");
  std::vector<Individual> out;
  screenedOut_ = shared_ = 0;
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const Evaluation& e = results[k];
    Individual i;
    i.patch = patches[k];
    i.hash = e.hash;
    i.outcome = e.outcome;
    i.valid = e.outcome == Outcome::Ok && e.cases.size() == trainCases_.size();
    if (!seen_.insert(e.hash).second) {
      ++cacheHits_;
    } else {
      ++evaluations_;
      shared_ += e.cached;
    }
    screenedOut_ += !e.cached && !e.screen.empty() && e.cases.empty();
    if (i.valid) {
      for (const auto& c : e.cases) {
        i.gains.push_back(gains(reference_.at(c.caseName), c.metrics, c.caseName,
                                config_.accuracyObjective.higherIsBetter, settings_.costPipelines));
      }
      i.objectives = meanGains(i.gains);
      i.descriptor = describe(i.gains, pipelines_, settings_.descriptor);
    }
    out.push_back(std::move(i));
  }
  return out;
}

Selection selectParents(const std::vector<Individual>& evaluated, const SearchSettings& s) {
  return makeMethod(s.method)->select(evaluated, s);
}

Breeding Search::breeding(int generation) {
  return {rng_,
          *mutator_,
          settings_.crossoverShare,
          [this](int edits) { return randomPatch(edits); },
          generation,
          allValid_};
}

std::vector<Patch> Search::nextPopulation(std::vector<Individual>& evaluated) {
  Breeding b = breeding(generation_);
  return makeMethod(settings_.method)->next(evaluated, settings_, b);
}

// Each member of the front (on cost) with a positive cost gain and no timing yet is A/B-timed; one
// raced out leaves the front, which may let others in: until every member with a gain is timed.
void Search::timeFront(GenerationSummary& summary) {
  if (settings_.racePairs <= 0) return;
  for (bool again = true; again;) {
    again = false;
    for (const Individual& m : paretoMembers()) {
      if (m.objectives.cost <= 0 || timings_.count(m.hash)) continue;
      FrontTiming t = timer_(m, trainCases_, settings_.racePairs);
      t.hash = m.hash;
      t.generation = generation_;
      db_.storeFrontTiming(runId_, t);
      timings_[m.hash] = t;
      ++summary.timed;
      if (t.racedOut) {
        ++summary.racedOut;
        again = true;
        break;
      }
    }
  }
}

void Search::run(const std::function<void(const GenerationSummary&)>& progress) {
  if (settings_.racePairs > 0 && !timer_)
    throw Error("search settings: race_pairs needs a front timer (kf-search sets one)");
  const auto start = std::chrono::steady_clock::now();
  const auto here = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (generation_ < settings_.generations) {
    if (population_.empty()) break;  // the method has nothing left to try (a finished sweep)
    if (settings_.budget > 0 && evaluations_ >= settings_.budget) break;
    // (The run's time, over every piece of it: a resumed run does not start its limit again.)
    if (settings_.timeLimitSeconds > 0 && priorSeconds_ + here() >= settings_.timeLimitSeconds)
      break;
    std::vector<Individual> evaluated = evaluate(population_);
    GenerationSummary summary;
    summary.generation = generation_;
    summary.generations = settings_.generations;
    summary.screenedOut = screenedOut_;
    summary.shared = shared_;
    for (auto& i : evaluated) {
      if (i.valid) archive_.add(i.descriptor);  // the current population is in the archive
    }
    for (auto& i : evaluated) {
      if (i.valid) i.novelty = archive_.novelty(i.descriptor, settings_.nearest);
      summary.valid += i.valid;
      summary.buildFailed += i.outcome == Outcome::BuildFailed;
    }
    individuals_ += static_cast<long>(evaluated.size());
    buildFailures_ += summary.buildFailed;
    for (const auto& i : evaluated) {
      if (i.valid) allValid_.push_back(i);
    }
    std::vector<Patch> next = nextPopulation(evaluated);
    MutationDb::GenerationRecord rec;
    rec.generation = generation_;
    json ev = json::array();
    for (const auto& i : evaluated) ev.push_back(individualJson(i));
    json arch = json::array();
    for (const auto& d : archive_.items()) arch.push_back(d);
    rec.evaluatedJson = ev.dump();
    rec.archiveJson = arch.dump();
    rec.nextJson = patchesJson(next).dump();
    rec.rngState = rng_.state();
    rec.evaluations = evaluations_;
    rec.cacheHits = cacheHits_;
    rec.searchSeconds = priorSeconds_ + here();
    db_.storeGeneration(runId_, rec, individualRows(evaluated));
    timeFront(summary);
    population_ = std::move(next);
    ++generation_;
    summary.evaluations = evaluations_;
    summary.cacheHits = cacheHits_;
    summary.compileRate =
        individuals_ ? 1.0 - static_cast<double>(buildFailures_) / static_cast<double>(individuals_)
                     : 1.0;
    for (const auto& i : allValid_) {
      summary.bestCost = std::max(summary.bestCost, i.objectives.cost);
      summary.bestAccuracy = std::max(summary.bestAccuracy, i.objectives.accuracy);
    }
    summary.seconds = here();
    summary.runSeconds = priorSeconds_ + summary.seconds;
    if (progress) progress(summary);
  }
}

std::vector<Individual> paretoOf(const std::vector<Individual>& valid) {
  std::vector<const Individual*> unique;
  std::set<std::string> seen;
  for (const auto& i : valid) {
    if (i.valid && seen.insert(i.hash).second) unique.push_back(&i);
  }
  std::vector<Objectives> objs;
  for (const auto* i : unique) objs.push_back(i->objectives);
  std::vector<Individual> out;
  for (int k : paretoFront(objs)) out.push_back(*unique[k]);
  std::sort(out.begin(), out.end(), [](const Individual& a, const Individual& b) {
    return a.objectives.cost > b.objectives.cost;
  });
  return out;
}

std::vector<Individual> elitesOf(const std::vector<Individual>& valid) {
  std::map<BehaviourDescriptor, const Individual*> cells;
  for (const auto& i : valid) {
    if (!i.valid) continue;
    const Individual*& e = cells[i.descriptor];
    if (!e || i.objectives.cost > e->objectives.cost) e = &i;
  }
  std::vector<Individual> out;
  for (const auto& [d, e] : cells) out.push_back(*e);
  return out;
}

std::vector<Individual> Search::paretoMembers() const {
  if (timings_.empty()) return paretoOf(allValid_);
  std::vector<Individual> kept;
  for (const auto& i : allValid_) {
    const auto t = timings_.find(i.hash);
    if (t == timings_.end() || !t->second.racedOut) kept.push_back(i);
  }
  return paretoOf(kept);
}

}  // namespace kfgi
