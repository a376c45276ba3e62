#include "kfgi/sandbox.h"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>

namespace fs = std::filesystem;

namespace kfgi {

namespace {

// Each run gets a user id of its own, from a range no system hands out (no passwd entry): the
// kernel counts RLIMIT_NPROC per user, so with one shared user (nobody) a fork flood in one
// sandbox, or many sandboxes at once, would make the others' execve fail (EAGAIN, exit 127).
constexpr uid_t kUidBase = 0x50000000, kUidRange = 1u << 24;

uid_t runUid() {
  static std::mutex m;
  static std::mt19937_64 gen{std::random_device{}() ^ (static_cast<std::uint64_t>(getpid()) << 20)};
  std::lock_guard<std::mutex> lock(m);
  return kUidBase + static_cast<uid_t>(gen() % kUidRange);
}

// struct mount_attr of <linux/mount.h>, which does not mix with <sys/mount.h>.
struct MountAttr {
  std::uint64_t attrSet, attrClr, propagation, userns;
};
constexpr std::uint64_t kMountAttrReadOnly = 0x00000001;
constexpr unsigned kAtRecursive = 0x8000;

bool setReadOnly(const char* path, bool readOnly, bool recursive) {
#ifdef SYS_mount_setattr
  MountAttr attr{readOnly ? kMountAttrReadOnly : 0, readOnly ? 0 : kMountAttrReadOnly, 0, 0};
  return syscall(SYS_mount_setattr, AT_FDCWD, path, recursive ? kAtRecursive : 0, &attr,
                 sizeof attr) == 0;
#else
  (void)path, (void)readOnly, (void)recursive;
  return false;
#endif
}

// In the child, before exec: the whole file system read-only but for the workspace (/tmp
// included: TMPDIR points into the workspace instead).
bool isolateFileSystem(const std::string& workdir) {
  if (mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) return false;
  if (mount(workdir.c_str(), workdir.c_str(), nullptr, MS_BIND, nullptr) != 0) return false;
  if (!setReadOnly("/", true, true)) return false;
  return setReadOnly(workdir.c_str(), false, false);
}

void setLimit(int resource, rlim_t value) {
  rlimit r{value, value};
  setrlimit(resource, &r);
}

std::string tail(const fs::path& file, std::size_t bytes) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff from =
      size > static_cast<std::streamoff>(bytes) ? size - static_cast<std::streamoff>(bytes) : 0;
  in.seekg(from);
  std::string out(static_cast<std::size_t>(size - from), '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

void writeAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = write(fd, p, n);
    if (w <= 0) return;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// How a read of n bytes ended: all read, the time out, or the writer gone (end of file, error).
enum class Read { Done, TimedOut, Closed };
Read readFor(int fd, void* data, std::size_t n, int timeoutMs) {
  char* p = static_cast<char*>(data);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  while (n > 0) {
    const int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                          deadline - std::chrono::steady_clock::now())
                                          .count());
    if (timeoutMs >= 0 && left <= 0) return Read::TimedOut;
    pollfd pfd{fd, POLLIN, 0};
    const int rc = poll(&pfd, 1, timeoutMs >= 0 ? left : -1);
    if (rc < 0 && errno == EINTR) continue;
    if (rc == 0) return Read::TimedOut;
    if (rc < 0) return Read::Closed;
    const ssize_t r = read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return Read::Closed;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return Read::Done;
}
bool readAll(int fd, void* data, std::size_t n, int timeoutMs) {
  return readFor(fd, data, n, timeoutMs) == Read::Done;
}

// The calling process dies with its parent: SIGKILL when the parent goes, and at once when it
// has already gone (the parent was `expectedParent`; 0 skips that check, as in a new PID
// namespace where the parent is outside and getppid() says 0).
void dieWithParent(pid_t expectedParent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (expectedParent != 0 && getppid() != expectedParent) _exit(1);
}

// The same for a process whose parent getppid() cannot name (in a new PID namespace the parent
// is outside and getppid() says 0 whether it lives or not): `lifeline` is the read end of a pipe
// whose write end only the parent holds, which hangs up once the parent has gone. Closes it.
void dieWithParentOf(int lifeline) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  pollfd parentEnd{lifeline, 0, 0};
  if (poll(&parentEnd, 1, 0) == 1 && (parentEnd.revents & POLLHUP)) _exit(1);
  close(lifeline);
}

// How many timeouts of wall-clock time a program held back by the machine's load may take to
// have its timeout in CPU time.
constexpr double kLoadedWallFactor = 4;

// The init's own wall-clock limit: when the evaluator cannot enforce its timeout (it was
// stopped, or is too busy), the init ends everything. With a PID namespace the init's exit
// kills every process in it; without one, the monitor's process group goes.
bool g_initHasNamespace = false;
extern "C" void onInitDeadline(int) {
  if (!g_initHasNamespace) kill(0, SIGKILL);
  _exit(0);
}

// What a sandboxed run is: the command, its workspace, its limits, and whom it runs as.
struct Job {
  const std::vector<std::string>& argv;
  const std::string& workdir;
  const SandboxLimits& limits;
  bool root;  // the evaluator runs as root: namespaces, and the variant as a user of its own
  uid_t uid;
};

// The variant's process: limits, its own user, the workspace as its folder, stdin from
// /dev/null, stdout and stderr to files, a small environment, then execve. A step that fails
// says which on errPipe and exits 127.
[[noreturn]] void execVariant(const Job& job, int errPipe[2], pid_t initPid) {
  if (errPipe[0] >= 0) close(errPipe[0]);
  auto fail = [&](const char* step) {
    const std::string m = std::string(step) + ": " + std::strerror(errno);
    if (errPipe[1] >= 0) writeAll(errPipe[1], m.data(), std::min<std::size_t>(m.size(), 255));
    _exit(127);
  };
  setLimit(RLIMIT_AS, job.limits.addressSpaceBytes);
  setLimit(RLIMIT_CPU, job.limits.cpuSeconds);
  setLimit(RLIMIT_FSIZE, job.limits.fileSizeBytes);
  setLimit(RLIMIT_CORE, 0);
  setLimit(RLIMIT_NPROC, static_cast<rlim_t>(job.limits.processes));
  if (job.root && (setgroups(0, nullptr) != 0 || setgid(job.uid) != 0 || setuid(job.uid) != 0))
    fail("setuid");
  // (After setuid, which clears the parent-death signal.)
  dieWithParent(initPid);
  if (chdir(job.workdir.c_str()) != 0) fail("chdir to the workspace");
  const int in = open("/dev/null", O_RDONLY);
  const int out = open("stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = open("stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (in < 0 || out < 0 || err < 0) fail("opening stdin/stdout/stderr");
  dup2(in, 0);
  dup2(out, 1);
  dup2(err, 2);
  std::vector<char*> args;
  for (const auto& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string home = "HOME=" + job.workdir, tmp = "TMPDIR=" + job.workdir;
  std::vector<char*> env = {const_cast<char*>("PATH=/usr/bin:/bin"),
                            const_cast<char*>(home.c_str()), const_cast<char*>(tmp.c_str()),
                            const_cast<char*>("LANG=C")};
  for (const auto& e : job.limits.env) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  execve(args[0], args.data(), env.data());
  fail("execve");
  _exit(127);  // (fail exits; said again for the compiler)
}

// The init (in new namespaces when it could make them): runs the variant as its child, reaps
// everything, and tells the evaluator on flagFd how it was contained and how the variant ended.
// `lifeline`: the read end of a pipe whose write end only the monitor holds. (An init whose
// monitor died before it set its death signal would otherwise run a variant that floods forks
// on to the deadline below.)
[[noreturn]] void runInit(const Job& job, bool namespaces, int lifeline, int pipeOut, int flagOut) {
  dieWithParentOf(lifeline);
  g_initHasNamespace = namespaces;
  struct sigaction deadline{};
  deadline.sa_handler = onInitDeadline;
  sigaction(SIGALRM, &deadline, nullptr);
  // A little after the evaluator's own latest deadline (a program held back by load may have
  // kLoadedWallFactor timeouts), which normally comes first.
  alarm(static_cast<unsigned>(
            std::ceil(std::min(kLoadedWallFactor * job.limits.timeoutSeconds, 1e6))) +
        2);
  close(pipeOut);
  char flags = 0;  // bit 0: namespaces, bit 1: read-only fs, bit 2: a user of its own
  if (namespaces) flags |= 1;
  if (namespaces && isolateFileSystem(job.workdir)) flags |= 2;
  // A step before execve that fails is the sandbox's failure, not the variant's: the child
  // says which one through errPipe (closed by a successful execve).
  int errPipe[2] = {-1, -1};
  if (pipe2(errPipe, O_CLOEXEC) != 0) errPipe[0] = errPipe[1] = -1;
  const pid_t initPid = getpid();
  const pid_t variant = fork();
  if (variant == 0) {
    execVariant(job, errPipe, initPid);
  }
  if (errPipe[1] >= 0) close(errPipe[1]);
  if (job.root) flags |= 4;
  writeAll(flagOut, &flags, 1);
  int status = 0;
  if (variant > 0) {
    // Reap everything; the variant's own status is the one reported.
    for (pid_t p; (p = wait(&status)) != variant && p > 0;) {
    }
  }
  char message[256] = {};
  unsigned char length = 0;
  if (errPipe[0] >= 0) {
    const ssize_t n = read(errPipe[0], message, 255);
    length = n > 0 ? static_cast<unsigned char>(n) : 0;
  }
  if (variant < 0) {
    const std::string m = std::string("fork: ") + std::strerror(errno);
    length = static_cast<unsigned char>(std::min<std::size_t>(m.size(), 255));
    std::memcpy(message, m.data(), length);
  }
  struct rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  writeAll(flagOut, &status, sizeof status);
  writeAll(flagOut, &cpu, sizeof cpu);
  writeAll(flagOut, &length, 1);
  writeAll(flagOut, message, length);
  _exit(0);
}

// The monitor starts an init in new namespaces; the init runs the variant as its child and
// reports its status. Killing the init kills everything the variant started. (The variant
// itself is not PID 1: an init ignores signals such as SIGXFSZ that it has no handler for.)
// Nothing of the variant outlives the evaluator: the monitor dies with it, the init with the
// monitor, and the init's exit ends the whole PID namespace.
[[noreturn]] void runMonitor(const Job& job, pid_t evaluator, int pipeFd[2], int flagFd[2]) {
  dieWithParent(evaluator);
  close(pipeFd[0]);
  close(flagFd[0]);
  setpgid(0, 0);
  const bool namespaces = job.root && unshare(CLONE_NEWNS | CLONE_NEWNET | CLONE_NEWPID) == 0;
  // Without its lifeline no init is started (the evaluator reports that the monitor did not).
  int lifeline[2] = {-1, -1};
  if (pipe2(lifeline, O_CLOEXEC) != 0) _exit(1);
  const pid_t init = fork();
  if (init == 0) {
    close(lifeline[1]);
    runInit(job, namespaces, lifeline[0], pipeFd[1], flagFd[1]);
  }
  close(lifeline[0]);
  close(flagFd[1]);
  writeAll(pipeFd[1], &init, sizeof init);
  if (init > 0) waitpid(init, nullptr, 0);
  _exit(0);
}

// Whether the thread whose /proc stat file this is was runnable (state R: on a CPU or waiting on a
// run queue for one).
bool threadRunnable(const fs::path& statFile) {
  std::ifstream in(statFile);
  std::string line;
  if (!std::getline(in, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'R';
}

// CPU time and run-queue wait of a process and of everything below it, over all their threads,
// from /proc (utime + stime and the reaped children's of /proc/PID/stat; the second field of each
// thread's schedstat), and whether any of those threads is runnable now. False when /proc does
// not tell for `pid` itself.
bool addTreeUsage(pid_t pid, SandboxResult& usage, int depth = 0) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream stat(dir + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(line.substr(close + 2));
  std::vector<std::string> f;
  for (std::string w; fields >> w && f.size() < 15;) f.push_back(w);
  if (f.size() < 15) return false;
  // (From the state, field 3: utime is field 14, stime 15, cutime 16, cstime 17.)
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  usage.cpuSeconds +=
      (std::stod(f[11]) + std::stod(f[12]) + std::stod(f[13]) + std::stod(f[14])) / tick;
  std::error_code ec;
  for (const auto& task : fs::directory_iterator(dir + "/task", ec)) {
    std::ifstream sched(task.path() / "schedstat");
    double runNs = 0, waitNs = 0;
    if (sched >> runNs >> waitNs) usage.waitSeconds += waitNs * 1e-9;
    if (threadRunnable(task.path() / "stat")) usage.runnable = true;
    std::ifstream children(task.path() / "children");
    for (pid_t c; depth < 64 && children >> c;) addTreeUsage(c, usage, depth + 1);
  }
  return true;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The timeout is CPU time for a program that wants the CPU: one held back by the machine's load
// (runnable, or a quarter of its time waiting on a run queue) that has not yet had its timeout
// in CPU time gets the rest, up to kLoadedWallFactor timeouts in all. Otherwise a loaded machine
// turns a slow variant into a timeout that is the machine's, not the variant's. Reads the
// program's end into `status` if it comes meanwhile.
Read awaitOwedCpu(int fd, int& status, pid_t child, const SandboxLimits& limits,
                  std::chrono::steady_clock::time_point start) {
  const double timeout = limits.timeoutSeconds;
  for (;;) {
    SandboxResult u;
    const double wall = secondsSince(start);
    if (!addTreeUsage(child, u) || u.cpuSeconds >= timeout || wall >= kLoadedWallFactor * timeout ||
        !(u.runnable || u.waitSeconds >= 0.25 * wall))
      return Read::TimedOut;
    const double owed = std::min(timeout - u.cpuSeconds, kLoadedWallFactor * timeout - wall);
    const Read r = readFor(fd, &status, sizeof status, std::max(50, static_cast<int>(owed * 1000)));
    if (r != Read::TimedOut) return r;
  }
}

// The evaluator's side: waits for the run (to its timeout, in CPU time for a program held back
// by the machine's load), kills what is left, and reads how it ended.
SandboxResult awaitMonitor(const Job& job, pid_t monitor, int pipeFd[2], int flagFd[2],
                           std::chrono::steady_clock::time_point start) {
  SandboxResult result;
  close(pipeFd[1]);
  close(flagFd[1]);
  setpgid(monitor, monitor);
  pid_t child = -1;
  char flags = 0;
  int status = 0;
  const int timeoutMs = static_cast<int>(job.limits.timeoutSeconds * 1000);
  const bool started = readAll(pipeFd[0], &child, sizeof child, 10000) && child > 0 &&
                       readAll(flagFd[0], &flags, 1, 10000);
  const int left =
      timeoutMs - static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                       std::chrono::steady_clock::now() - start)
                                       .count());
  Read end = started ? readFor(flagFd[0], &status, sizeof status, std::max(left, 1)) : Read::Closed;
  if (end == Read::TimedOut) end = awaitOwedCpu(flagFd[0], status, child, job.limits, start);
  const bool finished = end == Read::Done;
  // The status pipe closed before the program's end came through it: the monitor (or the init
  // below it, which writes the end) died while the program ran: killed from outside, by the
  // out-of-memory killer, say. What the program would have done is unknown, not a timeout.
  const bool lost = started && end == Read::Closed;
  double cpu = 0;
  unsigned char length = 0;
  char message[256] = {};
  if (finished && readAll(flagFd[0], &cpu, sizeof cpu, 1000) &&
      readAll(flagFd[0], &length, 1, 1000) && length > 0) {
    if (!readAll(flagFd[0], message, length, 1000)) length = 0;
  }
  if (!finished) {
    if (child > 0) result.usageKnown = addTreeUsage(child, result);
    if (child > 0) kill(child, SIGKILL);
    kill(-monitor, SIGKILL);
  }
  close(flagFd[0]);
  close(pipeFd[0]);
  int monitorStatus = 0;
  waitpid(monitor, &monitorStatus, 0);
  if (!(flags & 1)) kill(-monitor, SIGKILL);  // without a PID namespace: the group, at least
  result.wallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (finished) result.cpuSeconds = cpu;
  std::string c = (flags & 1) ? "namespaces(pid,mount,net)" : "no namespaces";
  c += (flags & 2) ? "+read-only fs" : "";
  c += (flags & 4) ? "+own uid" : "";
  result.containment = c + "+rlimits";
  if (!started || length > 0) {
    result.end = SandboxResult::End::StartFailed;
  } else if (lost) {
    result.end = SandboxResult::End::MonitorLost;
  } else if (!finished) {
    result.end = SandboxResult::End::TimedOut;
  } else if (WIFSIGNALED(status)) {
    result.end = SandboxResult::End::Signaled;
    result.signal = WTERMSIG(status);
  } else {
    result.end = SandboxResult::End::Exited;
    result.exitCode = WEXITSTATUS(status);
  }
  result.stdoutTail = tail(fs::path(job.workdir) / "stdout.txt", job.limits.keepOutputBytes);
  result.stderrTail = tail(fs::path(job.workdir) / "stderr.txt", job.limits.keepOutputBytes);
  if (length > 0)
    result.stderrTail = std::string(message, length);
  else if (!started)
    result.stderrTail = "the sandbox's monitor did not report";
  else if (lost)
    result.stderrTail = "the sandbox's monitor died after " +
                        std::to_string(static_cast<int>(result.wallSeconds)) +
                        " s, before the program's end (killed from outside?)";
  return result;
}

}  // namespace

bool starvedByLoad(const SandboxResult& r, double timeoutSeconds) {
  if (r.end != SandboxResult::End::TimedOut || !r.usageKnown) return false;
  const bool waitedLong =
      r.waitSeconds >= 0.25 * std::min(r.wallSeconds, kLoadedWallFactor * timeoutSeconds);
  return r.cpuSeconds < 0.9 * timeoutSeconds &&
         (waitedLong || (r.runnable && r.cpuSeconds < timeoutSeconds / 10));
}

SandboxResult runSandboxed(const std::vector<std::string>& argv, const std::string& workdir,
                           const SandboxLimits& limits) {
  SandboxResult result;
  const bool root = geteuid() == 0;
  const uid_t uid = root ? runUid() : getuid();
  if (root) {
    // The workspace belongs to the user the code runs as.
    std::error_code ec;
    chown(workdir.c_str(), uid, uid);
    for (const auto& e : fs::recursive_directory_iterator(workdir, ec))
      chown(e.path().c_str(), uid, uid);
  }
  // pipeFd: the monitor tells its child's pid and wait status; flagFd: the child tells how it
  // is contained (separate, so the two writers cannot interleave).
  int pipeFd[2], flagFd[2];
  if (pipe2(pipeFd, O_CLOEXEC) != 0 || pipe2(flagFd, O_CLOEXEC) != 0) {
    result.stderrTail = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  const auto start = std::chrono::steady_clock::now();
  const pid_t evaluator = getpid();
  const pid_t monitor = fork();
  if (monitor < 0) {
    close(pipeFd[0]);
    close(pipeFd[1]);
    close(flagFd[0]);
    close(flagFd[1]);
    result.stderrTail = std::string("fork: ") + std::strerror(errno);
    return result;
  }
  const Job job{argv, workdir, limits, root, uid};
  if (monitor == 0) runMonitor(job, evaluator, pipeFd, flagFd);
  const long oomBefore = oomKillCount();
  result = awaitMonitor(job, monitor, pipeFd, flagFd, start);
  result.machineOutOfMemory = result.end == SandboxResult::End::Signaled &&
                              result.signal == SIGKILL && oomBefore >= 0 &&
                              oomKillCount() > oomBefore;
  return result;
}

long oomKillCount() {
  std::ifstream in("/proc/vmstat");
  std::string key;
  for (long value = 0; in >> key >> value;) {
    if (key == "oom_kill") return value;
  }
  return -1;
}

}  // namespace kfgi
