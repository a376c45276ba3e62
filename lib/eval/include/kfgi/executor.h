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

// kind: "local" or "parallel"; jobs <= 0 means the number of cores.
std::unique_ptr<Executor> makeExecutor(const std::string& kind, int jobs, const std::string& sshLoginFile = "");

}  // namespace kfgi
