// The clearing problem of one auction round (SPEC §4), as every exact backend
// answers it: choose the cut, the winners and the schedule that minimise the
// total cost, or prove that no allocation exists.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "coba/model/allocation.hpp"

namespace coba::solver {

enum class ClearingStatus {
  Optimal,        ///< `allocation` is a minimum-cost allocation (within `tolerance`)
  Unallocatable,  ///< no allocation exists; `reason` (and maybe `absent_leaves`) says why
  Limit,          ///< stopped by a limit: `allocation` (if any) is the best found, `lower_bound` proven
};

[[nodiscard]] const char* to_string(ClearingStatus status);

/// Why an instance is unallocatable (SPEC §4), most specific first.
enum class UnallocatableReason {
  None,
  CandidateAbsent,  ///< some leaves have no finite bid and no way around them
  RobotConflict,    ///< every covering needs a robot twice
  Temporal,         ///< every covering that robots could staff is temporally infeasible
  Unclassified,     ///< no allocation exists, but a limit stopped the search for which of the above is why
};

[[nodiscard]] const char* to_string(UnallocatableReason reason);

/// Limits and tolerances shared by the exact backends. Invariants: limits >= 0
/// (0: none); tolerance >= 0. The time limit is wall-clock seconds for the
/// whole call, explanations included; +∞ or one too large for the clock is
/// none (temporal/deadline.hpp), and so is NaN or a negative one for the
/// branch-and-bound (the MILP backend rejects those: check_options()).
struct ClearingOptions {
  double time_limit_s = 0.0;
  std::uint64_t node_limit = 0;
  double tolerance = 1e-6;  ///< costs within it are equal
  /// The branch-and-bound stops, as at its time limit, once *stop is true (a
  /// caller's interrupt); it must outlive the call. nullptr: none. CBC does
  /// not watch it.
  const std::atomic<bool>* stop = nullptr;
};

/// Invariants: Optimal ⇒ has_allocation, cost == lower_bound (within
/// tolerance) and the allocation passes verify/; Unallocatable ⇒
/// !has_allocation, reason != None, explanation non-empty; Limit ⇒
/// lower_bound <= cost when has_allocation. `cost` is +∞ without allocation.
struct ClearingResult {
  ClearingStatus status = ClearingStatus::Limit;
  bool has_allocation = false;
  model::Allocation allocation;
  double cost = std::numeric_limits<double>::infinity();
  double lower_bound = 0.0;
  UnallocatableReason reason = UnallocatableReason::None;
  std::vector<std::string> absent_leaves;  ///< for CandidateAbsent: leaf ids without any finite bid
  std::string explanation;
};

}  // namespace coba::solver
