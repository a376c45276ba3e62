// The search: GISMOE with Novelty Search (the seed's algorithm), NSGA-II on (cost gain, accuracy
// gain) as the objective-based baseline, random search, first-improvement local search, the sweep
// of single edits and MAP-Elites (one file each behind src/method.h); behaviour descriptors,
// novelty, Pareto fronts.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "kfgi/eval.h"
#include "kfgi/objectives.h"
#include "kfgi/patch.h"

namespace kfgi {

struct DescriptorSettings {
  double lower = -45, increment = 10;
  int bins = 18;  // N: bins run 0..N
};

// clamp(ceil((gain - lower) / increment), 0, N)
int gainBin(double gain, const DescriptorSettings& s);

using BehaviourDescriptor = std::vector<int>;
// (q + p) x l bins: for each training case in order, the accuracy gain then each pipeline's gain
// (pipelines in the given order).
BehaviourDescriptor describe(const std::vector<CaseGains>& trainGains,
                             const std::vector<std::string>& pipelines,
                             const DescriptorSettings& s);
int manhattan(const BehaviourDescriptor& a, const BehaviourDescriptor& b);

// Every descriptor generated so far. Novelty: the mean Manhattan distance to the archive, or to
// its k nearest when k > 0.
class Archive {
 public:
  void add(const BehaviourDescriptor& d) { items_.push_back(d); }
  double novelty(const BehaviourDescriptor& d, int k = 0) const;
  const std::vector<BehaviourDescriptor>& items() const { return items_; }

 private:
  std::vector<BehaviourDescriptor> items_;
};

bool dominates(const Objectives& a, const Objectives& b);
// The search's objectives: mean total cost gain (kfusion: EXT) and mean accuracy gain (kfusion:
// ATE) over the cases.
Objectives meanGains(const std::vector<CaseGains>& gains);
// Fronts of indices, best first (NSGA-II's fast non-dominated sort).
std::vector<std::vector<int>> nondominatedSort(const std::vector<Objectives>& points);
// Crowding distance of each member of one front (same order as `front`).
std::vector<double> crowdingDistance(const std::vector<int>& front,
                                     const std::vector<Objectives>& points);
// Indices of the non-dominated points.
std::vector<int> paretoFront(const std::vector<Objectives>& points);

struct SearchSettings {
  std::string method = "novelty";  // novelty, objective (NSGA-II) or random
  int population = 20, generations = 200;
  long budget = 0;              // evaluations (variants new to the run); 0: no limit
  double timeLimitSeconds = 0;  // 0: no limit
  std::uint64_t seed = 1;
  DescriptorSettings descriptor;
  int nearest = 0;              // k of the k-nearest novelty; 0: the whole archive
  double parentShare = 0.5;     // the best this share by novelty are parents
  double crossoverShare = 0.5;  // of the children, this share by crossover, the rest by mutation
  MutationWeights weights;
  std::vector<std::string> trainCases;  // empty: every case with role train
  int buildSlots = 1;
  // Members entering the front with a positive cost gain are A/B-timed with this many
  // interleaved pairs on the training cases as they enter; those slower beyond noise leave the
  // front (not the population: the cost drives parents). 0: none.
  int racePairs = 0;
  // The bound on a patch's own edits (those beyond the base's); 0: none. The seed's first
  // individual held 48 edits.
  int maxEdits = 48;
  // The pipelines whose summed cost is the cost objective (the gain of their sum); empty: all of
  // them. kfusion's search configs name SLAMBench's computation (rendering left out), which is
  // what confirmation claims.
  std::vector<std::string> costPipelines;
  // Local search (--local): accept the best improving neighbour of a generation instead of the
  // first (local_accept: best), and only one that gains at least this many percentage points of
  // cost over the incumbent (local_min_gain).
  bool localBest = false;
  double localMinGain = 0;
  // Local search's accuracy bound: false, the mean accuracy gain no lower than the incumbent's
  // (local_accuracy: incumbent); true, every training case's accuracy no worse than the base's
  // (local_accuracy: each_case), so an edit that buys accuracy on one case cannot pay for a loss
  // on another, and accuracy an earlier edit bought may be spent again.
  bool localEachCase = false;
  // The sweep's (--sweep) single edits, by kind: literal (the parameter-tuning baseline, the
  // default), operator (every operator site at each other operator of its class), delete (every
  // statement the rules let go). sweep_kinds: [literal, operator, delete] makes the sweep an
  // exhaustive first-order neighbourhood in order of heat.
  std::vector<std::string> sweepKinds = {"literal"};
  // How many of the sweep's singles (hottest first) run before the greedy combination starts;
  // 0: all of them. With every kind the neighbourhood holds well over a thousand singles, and a
  // sweep cut short by its budget never combined the good ones it found.
  long sweepSingles = 0;
  // A patch (its text) the run starts from (kf-search --from): applied first to every member,
  // its variant the reference the run's gains are taken against; the members are whole patches,
  // the base's edits first. Empty: the unmodified program.
  std::string base;
};
std::string settingsToJson(const SearchSettings& s);
// Refuses settings a search cannot run with, naming the setting (as `where` calls it, e.g. the
// search config's path) and the allowed range; train cases must be cases of `target`.
void checkSettings(const SearchSettings& s, const TargetConfig& target, const std::string& where);

// configs/search*.yaml: the target config (relative to the search config) and the settings.
struct SearchConfig {
  std::string targetConfig;
  SearchSettings settings;
  std::string method;  // the method the file names, "" when it names none
};
// A search config; a target config (one with `run` and `cases`) stands for the default settings
// on that target.
SearchConfig loadSearchConfig(const std::string& path);
SearchSettings settingsFromJson(const std::string& json);

struct Individual {
  Patch patch;
  std::string hash;
  Outcome outcome = Outcome::Ok;
  bool valid = false;  // evaluated ok on every training case: it has a descriptor
  std::vector<CaseGains> gains;
  Objectives objectives;
  BehaviourDescriptor descriptor;
  double novelty = 0;
};

// Who may be a parent: only valid individuals, ever. novelty: the best `parentShare` of the
// population by novelty; objective: NSGA-II's survivors (one per variant) by front, then
// crowding, with their rank and crowding distance for the tournament. Indices into `evaluated`.
struct Selection {
  std::vector<int> parents, rank;
  std::vector<double> crowding;
};
Selection selectParents(const std::vector<Individual>& evaluated, const SearchSettings& settings);

// The non-dominated ones among `valid` on (cost, accuracy), one per variant, best cost first.
std::vector<Individual> paretoOf(const std::vector<Individual>& valid);

// MAP-Elites' archive: for each behaviour descriptor (cell) among `valid`, the individual with
// the highest cost gain (the first of equals), in the order of the cells. Its QD score is the
// sum of their cost gains.
std::vector<Individual> elitesOf(const std::vector<Individual>& valid);

// A generation's individuals as stored (GenerationRecord::evaluatedJson).
std::vector<Individual> individualsFromJson(const std::string& json);
// The rows of the database's individuals table for a generation's individuals, in order.
std::vector<MutationDb::IndividualRecord> individualRows(const std::vector<Individual>& evaluated);

struct GenerationSummary {
  int generation = 0, generations = 0;
  long evaluations = 0, cacheHits = 0, valid = 0,
       buildFailed = 0;  // valid, buildFailed: this generation
  long timed = 0,
       racedOut = 0;       // front members A/B-timed after this generation, and how many left it
  long screenedOut = 0;    // this generation: variants a screen case rejected (train cases not run)
  long shared = 0;         // this generation: evaluations answered by results stored before the run
  double compileRate = 1;  // share of all individuals so far whose variant built
  double bestCost = 0, bestAccuracy = 0, seconds = 0;  // seconds: this process's so far
  double runSeconds = 0;  // the run's so far, every process that ran it (what time_limit_s limits)
};

// How the search has a batch of patches evaluated on the training cases: one Evaluation per
// patch, in order. The default is the Evaluator's own batch (builds ahead, timed runs one at a
// time).
using BatchEvaluation = std::function<std::vector<Evaluation>(
    const std::vector<Patch>& patches, const std::vector<std::string>& cases)>;

// How a member entering the front is A/B-timed (race_pairs): `pairs` interleaved pairs on the
// cases; the verdict's hash and generation are the search's to fill. lib/report's timeOnCases
// is the one kf-search uses.
using FrontTiming = MutationDb::FrontTiming;
using FrontTimer = std::function<FrontTiming(const Individual& member,
                                             const std::vector<std::string>& cases, int pairs)>;

struct Breeding;  // lib/search/src/method.h

// A run: everything it does is in the database when each generation completes, so a killed run
// resumes from the last completed generation and, with the same seed, ends as an uninterrupted one.
class Search {
 public:
  Search(const TargetConfig& config, const Index& index, MutationDb& db, Evaluator& evaluator);
  int start(const SearchSettings& settings,
            const std::string& folder);  // create + resume; returns its id
  int create(const SearchSettings& settings,
             const std::string& folder);  // store a new run, nothing else
  void resume(int runId);                 // continue a stored run
  void setBatchEvaluation(BatchEvaluation f) { batch_ = std::move(f); }
  void setFrontTimer(FrontTimer f) { timer_ = std::move(f); }  // needed when race_pairs > 0
  // Runs generations until the settings' end; calls `progress` after each.
  void run(const std::function<void(const GenerationSummary&)>& progress);
  const std::vector<Individual>& allValid() const { return allValid_; }
  // The front on the cost gains, less the members raced out by A/B timing.
  std::vector<Individual> paretoMembers() const;
  // Every A/B timing of the run so far, by variant hash (race_pairs).
  const std::map<std::string, FrontTiming>& frontTimings() const { return timings_; }
  const Archive& archive() const { return archive_; }
  const std::vector<Patch>& population() const { return population_; }
  int runId() const { return runId_; }
  const TargetConfig& config() const { return config_; }
  int completedGenerations() const { return generation_; }
  long evaluations() const { return evaluations_; }
  double runSeconds() const { return priorSeconds_; }  // the run's own seconds before this process
  const SearchSettings& settings() const { return settings_; }

 private:
  std::vector<Individual> evaluate(const std::vector<Patch>& patches);
  std::vector<Patch> nextPopulation(std::vector<Individual>& evaluated);
  // What the methods make children with, after `generation` (-1: before the first).
  Breeding breeding(int generation);
  void timeFront(GenerationSummary& summary);
  Patch randomPatch(int edits);
  // The base patch's metrics on the training cases: the reference of a run --from it.
  void measureBase();

  const TargetConfig& config_;
  const Index& index_;
  MutationDb& db_;
  Evaluator& evaluator_;
  SearchSettings settings_;
  std::unique_ptr<Mutator> mutator_;
  Rng rng_{1};
  int runId_ = 0, generation_ = 0;  // completed generations
  std::vector<Patch> population_;   // to be evaluated next
  Patch base_;                      // settings_.base, parsed and checked
  Archive archive_;
  std::vector<Individual> allValid_;
  long evaluations_ = 0, cacheHits_ = 0, individuals_ = 0, buildFailures_ = 0;
  double priorSeconds_ = 0;  // the run's own seconds before this process (time_limit_s counts them)
  std::vector<std::string> trainCases_, pipelines_;
  long screenedOut_ = 0;  // in the last evaluated batch (not counting cache hits)
  // The variants this run has evaluated: a variant new to the run counts as an evaluation (of the
  // budget) even when a result stored before the run (another run's, say) answers it, so a run's
  // course does not depend on what else the database holds; a repeat within the run is a cache hit.
  std::set<std::string> seen_;
  long shared_ = 0;  // in the last evaluated batch: evaluations that stored results answered
  std::map<std::string, CaseMetrics> reference_;
  BatchEvaluation batch_;
  FrontTimer timer_;
  std::map<std::string, FrontTiming> timings_;
};

}  // namespace kfgi
