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

#include "kfgi/error.h"
#include "kfgi/eval.h"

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
      argv.insert(argv.end(), {"--sshloginfile", ssh_});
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

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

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

std::vector<Evaluation> evaluateWithWorkers(Executor& executor, const WorkerCommand& w,
                                            const std::vector<std::string>& patchFiles,
                                            bool onePerPatch) {
  namespace fs = std::filesystem;
  auto jobFor = [&](const std::vector<std::string>& paths) {
    std::vector<std::string> job = {
        w.kfEval,  "--config", fs::absolute(w.config).string(), "--db", fs::absolute(w.db).string(),
        "--worker"};
    for (const auto& p : paths) job.insert(job.end(), {"--patch", fs::absolute(p).string()});
    for (const auto& c : w.cases) job.insert(job.end(), {"--case", c});
    if (w.jobs > 0) job.insert(job.end(), {"--jobs", std::to_string(w.jobs)});
    if (w.keep) job.push_back("--keep");
    return job;
  };
  std::vector<std::vector<std::string>> commands;
  if (onePerPatch) {
    for (const auto& p : patchFiles) commands.push_back(jobFor({p}));
  } else if (!patchFiles.empty()) {
    commands.push_back(jobFor(patchFiles));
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

}  // namespace kfgi
