// Running a user's command as a child process, bounded: a wall-clock limit
// (the whole process group is killed), an address-space limit (setrlimit),
// and a cap on what it may print. This is how `coba gap --method NAME=cmd:…`
// runs an external allocator (docs/external-allocators.md). POSIX only.
//
// Safe to call from several threads at once: every descriptor coba opens is
// close-on-exec, so one child never holds another child's pipes open.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coba::study {

/// Invariants: wall_seconds >= 0 (0: none); memory_bytes 0: none;
/// max_stdout_bytes > 0; stderr_tail_bytes > 0.
struct ProcessLimits {
  double wall_seconds = 0.0;
  std::uint64_t memory_bytes = 0;                       ///< RLIMIT_AS of the child (and what it execs)
  std::size_t max_stdout_bytes = std::size_t{512} << 20; ///< more is OutputTooLarge (the group is killed)
  std::size_t stderr_tail_bytes = std::size_t{64} << 10; ///< only the last bytes of stderr are kept
};

/// What to run. `shell_command` is given to `/bin/sh -c` as it is.
/// Invariants: shell_command non-empty.
struct ProcessRequest {
  std::string shell_command;
  std::string stdin_path;  ///< the child's standard input; empty: /dev/null
  std::vector<std::pair<std::string, std::string>> environment;  ///< set on top of the inherited environment
  std::string working_directory;                                   ///< empty: coba's own
  ProcessLimits limits;
  /// Once *stop is true the group is killed (a caller's interrupt: ends as
  /// Stopped); looked at every 50 ms. It outlives the call. nullptr: none.
  const std::atomic<bool>* stop = nullptr;
};

enum class ProcessEnd {
  Exited,          ///< exit_code is set
  Signalled,       ///< killed by a signal it did not get from coba: `signal` is set
  TimedOut,        ///< coba killed the group at limits.wall_seconds
  OutputTooLarge,  ///< coba killed the group at limits.max_stdout_bytes
  Stopped,         ///< coba killed the group when ProcessRequest::stop was set
  SpawnFailed,     ///< no process ran: spawn_error says why
};

/// Invariants: end == Exited ⇒ exit_code in [0, 255]; end == Signalled ⇒
/// signal > 0; end == SpawnFailed ⇒ spawn_error non-empty and nothing else set.
struct ProcessResult {
  ProcessEnd end = ProcessEnd::SpawnFailed;
  int exit_code = 0;
  int signal = 0;
  std::string stdout_text;   ///< all of it (up to max_stdout_bytes)
  std::string stderr_tail;   ///< the last stderr_tail_bytes of it
  double seconds = 0.0;      ///< wall time from spawn to reaping
  std::uint64_t peak_rss_bytes = 0;  ///< getrusage's ru_maxrss of the child
  /// The child failed (non-zero exit or a signal) the way a process does when
  /// its memory runs out under limits.memory_bytes: stderr_tail names it
  /// (MemoryError, std::bad_alloc, "out of memory", "Cannot allocate memory"),
  /// or it was killed by SIGKILL/SIGSEGV/SIGABRT with its peak RSS at least
  /// half the limit. Always false when no memory limit is set.
  bool memory_exhausted = false;
  std::string spawn_error;
};

[[nodiscard]] ProcessResult run_process(const ProcessRequest& request);

/// The last non-empty line of `text`, without its line break and trailing
/// blanks ("" when there is none): the reason an allocator gives on stderr.
[[nodiscard]] std::string last_line(std::string_view text);

/// "SIGSEGV" for 11 and so on ("signal N" for one without a name).
[[nodiscard]] std::string signal_name(int signal);

}  // namespace coba::study
