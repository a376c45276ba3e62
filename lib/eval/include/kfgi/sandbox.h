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
  // Wall-clock seconds; for a program held back by the machine's load (runnable, or a quarter of
  // its time waiting for a CPU), CPU seconds, up to four times as long in wall-clock time.
  double timeoutSeconds = 60;
  std::uint64_t addressSpaceBytes = 4ull << 30, cpuSeconds = 600, fileSizeBytes = 256ull << 20;
  int processes = 64;
  std::size_t keepOutputBytes = 4096;  // how much of the end of stdout/stderr to return
  std::vector<std::string> env;        // KEY=VALUE beside PATH, HOME, TMPDIR and LANG
};

struct SandboxResult {
  // StartFailed: the sandbox could not start the program (fork, setuid, chdir, execve...);
  // stderrTail then says which step failed and why. MonitorLost: the sandbox's own processes
  // died while the program ran (killed from outside), so how the program would have ended is
  // unknown; the program is killed with them.
  enum class End { Exited, Signaled, TimedOut, StartFailed, MonitorLost };
  End end = End::StartFailed;
  int exitCode = 0, signal = 0;
  double wallSeconds = 0;
  double cpuSeconds = 0;  // user + system time of the program and the processes it waited for
  // Of a run killed at its timeout, read from /proc just before the kill, over the program and
  // every process below it: cpuSeconds is their CPU time so far and waitSeconds how long their
  // threads waited on a run queue for a CPU; runnable whether one of those threads was runnable
  // (on a CPU or waiting for one) at the kill; usageKnown says whether /proc could tell.
  double waitSeconds = 0;
  bool runnable = false;
  bool usageKnown = false;
  // Killed by SIGKILL while the kernel's out-of-memory killer killed a process (its count in
  // /proc/vmstat rose during the run): the machine ran out of memory, and the kill says nothing
  // about the program (its own limit, the address space, makes an allocation fail instead).
  bool machineOutOfMemory = false;
  std::string stdoutTail, stderrTail;
  std::string containment;  // what contained it, e.g. "namespaces(pid,mount,net)+read-only fs+own
                            // uid+rlimits"
};

// Whether a run killed at its timeout was starved by the machine's load rather than slow: it had
// less than its timeout in CPU time (a program held back by load gets its timeout in CPU time,
// up to four timeouts of wall-clock time: one killed short of it was held back for longer), and
// its processes waited on a run queue for a quarter of the time it ran or more (of four timeouts
// at most: on a loaded machine the sandbox's own set-up, before the program starts, can take
// long, and the program waits only from its start), or were runnable at the kill having had
// almost no CPU (the kernel adds a thread's wait to its count only when it gets a CPU). Such a
// kill says nothing about the program (a busy loop uses its CPU, a sleeping program does not
// wait on a run queue), so it must not be stored.
bool starvedByLoad(const SandboxResult& r, double timeoutSeconds);

// How many processes the kernel's out-of-memory killer has killed since boot (/proc/vmstat
// oom_kill, a memory cgroup's kills included); -1 when the kernel does not say.
long oomKillCount();

// Runs argv[0] (an absolute path) in `workdir`. Output goes to files in workdir.
SandboxResult runSandboxed(const std::vector<std::string>& argv, const std::string& workdir,
                           const SandboxLimits& limits);

}  // namespace kfgi
