// The gap study (docs/gap-study.md): heuristic allocators against the exact
// optimum on generated instances. The pieces `coba allocate` and `coba gap`
// share: running any method (a heuristic or the exact branch-and-bound) the
// same way, the per-method summary, the table, the CSV, the SVG plot, and
// shrinking an instance on which a method misbehaves.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "coba/heuristic/allocate.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"

namespace coba::apps {

/// The most instances of one study (docs/gap-study.md "Limits"): every row
/// of the study, allocations included, is kept until the table is printed.
inline constexpr int kMaxGapCount = 100000;

/// A method by name: a heuristic, or the exact solver when `heuristic` is empty.
struct MethodSpec {
  std::string name;
  std::optional<heuristic::Method> heuristic;
};

/// "exact" or a heuristic's name (to_string(Method)); false on anything else.
[[nodiscard]] bool parse_method_spec(const std::string& text, MethodSpec& spec);

/// Invariants: time_limit >= 0 (0: none; the exact solver only).
struct RunOptions {
  double time_limit = 0.0;
  bool direct_only = false;  ///< clear without indirect bids (heuristic::AllocateOptions::direct_only)
};

/// One method on one instance. Invariants: allocated ⇔ the method returned an
/// allocation (for exact: Optimal, or Limit with an incumbent); allocated ⇒
/// cost finite; !allocated ⇒ reason names why ("candidate-absent",
/// "robot-conflict", "temporal", or "limit" for an exact search stopped
/// empty-handed). proven: the exact solver proved its answer (always false
/// for heuristics).
struct MethodRun {
  bool allocated = false;
  bool proven = false;
  double cost = 0.0;
  std::string reason = "none";
  std::string explanation;
  bool uses_indirect = false;
  model::Allocation allocation;
  std::vector<heuristic::StatItem> stats;
  double seconds = 0.0;
};

/// Writes `path` atomically (apps/coba/atomic_file.hpp) with `body`; false,
/// with "coba: PATH: cannot write the WHAT" on stderr, when that fails.
bool write_output(const std::string& path, const std::string& what, const std::function<void(std::ostream&)>& body);

[[nodiscard]] MethodRun run_method(const model::IndexedInstance& ix, const MethodSpec& spec, const RunOptions& options);

/// One row of the study: a method on the instance of one seed.
/// Invariants: gap set ⇔ the method allocated, verified, and an optimum exists;
/// rescued ⇒ allocated and uses_indirect.
struct StudyRow {
  std::uint64_t seed = 0;
  std::string method;
  MethodRun run;
  std::optional<double> optimum;  ///< the proven optimum of the instance
  std::optional<double> gap;      ///< cost / optimum − 1
  bool tie = false;               ///< cost within 1e-6 (relative) of the optimum
  bool verified = true;           ///< false: verify/ rejected the allocation (a bug)
  bool below_optimum = false;     ///< cheaper than the proven optimum (a bug)
  bool rescued = false;           ///< candidate-absent without indirect bids, allocated with them
  std::string violation;          ///< the first violation, when !verified
};

/// Per-method figures over the study (docs/gap-study.md "Columns").
struct MethodSummary {
  std::string method;
  int instances = 0;
  int with_optimum = 0;        ///< instances where the exact solver proved an optimum
  int allocated_with_optimum = 0;
  int ties = 0;                ///< of those with an optimum
  std::vector<double> gaps;    ///< sorted, one per instance with both
  std::vector<double> seconds; ///< sorted, every instance
  int candidate_absent = 0, robot_conflict = 0, temporal = 0, limit = 0;
  int rescued = 0;
  int invalid = 0;             ///< allocations verify/ rejected
  int below_optimum = 0;
};

[[nodiscard]] std::vector<MethodSummary> summarise(const std::vector<StudyRow>& rows, const std::vector<MethodSpec>& methods);

/// The q-quantile (nearest rank) of sorted values; 0 when empty.
[[nodiscard]] double quantile(const std::vector<double>& sorted, double q);

/// The readable table (stdout).
void write_table(std::ostream& out, const std::vector<MethodSummary>& summaries);
/// One line per row; columns in docs/gap-study.md.
void write_csv(std::ostream& out, const std::vector<StudyRow>& rows);
/// The empirical CDF of the gap per method, as a standalone SVG.
void write_gap_svg(std::ostream& out, const std::vector<MethodSummary>& summaries, const std::string& title);

/// Deletes bids, reserves, constraints, windows, milestones, subtrees and
/// robots one at a time while `fails` still holds and the instance stays
/// valid, until no single deletion keeps it failing (at most `budget` tries).
[[nodiscard]] model::Instance shrink_instance(const model::Instance& instance,
                                              const std::function<bool(const model::Instance&)>& fails, int budget = 4000);

}  // namespace coba::apps
