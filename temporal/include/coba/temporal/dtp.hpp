// Disjunctive temporal problems: difference constraints that always hold,
// plus disjunctions whose alternatives are each a conjunction of difference
// constraints (an Allen basic relation between two intervals, "which child
// starts first", "a before b or b before a" with a travel gap, ...).
//
// Decided by depth-first search over the disjunctions with an all-pairs
// distance matrix kept incrementally (O(n²) per added constraint): an
// alternative is pruned as soon as one of its constraints closes a negative
// cycle; only a disjunction that the earliest schedule of the decisions so
// far breaks is branched on (any solution meets one of its alternatives, so
// that is complete), the one with the fewest surviving alternatives first; a
// disjunction already entailed or met costs no branch. The schedule is the
// earliest one of the chosen alternatives' STN (stn.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coba/temporal/deadline.hpp"
#include "coba/temporal/solve.hpp"
#include "coba/temporal/stn.hpp"

namespace coba::temporal {

using Conjunction = std::vector<DifferenceConstraint>;

/// At least one alternative holds. Invariant: alternatives non-empty.
struct Disjunction {
  std::vector<Conjunction> alternatives;
};

/// Node 0 is the origin; every node is at or after it. Invariant: every
/// constraint's nodes are in [0, nodes).
struct Dtp {
  int nodes = 1;
  std::vector<DifferenceConstraint> always;
  std::vector<Disjunction> disjunctions;
};

/// Invariants: node_limit 0 means none; 0 < min_gap <= max_gap.
struct DtpOptions {
  std::uint64_t node_limit = 0;
  /// The search gives up (Unknown) at this time; the default: never.
  Deadline deadline;
  /// Strict constraints get a separation found by stn.hpp, at most max_gap;
  /// a schedule whose separation would fall below min_gap (so that a checker
  /// with a tolerance could not see it strict) counts as no schedule.
  double max_gap = 1.0;
  double min_gap = 1e-5;
  /// Cycles within this of zero are zero (sums of the same durations added in
  /// another order must not open or close a cycle).
  double tolerance = 1e-9;
};

struct DtpStats {
  std::uint64_t nodes = 0;       ///< alternatives tried
  std::uint64_t backtracks = 0;  ///< alternatives refuted
  std::uint64_t pruned = 0;      ///< alternatives removed by forward checking
  std::uint64_t entailed = 0;    ///< disjunctions decided without a branch
};

/// Invariants: Consistent ⇒ times.size() == nodes, times[0] == 0, every
/// `always` constraint and, for each disjunction k, every constraint of
/// alternative choice[k] hold (strict ones by at least gap); Unknown ⇒ the
/// node limit or the deadline stopped the search.
struct DtpResult {
  SolveStatus status = SolveStatus::Unknown;
  std::vector<double> times;
  std::vector<int> choice;
  double gap = 0.0;
  DtpStats stats;
};

[[nodiscard]] DtpResult solve_dtp(const Dtp& dtp, const DtpOptions& options = {});

}  // namespace coba::temporal
