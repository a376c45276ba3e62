#include "kfgi/executor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "kfgi/config.h"
#include "kfgi/db.h"
#include "kfgi/error.h"
#include "kfgi/eval.h"
#include "kfgi/patch.h"
#include "kfgi/shell.h"
#include "kfgi/text_file.h"

namespace kfgi {

namespace {

// Runs argv with stdout captured. The child gets SIGTERM when the thread that started it ends
// (this process killed, say), so that a worker, or GNU Parallel with its jobs, never outlives
// the evaluator that waits for it.
JobOutput runCapture(const std::vector<std::string>& argv, const std::string& stdinFile = "") {
  JobOutput r;
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) return r;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    dup2(out[1], 1);
    if (!stdinFile.empty()) {
      const int in = open(stdinFile.c_str(), O_RDONLY);
      if (in < 0) _exit(127);
      dup2(in, 0);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out[1]);
  if (pid > 0) {
    char buf[65536];
    for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;)
      r.out.append(buf, static_cast<std::size_t>(n));
  }
  close(out[0]);
  if (pid < 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (r.exitCode == 127 && r.out.empty()) r.exitCode = -1;  // could not be started
  return r;
}

int defaultJobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

class LocalExecutor final : public Executor {
 public:
  explicit LocalExecutor(int jobs) : jobs_(defaultJobs(jobs)) {}
  std::string name() const override { return "local(" + std::to_string(jobs_) + ")"; }
  std::vector<JobOutput> run(const std::vector<std::vector<std::string>>& commands) override {
    std::vector<JobOutput> results(commands.size());
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < jobs_; ++w) {
      pool.emplace_back([&] {
        for (std::size_t i; (i = next++) < commands.size();) results[i] = runCapture(commands[i]);
      });
    }
    for (auto& t : pool) t.join();
    return results;
  }

 private:
  int jobs_;
};

class ParallelExecutor final : public Executor {
 public:
  ParallelExecutor(int jobs, std::string sshLoginFile)
      : jobs_(defaultJobs(jobs)), ssh_(std::move(sshLoginFile)) {}
  std::string name() const override {
    return "parallel(" + std::to_string(jobs_) + (ssh_.empty() ? "" : ", " + ssh_) + ")";
  }
  std::vector<JobOutput> run(const std::vector<std::vector<std::string>>& commands) override {
    // One command line per job; --tagstring {#} numbers each output line with its job.
    const std::string jobsFile = (std::filesystem::temp_directory_path() /
                                  ("kfgi-parallel-" + std::to_string(getpid()) + ".txt"))
                                     .string();
    {
      std::ofstream f(jobsFile);
      for (const auto& argv : commands) {
        std::string line;
        for (const auto& a : argv) {
          if (!line.empty()) line += ' ';
          line += shellQuote(a);
        }
        // A job that prints nothing or fails still gives one numbered line.
        f << line << " || echo '{\"kfgi_job_failed\": true}'\n";
      }
    }
    std::vector<std::string> argv = {"parallel", "--will-cite", "-k",
                                     "--halt",   "never",       "--tagstring",
                                     "{#}",      "-j",          std::to_string(jobs_)};
    // ":" is the local machine as an sshlogin: the same path as for remote machines.
    if (ssh_.empty()) {
      argv.insert(argv.end(), {"-S", ":"});
    } else {
      // A machine lost mid-run (its job fails: ssh ends 255) costs no evaluation: GNU Parallel
      // runs the job again on another machine, where the results its first try stored are
      // cache hits.
      argv.insert(argv.end(), {"--sshloginfile", ssh_, "--retries", "3"});
    }
    const JobOutput all = runCapture(argv, jobsFile);
    std::filesystem::remove(jobsFile);
    if (all.exitCode < 0)
      throw Error("GNU Parallel could not be started (is the 'parallel' package installed?)");
    std::vector<JobOutput> results(commands.size());
    std::istringstream in(all.out);
    for (std::string line; std::getline(in, line);) {
      const auto tab = line.find('\t');
      if (tab == std::string::npos) continue;
      const std::size_t job = std::stoul(line.substr(0, tab));
      if (job < 1 || job > results.size()) continue;
      JobOutput& r = results[job - 1];
      const std::string text = line.substr(tab + 1);
      if (text.find("\"kfgi_job_failed\"") != std::string::npos) {
        r.exitCode = 1;
        continue;
      }
      r.out += text + "\n";
      if (r.exitCode < 0) r.exitCode = 0;
    }
    return results;
  }

 private:
  int jobs_;
  std::string ssh_;
};

}  // namespace

std::unique_ptr<Executor> makeExecutor(const std::string& kind, int jobs,
                                       const std::string& sshLoginFile) {
  if (kind == "local") return std::make_unique<LocalExecutor>(jobs);
  if (kind == "parallel") return std::make_unique<ParallelExecutor>(jobs, sshLoginFile);
  throw Error("unknown executor '" + kind + "' (expected local or parallel)");
}

void workerEndsWithParent() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() == 1) throw Error("the process that started this worker has ended");
}

std::vector<std::string> WorkerCommand::toArgs(const std::vector<std::string>& patchFiles) const {
  namespace fs = std::filesystem;
  std::vector<std::string> job = {kfEval,     "--worker",
                                  "--config", fs::absolute(config).string(),
                                  "--db",     fs::absolute(db).string()};
  for (const auto& c : cases) job.insert(job.end(), {"--case", c});
  if (jobs > 0) job.insert(job.end(), {"--jobs", std::to_string(jobs)});
  if (keep) job.push_back("--keep");
  for (const auto& p : patchFiles) job.insert(job.end(), {"--patch", fs::absolute(p).string()});
  return job;
}

WorkerJob workerJobFromArgs(const std::vector<std::string>& args) {
  WorkerJob job;
  WorkerCommand& w = job.command;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--keep") {
      w.keep = true;
      continue;
    }
    if (a != "--config" && a != "--db" && a != "--case" && a != "--jobs" && a != "--patch")
      throw Error("--worker: unknown argument '" + a + "'");
    if (i + 1 == args.size()) throw Error("--worker: " + a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--config") w.config = v;
    if (a == "--db") w.db = v;
    if (a == "--case") w.cases.push_back(v);
    if (a == "--patch") job.patchFiles.push_back(v);
    if (a == "--jobs") {
      std::size_t used = 0;
      try {
        w.jobs = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;  // not a number: refused below
      }
      if (used != v.size() || w.jobs < 1) throw Error("--worker: --jobs '" + v + "': not a count");
    }
  }
  if (w.config.empty() || w.db.empty()) throw Error("--worker: needs --config and --db");
  return job;
}

void runWorker(const WorkerJob& job, std::ostream& out) {
  const WorkerCommand& w = job.command;
  const TargetConfig cfg = loadTargetConfig(w.config);
  MutationDb db = MutationDb::open(w.db, false);
  const Index index = db.loadIndex();
  Evaluator ev(cfg, index, db);
  ev.keepWorkspaces(w.keep);
  std::vector<Patch> patches;
  for (const auto& path : job.patchFiles) patches.push_back(loadCheckedPatch(path, index, db));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int buildSlots = w.jobs > 0 ? w.jobs : std::max(1, cores - 1);  // one core kept for timing
  for (const auto& e : ev.evaluateBatch(patches, w.cases, buildSlots))
    out << evaluationToJson(e) << "\n";
  out.flush();
}

std::vector<Evaluation> evaluateWithWorkers(Executor& executor, const WorkerCommand& w,
                                            const std::vector<std::string>& patchFiles,
                                            bool onePerPatch) {
  std::vector<std::vector<std::string>> commands;
  if (onePerPatch) {
    for (const auto& p : patchFiles) commands.push_back(w.toArgs({p}));
  } else if (!patchFiles.empty()) {
    commands.push_back(w.toArgs(patchFiles));
  }
  std::vector<Evaluation> results;
  for (const JobOutput& out : executor.run(commands)) {
    if (out.exitCode != 0) {
      throw Error("an evaluation job (" + executor.name() + ") failed with exit " +
                  std::to_string(out.exitCode));
    }
    std::istringstream lines(out.out);
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) results.push_back(evaluationFromJson(line));
    }
  }
  if (results.size() != patchFiles.size()) {
    throw Error("the executor " + executor.name() + " returned " + std::to_string(results.size()) +
                " evaluations for " + std::to_string(patchFiles.size()) + " patches");
  }
  return results;
}

std::vector<Evaluation> evaluatePatchesWithWorkers(Executor& executor, const WorkerCommand& worker,
                                                   const std::vector<Patch>& patches,
                                                   const Index& index, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> hashes;
  for (const auto& p : patches) hashes.push_back(applyPatch(p, index).hash);
  const std::vector<int> first = firstWithSameHash(hashes);
  std::vector<std::string> files;
  std::vector<std::size_t> slot(patches.size());  // patch k's job
  for (std::size_t k = 0; k < patches.size(); ++k) {
    if (first[k] >= 0) {
      slot[k] = slot[static_cast<std::size_t>(first[k])];
      continue;
    }
    slot[k] = files.size();
    files.push_back((fs::path(dir) / (std::to_string(files.size()) + ".patch")).string());
    writeTextFile(files.back(), printPatch(patches[k], &index));
  }
  const std::vector<Evaluation> distinct = evaluateWithWorkers(executor, worker, files, true);
  std::vector<Evaluation> out;
  for (std::size_t k = 0; k < patches.size(); ++k) {
    out.push_back(distinct[slot[k]]);
    if (first[k] >= 0) out.back().cached = true;
  }
  fs::remove_all(dir);
  return out;
}

}  // namespace kfgi
