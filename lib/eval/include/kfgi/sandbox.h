// Running untrusted variant code: its own process group and, where the machine allows it, its
// own PID, mount and network namespaces (read-only file system but for its workspace, which is
// also its TMPDIR; no network), as a user id of its own (none of the machine's
// users), under resource limits; killed whole on timeout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kfgi {

struct SandboxLimits {
  double timeoutSeconds = 60;
  std::uint64_t addressSpaceBytes = 4ull << 30, cpuSeconds = 600, fileSizeBytes = 256ull << 20;
  int processes = 64;
  std::size_t keepOutputBytes = 4096;  // how much of the end of stdout/stderr to return
  std::vector<std::string> env;        // KEY=VALUE beside PATH, HOME, TMPDIR and LANG
};

struct SandboxResult {
  // StartFailed: the sandbox could not start the program (fork, setuid, chdir, execve...);
  // stderrTail then says which step failed and why.
  enum class End { Exited, Signaled, TimedOut, StartFailed };
  End end = End::StartFailed;
  int exitCode = 0, signal = 0;
  double wallSeconds = 0;
  double cpuSeconds = 0;  // user + system time of the program and the processes it waited for
  std::string stdoutTail, stderrTail;
  std::string containment;  // what contained it, e.g. "namespaces(pid,mount,net)+read-only fs+own
                            // uid+rlimits"
};

// Runs argv[0] (an absolute path) in `workdir`. Output goes to files in workdir.
SandboxResult runSandboxed(const std::vector<std::string>& argv, const std::string& workdir,
                           const SandboxLimits& limits);

}  // namespace kfgi
