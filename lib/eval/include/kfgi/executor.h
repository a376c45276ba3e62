// Executors run the same per-variant command (kf-eval --worker ...) and return what each
// printed: a local pool of processes, or GNU Parallel (locally, or on many machines through
// --sshloginfile).
#pragma once

#include <iosfwd>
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

// kind: "local" or "parallel"; jobs <= 0 means the number of cores.
std::unique_ptr<Executor> makeExecutor(const std::string& kind, int jobs,
                                       const std::string& sshLoginFile = "");

struct Evaluation;
struct Patch;
struct Index;

// The worker protocol, written and read here only:
//   kf-eval --worker --config C --db D [--case N]... [--jobs J] [--keep] --patch P...
// evaluates the patch files in one process, against one target config and one mutation database
// (which workers on other machines must reach at the same path), and prints one evaluation as
// JSON per line, in the order of the patches.
struct WorkerCommand {
  std::string kfEval, config, db;
  std::vector<std::string> cases;  // empty: every case
  int jobs = 0;                    // build slots of each worker; 0: its default
  bool keep = false;
  // The command line for these patch files (kfEval first, the paths made absolute).
  std::vector<std::string> toArgs(const std::vector<std::string>& patchFiles) const;
};
struct WorkerJob {
  WorkerCommand command;
  std::vector<std::string> patchFiles;
};
// A worker's job from the arguments after `--worker` (toArgs read back); throws Error naming an
// unknown or incomplete argument.
WorkerJob workerJobFromArgs(const std::vector<std::string>& args);
// What `kf-eval --worker` does: evaluates the job's patches here and prints their evaluations.
void runWorker(const WorkerJob& job, std::ostream& out);

// Called first by a worker: it is killed when the process that started it ends (an executor,
// GNU Parallel, a shell), and exits at once when that has already happened.
void workerEndsWithParent();

// onePerPatch false: one job for the whole batch (its builds overlap, its timed runs do not);
// true: one job per patch, so that GNU Parallel can spread them over machines. One Evaluation
// per patch file, in order; throws when a job fails or returns the wrong number of lines.
std::vector<Evaluation> evaluateWithWorkers(Executor& executor, const WorkerCommand& worker,
                                            const std::vector<std::string>& patchFiles,
                                            bool onePerPatch);

// A search's batch on workers, one job per distinct variant: each is written as a patch file
// under dir (made and removed here); a patch with the same code as an earlier one shares its
// evaluation, marked cached.
std::vector<Evaluation> evaluatePatchesWithWorkers(Executor& executor, const WorkerCommand& worker,
                                                   const std::vector<Patch>& patches,
                                                   const Index& index, const std::string& dir);

}  // namespace kfgi
