// Scheduling a fixed cut and fixed winners (SPEC §2, §4): find the earliest
// start times that meet every duration, earliest start, window, sibling and
// interval-point constraint, the hull semantics of the nodes above the cut
// and the auctioneer's one-after-another reserve leaves — or show that none
// exists and say which constraints are to blame.
//
// The awards compile to a disjunctive temporal problem (temporal/dtp.hpp):
// an Allen relation set is a disjunction of its basic relations, each a
// conjunction of endpoint (in)equalities; an AND node above the cut starts
// with some child and ends with some child; two reserve leaves go in either
// order with the travel time between them. Exact, like the checker
// (docs/allocation-format.md), except that strict comparisons must be
// separable by DtpOptions::min_gap.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/indexed.hpp"
#include "coba/temporal/dtp.hpp"

namespace coba::model {

/// An award to schedule: `bid` indexes IndexedInstance::bids, or -1 for the
/// auctioneer's reserve on leaf `node`.
struct ScheduledAward {
  int node = 0;
  int bid = -1;
};

struct ScheduleOptions {
  temporal::DtpOptions dtp;
  /// On failure, find a minimal set of constraints that cannot all hold (one
  /// DTP solve per constraint; off for callers that only need the answer).
  /// The search stops at dtp.deadline (and dtp.node_limit per solve); then
  /// the set is not minimal (ScheduleResult::core_minimal false).
  bool explain = false;
};

/// Invariants: Consistent ⇒ starts[k] is award k's start, milestones holds a
/// time for each free milestone of an AND node above the cut, and the
/// schedule meets every constraint; Inconsistent ⇒ `explanation` says why
/// (the core when options.explain; `core` its items, a set that cannot all
/// hold, minimal unless a limit cut the explanation short: core_minimal);
/// Unknown ⇒ a limit of options.dtp stopped the search; InvalidCut ⇒ the awards
/// are not a cut of a solution tree and `explanation` says how.
struct ScheduleResult {
  enum class Status { Consistent, Inconsistent, Unknown, InvalidCut } status = Status::Unknown;
  std::vector<double> starts;
  std::map<std::string, double> milestones;
  double gap = 0.0;
  std::vector<std::string> core;
  bool core_minimal = true;
  std::string explanation;
  temporal::DtpStats stats;
};

[[nodiscard]] ScheduleResult schedule_awards(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards,
                                             const ScheduleOptions& options = {});

/// Invariants: Impossible ⇒ no completion of the partial allocation has a
/// schedule; Possible says nothing more than that the relaxation holds;
/// Unknown ⇒ a limit of options.dtp stopped the search; InvalidCut ⇒ the
/// awards and open nodes are not part of one cut (`explanation` says how).
struct PartialScheduleResult {
  enum class Status { Possible, Impossible, Unknown, InvalidCut } status = Status::Unknown;
  std::string explanation;
  temporal::DtpStats stats;
};

/// A relaxation for searches over partial allocations: `awards` made so far,
/// `open` the nodes still to be covered (each will be awarded, or refined
/// into awards below it). Sound: every node on or above a completion's cut
/// has an interval, so each sibling, interval-point, window and reserve-order
/// constraint among the nodes on or above the partial cut binds every
/// completion, and an open node lasts at least, and starts no earlier than,
/// the least duration and earliest start that any usable bid or reserve on it
/// or below it allows (an AND hull at least its longest child's).
[[nodiscard]] PartialScheduleResult check_partial_schedule(const IndexedInstance& ix,
                                                           const std::vector<ScheduledAward>& awards,
                                                           const std::vector<int>& open,
                                                           const ScheduleOptions& options = {});

/// The allocation document of scheduled awards (costs and total filled in).
[[nodiscard]] Allocation make_allocation(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards,
                                         const ScheduleResult& schedule, const std::string& method);

/// Travel time of the auctioneer between two leaves.
[[nodiscard]] double reserve_travel(const IndexedInstance& ix, int leaf_a, int leaf_b);

}  // namespace coba::model
