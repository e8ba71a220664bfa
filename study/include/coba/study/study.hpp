// The gap study's engine (docs/gap-study.md): every method on every
// instance, every allocation checked by verify/, the exact solver's optimum
// (or proven lower bound) as the reference, misbehaviours collected for
// shrinking. The instances come from a source (generated, or the user's
// files); `jobs` of them are worked on at once, and the result is the same,
// row for row, whatever `jobs` is (only the seconds differ).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "coba/model/instance.hpp"
#include "coba/study/method.hpp"

namespace coba::study {

/// The most instances of one study (docs/gap-study.md "Limits"): every row
/// of the study, allocations included, is kept until the table is printed.
inline constexpr int kMaxStudyInstances = 100000;

/// Costs within this (relative, at least absolute) of the optimum tie it.
inline constexpr double kTieTolerance = 1e-6;

/// One instance of a study. Invariants: key non-empty, unique in the study
/// (the seed in decimal for generated instances, the file's path for the
/// user's); instance valid (model::validate).
struct StudyInstance {
  std::string key;
  std::uint64_t seed = 0;
  model::Instance instance;
};

/// Invariant: exactly one of `instance` and `error` is set.
struct InstanceLoad {
  std::optional<StudyInstance> instance;
  std::string error;  ///< why instance k cannot be studied (its file, the place in it, what was expected)
};

/// The k-th instance, k in [0, count). Called from several threads at once
/// when jobs > 1: it must be safe for that.
using InstanceSource = std::function<InstanceLoad(std::size_t k)>;

/// How a method did on one instance, each its own column of the table.
enum class Outcome {
  Valid,         ///< allocated, passes verify/, not below the reference
  NoAllocation,  ///< found none (MethodRun::reason says why)
  Invalid,       ///< allocated, fails verify/ (a bug)
  Below,         ///< valid but cheaper than the proven optimum or lower bound (a bug)
  Malformed,     ///< an external command's output is no allocation (a bug)
  Crashed,       ///< killed by a signal (a bug)
  TimedOut,
  OutOfMemory,
};

[[nodiscard]] std::string to_string(Outcome outcome);
/// Invalid, Below, Malformed, Crashed: the method misbehaved, and the study
/// shrinks the instance it did so on.
[[nodiscard]] bool is_misbehaviour(Outcome outcome);

/// One row of the study: a method on one instance.
/// Invariants: gap set ⇔ outcome Valid and optimum set; gap_at_most set ⇔
/// outcome Valid, no optimum, lower_bound > 0; tie ⇒ gap set; rescued ⇒
/// outcome Valid and run.uses_indirect; cost of a Valid/Below row finite.
struct StudyRow {
  std::string instance;  ///< StudyInstance::key
  std::uint64_t seed = 0;
  std::string method;
  MethodRun run;
  Outcome outcome = Outcome::NoAllocation;
  std::optional<double> optimum;      ///< the proven optimum of the instance
  std::optional<double> lower_bound;  ///< no optimum: the exact solver's proven lower bound, when it stopped at the limit
  std::optional<double> gap;          ///< cost / optimum − 1
  std::optional<double> gap_at_most;  ///< cost / lower_bound − 1: the gap is at most this
  bool tie = false;                   ///< cost within kTieTolerance of the optimum
  bool rescued = false;               ///< candidate-absent without indirect bids, allocated with them
  std::string detail;                 ///< the first violation, the parse error, the signal, the reason beyond its class
};

/// Invariants: methods non-empty, names unique, the last one exact_method();
/// jobs >= 1.
struct StudyOptions {
  std::vector<MethodSpec> methods;
  double time_limit = 0.0;   ///< the exact solver's, per instance (0: none)
  ExternalLimits external;   ///< per run of an external command
  int jobs = 1;
  /// Once *stop is true no instance is started and the exact solver stops as
  /// at its limit; the result is partial (StudyResult::stopped). It outlives
  /// the study. nullptr: none.
  const std::atomic<bool>* stop = nullptr;
  /// Called with the number of instances done, from the thread that finished
  /// the last one (calls are serialised).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// A method that misbehaved on one instance, to be shrunk (shrink.hpp).
struct Misbehaviour {
  StudyInstance instance;
  MethodSpec method;
  Outcome outcome = Outcome::Invalid;
  std::string what;  ///< "fails verification: …", "cost 3 is below the proven optimum 4", "killed by SIGSEGV"
};

/// Invariants: rows in instance order, then method order; unreadable and
/// misbehaviours in instance order.
struct StudyResult {
  std::vector<StudyRow> rows;
  std::vector<std::string> unreadable;  ///< one message per instance the source could not give
  std::vector<Misbehaviour> misbehaviours;
  int instances = 0;      ///< studied (readable) instances
  int exact_optimal = 0;  ///< with a proven optimum
  int exact_unallocatable = 0;
  int exact_limit = 0;    ///< the exact solver stopped at the limit
  /// StudyOptions::stop ended the study early: rows are partial, and those of
  /// instances in flight may hold exact runs stopped before their limit.
  bool stopped = false;
};

[[nodiscard]] StudyResult run_study(std::size_t count, const InstanceSource& source, const StudyOptions& options);

/// The outcome of `method` on `instance` judged as the study judges it,
/// `reference` being the exact solver's run on it (for the optimum or the
/// lower bound; nullptr: judge validity alone). `detail` receives the detail.
[[nodiscard]] Outcome judge(const model::Instance& instance, MethodRun& run, const MethodRun* reference, std::string& detail);

/// How every method runs on `instance` in a study with `options`.
[[nodiscard]] RunOptions run_options(const StudyOptions& options, const StudyInstance& instance);

/// `cost` is below what the exact run proved (its optimum or lower bound).
[[nodiscard]] bool below_reference(double cost, const MethodRun& exact);

}  // namespace coba::study
