// Executors run the same per-variant command (kf-eval --worker ...) and return what each
// printed: a local pool of processes, or GNU Parallel (locally, or on many machines through
// --sshloginfile).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace kfgi {

struct JobOutput {
  int exitCode = -1;
  std::string out;  // stdout
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::vector<JobOutput> run(const std::vector<std::vector<std::string>>& commands) = 0;
  virtual std::string name() const = 0;
};

// s as one word for /bin/sh ('...' with embedded quotes escaped).
std::string shellQuote(const std::string& s);

// kind: "local" or "parallel"; jobs <= 0 means the number of cores.
std::unique_ptr<Executor> makeExecutor(const std::string& kind, int jobs,
                                       const std::string& sshLoginFile = "");

struct Evaluation;
// The per-variant command both kf-eval and kf-search hand an executor: `kf-eval --worker` on
// patch files, against one target config and one mutation database (which workers on other
// machines must reach at the same path).
struct WorkerCommand {
  std::string kfEval, config, db;
  std::vector<std::string> cases;  // empty: every case
  int jobs = 0;                    // build slots of each worker; 0: its default
  bool keep = false;
};
// onePerPatch false: one job for the whole batch (its builds overlap, its timed runs do not);
// true: one job per patch, so that GNU Parallel can spread them over machines. One Evaluation
// per patch file, in order; throws when a job fails or returns the wrong number of lines.
// Called first by a worker: it is killed when the process that started it ends (an executor,
// GNU Parallel, a shell), and exits at once when that has already happened.
void workerEndsWithParent();

std::vector<Evaluation> evaluateWithWorkers(Executor& executor, const WorkerCommand& worker,
                                            const std::vector<std::string>& patchFiles,
                                            bool onePerPatch);

}  // namespace kfgi
