#include "coba/study/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <system_error>
#include <utility>

#include <fmt/format.h>

namespace coba::study {
namespace {

using Clock = std::chrono::steady_clock;

// How long coba keeps reading once the child is gone and its group killed:
// killed members close their pipes at once, so only a process that left the
// group (setsid) can still hold them, and coba must not wait for it.
constexpr auto kDrainGrace = std::chrono::seconds(1);
// How often coba looks whether the direct child exited while its pipes are
// still open (a background grandchild holding them).
constexpr int kExitCheckMs = 20;
// How often a run with a stop flag looks at it (ProcessRequest::stop).
constexpr int kStopCheckMs = 50;
constexpr std::size_t kReadBytes = 65536;  // one read; a pipe's default capacity

std::string error_text(int error) { return std::error_code(error, std::generic_category()).message(); }

/// Owns one descriptor. Invariant: fd is -1 or open and owned.
struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int owned) : fd(owned) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);  // no retry on EINTR: on Linux the descriptor is closed anyway
    fd = -1;
  }
};

/// Invariant: error is empty exactly when both ends are open (and >= 3).
struct Pipe {
  Fd read;
  Fd write;
  std::string error;
};

// A descriptor below 3 (coba started with 0, 1 or 2 closed) would be clobbered
// by the child's own dup2 onto 0-2; move it up.
int above_standard(int fd) {
  if (fd < 0 || fd > 2) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
  ::close(fd);
  return moved;
}

void open_pipe(Pipe& pipe) {
  std::array<int, 2> ends{-1, -1};
  if (::pipe2(ends.data(), O_CLOEXEC) != 0) {
    pipe.error = "cannot create a pipe: " + error_text(errno);
    return;
  }
  pipe.read.fd = above_standard(ends[0]);
  pipe.write.fd = above_standard(ends[1]);
  if (pipe.read.fd < 0 || pipe.write.fd < 0) pipe.error = "cannot create a pipe: " + error_text(errno);
}

/// What the child reports through the exec pipe before `_exit(127)`.
enum class ChildStage : int { Stdin, Directory, Descriptors, MemoryLimit, Exec };
struct ChildFailure {
  ChildStage stage = ChildStage::Exec;
  int error = 0;
};

/// Everything the child needs, built before fork (no allocation after it).
/// Invariants: argv and envp end with nullptr and point into the strings
/// below; directory is null or a path.
struct ChildPlan {
  std::vector<std::string> argv_strings;
  std::vector<std::string> env_strings;
  std::vector<char*> argv;
  std::vector<char*> envp;
  std::string stdin_path;
  const char* directory = nullptr;
  std::uint64_t memory_bytes = 0;
};

ChildPlan make_plan(const ProcessRequest& request) {
  ChildPlan plan;
  plan.argv_strings = {"/bin/sh", "-c", request.shell_command};
  const auto& overrides = request.environment;
  auto overridden = [&](std::string_view name) {
    return std::any_of(overrides.begin(), overrides.end(), [&](const auto& kv) { return kv.first == name; });
  };
  for (char** entry = environ; entry != nullptr && *entry != nullptr; ++entry) {
    const std::string_view text(*entry);
    if (!overridden(text.substr(0, text.find('=')))) plan.env_strings.emplace_back(text);
  }
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    // A name given twice: the last value wins, as with repeated `export`.
    const bool later = std::any_of(overrides.begin() + static_cast<std::ptrdiff_t>(i) + 1, overrides.end(),
                                   [&](const auto& kv) { return kv.first == overrides[i].first; });
    if (!later) plan.env_strings.push_back(overrides[i].first + "=" + overrides[i].second);
  }
  for (auto& s : plan.argv_strings) plan.argv.push_back(s.data());
  plan.argv.push_back(nullptr);
  for (auto& s : plan.env_strings) plan.envp.push_back(s.data());
  plan.envp.push_back(nullptr);
  plan.stdin_path = request.stdin_path.empty() ? std::string("/dev/null") : request.stdin_path;
  if (!request.working_directory.empty()) plan.directory = request.working_directory.c_str();
  plan.memory_bytes = request.limits.memory_bytes;
  return plan;
}

std::string invalid_request(const ProcessRequest& request) {
  const ProcessLimits& limits = request.limits;
  auto has_nul = [](const std::string& s) { return s.find('\0') != std::string::npos; };
  if (request.shell_command.empty()) return "no command given";
  if (has_nul(request.shell_command) || has_nul(request.stdin_path) || has_nul(request.working_directory))
    return "the command or a path holds a NUL byte";
  for (const auto& [name, value] : request.environment)
    if (name.empty() || name.find('=') != std::string::npos || has_nul(name) || has_nul(value))
      return fmt::format("invalid environment variable name '{}'", name);
  if (!std::isfinite(limits.wall_seconds) || limits.wall_seconds < 0.0)
    return fmt::format("invalid wall-clock limit {}", limits.wall_seconds);
  if (limits.max_stdout_bytes == 0 || limits.stderr_tail_bytes == 0) return "output limits must be positive";
  return {};
}

// Child side, after fork: async-signal-safe calls only.
[[noreturn]] void child_fail(int report_fd, ChildStage stage) noexcept {
  const ChildFailure failure{stage, errno};
  [[maybe_unused]] const ssize_t n = ::write(report_fd, &failure, sizeof failure);  // atomic: < PIPE_BUF
  ::_exit(127);
}

// dup2 clears close-on-exec on the copy, but not when fd already is target.
bool move_to(int fd, int target) noexcept {
  if (fd == target) return ::fcntl(fd, F_SETFD, 0) == 0;
  while (::dup2(fd, target) < 0)
    if (errno != EINTR) return false;
  return true;
}

[[noreturn]] void run_child(const ChildPlan& plan, int out_fd, int err_fd, int report_fd) noexcept {
  // Signal mask and ignored signals survive exec; the command gets the defaults
  // (a pipeline such as `yes | head` relies on SIGPIPE killing `yes`).
  sigset_t none;
  ::sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  ::sigaction(SIGPIPE, &default_action, nullptr);
  ::setpgid(0, 0);
  // stdin first: a relative stdin_path names a file beside coba, not in working_directory.
  int in_fd = -1;
  while ((in_fd = ::open(plan.stdin_path.c_str(), O_RDONLY | O_CLOEXEC)) < 0)
    if (errno != EINTR) child_fail(report_fd, ChildStage::Stdin);
  if (plan.directory != nullptr && ::chdir(plan.directory) != 0) child_fail(report_fd, ChildStage::Directory);
  if (!move_to(in_fd, 0) || !move_to(out_fd, 1) || !move_to(err_fd, 2))
    child_fail(report_fd, ChildStage::Descriptors);
  // Last before exec: under the limit, even this (possibly sanitized) copy of
  // coba could not map memory any more.
  if (plan.memory_bytes > 0) {
    const rlimit limit{plan.memory_bytes, plan.memory_bytes};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) child_fail(report_fd, ChildStage::MemoryLimit);
  }
  ::execve(plan.argv[0], plan.argv.data(), plan.envp.data());
  child_fail(report_fd, ChildStage::Exec);
}

std::string failure_message(const ChildFailure& failure, const ProcessRequest& request, const ChildPlan& plan) {
  const std::string why = error_text(failure.error);
  switch (failure.stage) {
    case ChildStage::Stdin: return fmt::format("cannot open stdin file {}: {}", plan.stdin_path, why);
    case ChildStage::Directory:
      return fmt::format("cannot enter working directory {}: {}", request.working_directory, why);
    case ChildStage::Descriptors: return "cannot set up the child's standard streams: " + why;
    case ChildStage::MemoryLimit:
      return fmt::format("cannot set the memory limit of {} bytes: {}", plan.memory_bytes, why);
    case ChildStage::Exec: break;
  }
  return fmt::format("cannot run {}: {}", plan.argv_strings[0], why);
}

// The group first (the child is made its leader before coba can get here); the
// child alone if the group is already gone.
void kill_group(pid_t pid) {
  if (::kill(-pid, SIGKILL) != 0) ::kill(pid, SIGKILL);
}

// Whether the child has exited, leaving it a zombie: while it is one, its pid
// (the group's id) cannot be reused, so killing the group stays safe.
bool has_exited(pid_t pid) {
  siginfo_t info{};
  for (;;) {
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0) return info.si_pid == pid;
    if (errno != EINTR) return true;  // ECHILD: reaped elsewhere (SIGCHLD ignored): nothing left to wait for
  }
}

/// One pipe coba reads. Invariant: fd.fd is -1 once it reached EOF or failed.
struct Stream {
  Fd fd;
  std::string text;
};

// Reads what is there; false at EOF or on an error.
bool read_some(int fd, std::string& into, std::size_t at_most) {
  std::array<char, kReadBytes> buffer{};
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), std::min(buffer.size(), at_most));
    if (n > 0) {
      into.append(buffer.data(), static_cast<std::size_t>(n));
      return true;
    }
    if (n == 0) return false;
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

bool names_memory_failure(std::string_view tail) {
  std::string lower(tail);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  constexpr std::array<std::string_view, 4> markers{"memoryerror", "std::bad_alloc", "out of memory",
                                                    "cannot allocate memory"};
  return std::any_of(markers.begin(), markers.end(),
                     [&](std::string_view m) { return lower.find(m) != std::string::npos; });
}

int ms_until(Clock::time_point now, Clock::time_point then) {
  if (then <= now) return 0;
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(then - now).count();
  return static_cast<int>(std::min<decltype(ms)>(ms, 1 << 30));
}

}  // namespace

ProcessResult run_process(const ProcessRequest& request) {
  ProcessResult result;
  if (std::string invalid = invalid_request(request); !invalid.empty()) {
    result.spawn_error = std::move(invalid);
    return result;
  }
  const ProcessLimits& limits = request.limits;
  const ChildPlan plan = make_plan(request);
  Pipe out, err, report;
  for (Pipe* p : {&out, &err, &report}) {
    open_pipe(*p);
    if (!p->error.empty()) {
      result.spawn_error = p->error;
      return result;
    }
  }

  const Clock::time_point start = Clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    result.spawn_error = "cannot fork: " + error_text(errno);
    return result;
  }
  if (pid == 0) run_child(plan, out.write.fd, err.write.fd, report.write.fd);
  ::setpgid(pid, pid);  // also done by the child: whichever runs first, the group exists before any kill
  out.write.reset();
  err.write.reset();
  report.write.reset();

  // Three streams: stdout, stderr, and the exec report (EOF once execve succeeded).
  std::array<Stream, 3> streams;
  streams[0].fd.fd = std::exchange(out.read.fd, -1);
  streams[1].fd.fd = std::exchange(err.read.fd, -1);
  streams[2].fd.fd = std::exchange(report.read.fd, -1);
  std::optional<Clock::time_point> deadline;
  if (limits.wall_seconds > 0.0)  // capped at 30 years so that the conversion cannot overflow
    deadline = start + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(std::min(limits.wall_seconds, 1e9)));
  // Readable once the child exits, so that coba wakes at once rather than at
  // its next look (-1 where the kernel has no pidfd: then every kExitCheckMs).
  // (The system call itself: glibc 2.36's <sys/pidfd.h> lacks extern "C".)
  const Fd exit_watch{static_cast<int>(::syscall(SYS_pidfd_open, pid, 0))};
  std::optional<ProcessEnd> killed_for;  // set once coba killed the group for a limit
  std::optional<Clock::time_point> give_up;
  bool exited = false;

  for (;;) {
    Clock::time_point now = Clock::now();
    if (!exited && has_exited(pid)) {
      exited = true;
      kill_group(pid);  // what it left behind must not hold the pipes (or run on)
      if (!give_up) give_up = now + kDrainGrace;
    }
    const bool reading = std::any_of(streams.begin(), streams.end(), [](const Stream& s) { return s.fd.fd >= 0; });
    if (exited && (!reading || now >= *give_up)) break;
    if (!killed_for && deadline && now >= *deadline) {
      kill_group(pid);
      killed_for = ProcessEnd::TimedOut;
      give_up = now + kDrainGrace;
    }
    if (!killed_for && request.stop != nullptr && request.stop->load()) {
      kill_group(pid);
      killed_for = ProcessEnd::Stopped;
      give_up = now + kDrainGrace;
    }

    int timeout = exited ? ms_until(now, *give_up) : (exit_watch.fd >= 0 ? -1 : kExitCheckMs);
    if (!killed_for && request.stop != nullptr) timeout = timeout < 0 ? kStopCheckMs : std::min(timeout, kStopCheckMs);
    if (!killed_for && deadline) timeout = timeout < 0 ? ms_until(now, *deadline) : std::min(timeout, ms_until(now, *deadline));
    std::array<pollfd, 4> fds{};
    for (std::size_t i = 0; i < streams.size(); ++i) fds[i] = pollfd{streams[i].fd.fd, POLLIN, 0};  // -1: ignored
    fds[3] = pollfd{exited ? -1 : exit_watch.fd, POLLIN, 0};
    if (::poll(fds.data(), fds.size(), timeout) < 0) {
      if (errno == EINTR) continue;
      // Only ENOMEM: coba cannot watch the limits any more, so it stops the
      // command rather than block (reported as a timeout, the nearest end).
      kill_group(pid);
      if (!killed_for) killed_for = ProcessEnd::TimedOut;
      break;
    }
    for (std::size_t i = 0; i < streams.size(); ++i) {
      if (fds[i].revents == 0 || streams[i].fd.fd < 0) continue;
      Stream& s = streams[i];
      // One byte past the cap tells "exactly the cap" from "more".
      const std::size_t left = limits.max_stdout_bytes - std::min(s.text.size(), limits.max_stdout_bytes);
      const std::size_t room = i == 0 && left < kReadBytes ? left + 1 : kReadBytes;
      if (!read_some(s.fd.fd, s.text, room)) {
        s.fd.reset();
        continue;
      }
      if (i == 0 && s.text.size() > limits.max_stdout_bytes) {
        s.text.resize(limits.max_stdout_bytes);
        s.fd.reset();
        if (!killed_for) {
          kill_group(pid);
          killed_for = ProcessEnd::OutputTooLarge;
          give_up = Clock::now() + kDrainGrace;
        }
      }
      if (i == 1 && s.text.size() > 2 * limits.stderr_tail_bytes)  // trim now and then, not on every read
        s.text.erase(0, s.text.size() - limits.stderr_tail_bytes);
    }
  }
  for (Stream& s : streams) s.fd.reset();

  int status = 0;
  rusage usage{};
  pid_t reaped = -1;
  while ((reaped = ::wait4(pid, &status, 0, &usage)) < 0 && errno == EINTR) {
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (reaped != pid) {
    result = ProcessResult{};
    result.spawn_error = "cannot wait for the child: " + error_text(errno);
    return result;
  }
  if (streams[2].text.size() >= sizeof(ChildFailure)) {
    ChildFailure failure;
    std::memcpy(&failure, streams[2].text.data(), sizeof failure);
    result = ProcessResult{};
    result.spawn_error = failure_message(failure, request, plan);
    return result;
  }

  result.stdout_text = std::move(streams[0].text);
  std::string& tail = streams[1].text;
  if (tail.size() > limits.stderr_tail_bytes) tail.erase(0, tail.size() - limits.stderr_tail_bytes);
  result.stderr_tail = std::move(tail);
  // Kilobytes on Linux. The kernel starts the child's maximum at the pages it
  // shared with coba at fork and keeps it across exec (vfork and posix_spawn
  // alike), so this is at least coba's own resident size at the time.
  result.peak_rss_bytes = static_cast<std::uint64_t>(std::max<long>(usage.ru_maxrss, 0)) * 1024;
  if (killed_for) {
    result.end = *killed_for;
  } else if (WIFEXITED(status)) {
    result.end = ProcessEnd::Exited;
    result.exit_code = WEXITSTATUS(status);
  } else {
    result.end = ProcessEnd::Signalled;
    result.signal = WTERMSIG(status);
  }
  if (limits.memory_bytes > 0) {
    const bool failed = (result.end == ProcessEnd::Exited && result.exit_code != 0) || result.end == ProcessEnd::Signalled;
    const bool fatal_signal = result.end == ProcessEnd::Signalled &&
                              (result.signal == SIGKILL || result.signal == SIGSEGV || result.signal == SIGABRT);
    result.memory_exhausted =
        failed && (names_memory_failure(result.stderr_tail) ||
                   (fatal_signal && result.peak_rss_bytes >= limits.memory_bytes / 2));
  }
  return result;
}

std::string last_line(std::string_view text) {
  for (;;) {
    const std::size_t cut = text.find_last_of('\n');
    const std::string_view line = cut == std::string_view::npos ? text : text.substr(cut + 1);
    const std::size_t end = line.find_last_not_of(" \t\r\v\f");
    if (end != std::string_view::npos) return std::string(line.substr(0, end + 1));
    if (cut == std::string_view::npos) return {};
    text = text.substr(0, cut);
  }
}

std::string signal_name(int signal) {
  struct Named {
    int number;
    const char* name;
  };
  static constexpr std::array<Named, 17> kNames{{
      {SIGHUP, "SIGHUP"},   {SIGINT, "SIGINT"},   {SIGQUIT, "SIGQUIT"}, {SIGILL, "SIGILL"},   {SIGTRAP, "SIGTRAP"},
      {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},   {SIGKILL, "SIGKILL"}, {SIGUSR1, "SIGUSR1"},
      {SIGSEGV, "SIGSEGV"}, {SIGUSR2, "SIGUSR2"}, {SIGPIPE, "SIGPIPE"}, {SIGALRM, "SIGALRM"}, {SIGTERM, "SIGTERM"},
      {SIGXCPU, "SIGXCPU"}, {SIGXFSZ, "SIGXFSZ"},
  }};
  for (const Named& n : kNames)
    if (n.number == signal) return n.name;
  return fmt::format("signal {}", signal);
}

}  // namespace coba::study
