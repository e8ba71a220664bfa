// A method of the gap study (docs/gap-study.md): a heuristic of heuristic/,
// the exact branch-and-bound of solver/, a user's allocator run as a
// command (docs/external-allocators.md), or one called in-process (a
// function: a Python callable, docs/python.md). run_method() runs any of them the
// same way and says how the run ended; judging the allocation (verify/,
// the optimum) is the study's (study.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coba/heuristic/allocate.hpp"
#include "coba/model/indexed.hpp"

namespace coba::study {

enum class MethodKind { Heuristic, Exact, External, Callback };

struct RunOptions;
enum class RunEnd;

/// What an in-process allocator returned. Invariants: end is Allocated
/// (allocation set), NoAllocation (reason names why), Malformed (what it
/// returned is no allocation) or Crashed (it failed); explanation says more.
struct CallbackRun {
  RunEnd end{};
  model::Allocation allocation;
  std::string reason = "none";
  std::string explanation;
};

/// An in-process allocator, called on the instance (without its indirect
/// bids when RunOptions::direct_only). Called from several threads at once
/// when a study has jobs > 1. It reports its own misbehaviour in the
/// CallbackRun; an exception it throws is not a misbehaviour but ends the
/// study (run_study rethrows it: an interrupt, say).
using Allocator = std::function<CallbackRun(const model::Instance& instance, const RunOptions& options)>;

/// Invariants: name non-empty, one token of [A-Za-z0-9_.-];
/// kind == Heuristic ⇔ heuristic set (and name == to_string(*heuristic));
/// kind == Exact ⇔ name == "exact"; kind == External ⇔ command non-empty
/// (a /bin/sh command line with the placeholders {instance} and {output});
/// kind == Callback ⇒ command empty, and allocator set to run it (a spec
/// read back from a shard, shard.hpp, has none: it names the method only).
struct MethodSpec {
  std::string name;
  MethodKind kind = MethodKind::Exact;
  std::optional<heuristic::Method> heuristic;
  std::string command;
  Allocator allocator;
};

[[nodiscard]] std::string to_string(MethodKind kind);

/// The method `name` calling `allocator` in-process; the reason in `error`
/// if the name is no method name (or names a built-in one).
struct CallbackMethod {
  MethodSpec spec;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};
[[nodiscard]] CallbackMethod callback_method(std::string_view name, Allocator allocator);

/// The exact solver, the study's reference.
[[nodiscard]] MethodSpec exact_method();

/// "exact" or a heuristic's name (to_string(Method)); nullopt on anything else.
[[nodiscard]] std::optional<MethodSpec> parse_builtin_method(std::string_view text);

/// "NAME=cmd:COMMAND" (the argument of `coba gap --method`): the spec, or the
/// reason it is not one in `error`.
struct ExternalParse {
  MethodSpec spec;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};
[[nodiscard]] ExternalParse parse_external_method(std::string_view text);

/// Limits of one run of an external command. Invariants: wall_seconds >= 0
/// (0: none); memory_bytes 0: none.
struct ExternalLimits {
  double wall_seconds = 0.0;
  std::uint64_t memory_bytes = 0;
};

/// Invariants: time_limit >= 0 (0: none; the exact solver's own limit).
struct RunOptions {
  double time_limit = 0.0;
  bool direct_only = false;  ///< without indirect bids (heuristic::AllocateOptions::direct_only; for the exact solver and external commands, the instance without its indirect bids)
  ExternalLimits external;
  std::uint64_t seed = 0;    ///< COBA_SEED of an external run
  std::string instance_key;  ///< COBA_INSTANCE of an external run
  /// The exact solver stops, as at its time limit, and an external command is
  /// killed, once *stop is true (an interrupt); it outlives the run. nullptr:
  /// none.
  const std::atomic<bool>* stop = nullptr;
};

/// How a run ended. Only external commands and callbacks end otherwise than
/// Allocated or NoAllocation.
enum class RunEnd {
  Allocated,     ///< an allocation came back (not yet verified)
  NoAllocation,  ///< the method found none: `reason` says why
  Malformed,     ///< an external command exited 0 but its output is no allocation: `explanation` has the parse error
  Crashed,       ///< killed by a signal coba did not send (or could not be started): `explanation` names it
  TimedOut,      ///< killed at ExternalLimits::wall_seconds
  OutOfMemory,   ///< failed as a process does when its memory runs out under ExternalLimits::memory_bytes
};

[[nodiscard]] std::string to_string(RunEnd end);

/// One method on one instance. Invariants: end == Allocated ⇔ the method
/// returned an allocation (for exact: Optimal, or Limit with an incumbent);
/// Allocated ⇒ cost finite for built-in methods (an external one's cost is
/// the study's to compute: +∞ until then); end != Allocated ⇒ cost = +∞;
/// NoAllocation ⇒ reason names why ("candidate-absent", "robot-conflict",
/// "temporal", "limit" for an exact search stopped empty-handed, or the last
/// line an external command wrote to stderr). proven: the exact solver
/// proved its answer (false for every other method). lower_bound: the exact
/// solver's proven lower bound on the optimum (0 for other methods).
struct MethodRun {
  RunEnd end = RunEnd::NoAllocation;
  bool proven = false;
  double cost = 0.0;
  double lower_bound = 0.0;
  std::string reason = "none";
  std::string explanation;
  bool uses_indirect = false;
  model::Allocation allocation;
  std::vector<heuristic::StatItem> stats;
  double seconds = 0.0;
  [[nodiscard]] bool allocated() const { return end == RunEnd::Allocated; }
};

/// Runs `spec` on the instance. Never throws for an external command's
/// misbehaviour: that is the run's `end`.
[[nodiscard]] MethodRun run_method(const model::IndexedInstance& ix, const MethodSpec& spec, const RunOptions& options);

}  // namespace coba::study
