// Schedule repair (`coba repair`): keep an allocation's cut and winners and
// move its start times as little as possible — least squares on the award
// starts — so that every temporal constraint, window and earliest start holds
// (SPEC §2, §4; docs/allocation-format.md).
//
// The problem is disjunctive: an Allen relation set is a choice among basic
// relations, a node above the cut spans the hull of its children (which child
// starts first, which ends last is a choice), and the auctioneer's reserve
// leaves need an order. Each set of choices is a system of difference
// constraints and, with the objective, a convex QP (solved with Ipopt). The
// choices are searched depth first, pruned by path consistency on the
// qualitative network, by negative cycles of the choices' STN, and by the QP
// value of the relaxation of what is still undecided; the nearest schedule
// found is optimal when the search ends within its QP limit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/instance.hpp"

namespace coba::solver {

/// Strict comparisons are never given a separation below this, so that a
/// checker reading numbers with a tolerance of 1e-6 (`coba verify`'s default
/// ε) still sees them strict.
inline constexpr double kMinimumGap = 1e-5;

/// Invariants: margin > 0; qp_limit 0 means no limit.
struct RepairOptions {
  /// A strict comparison x < y is kept as x <= y - gap with
  /// gap = max(margin × min(1, shortest awarded duration), kMinimumGap): a
  /// schedule of short tasks is not pushed apart by more than they last.
  double margin = 1e-3;
  /// Most QPs (Ipopt solves) the search may use before it stops with Limit.
  std::uint64_t qp_limit = 10000;
};

enum class RepairStatus {
  Repaired,           ///< the nearest schedule (all shifts zero when the given one already held)
  Infeasible,         ///< no schedule exists for these winners; `explanation` (and maybe `proof`) says why
  Limit,              ///< the search stopped before it could decide (QP limit, or numerical trouble)
  InvalidAllocation,  ///< the cut or the winners are wrong; repair only moves times
};

[[nodiscard]] const char* to_string(RepairStatus status);

/// One award's move. Invariant: shift == new_start - old_start.
struct NodeShift {
  std::string node;
  double old_start = 0.0;
  double new_start = 0.0;
  double shift = 0.0;
};

/// Counters of one repair, printed `name: value` by format_stats().
struct RepairStats {
  std::uint64_t nodes = 0;            ///< search nodes whose choices' STN was built (scenarios tried)
  std::uint64_t qps = 0;              ///< QPs solved by Ipopt (none where the given starts already fit)
  std::uint64_t pc_prunes = 0;        ///< choices refuted by path consistency
  std::uint64_t stn_prunes = 0;       ///< choices whose STN has a negative cycle
  std::uint64_t bound_prunes = 0;     ///< choices whose QP value is no better than the best schedule
  std::uint64_t pair_branches = 0;    ///< splits of a disjunctive relation (or a reserve order)
  std::uint64_t hull_branches = 0;    ///< splits on which child starts or ends a node above the cut
  std::uint64_t candidates = 0;       ///< QP solutions checked against the real constraints
  std::uint64_t polished = 0;         ///< QP solutions made exact on their active constraints
  std::uint64_t qp_failures = 0;      ///< QPs Ipopt did not solve
  std::uint64_t numeric_rejects = 0;  ///< QP solutions off their constraints by more than the tolerance
  double seconds = 0.0;
};

/// "nodes: 3\nqps: 2\n...": one `name: value` line per counter.
[[nodiscard]] std::string format_stats(const RepairStats& stats);

/// Invariants:
///  - has_schedule ⇔ status == Repaired, or status == Limit and a schedule was
///    found before the limit (then it meets every constraint but may not be
///    the nearest);
///  - has_schedule ⇒ `allocation` has the input's awards in the input's
///    order with the same winners, new starts (and reported ends moved with
///    them), reported award costs set to the winners' costs, total_cost the
///    winners' costs summed in award order (whatever the input said), and
///    every free milestone of an AND node above the cut given a time;
///    shifts has one entry per award in that order and squared_distance is
///    the sum of their squares;
///  - status == InvalidAllocation ⇔ problems is non-empty;
///  - status == Infeasible ⇒ explanation is non-empty; proof is a
///    `qcn-proof 1` refutation (docs/proof-format.md, variables named in `%`
///    comments) exactly when the qualitative relations alone are inconsistent.
struct RepairResult {
  RepairStatus status = RepairStatus::Limit;
  bool has_schedule = false;
  model::Allocation allocation;
  std::vector<NodeShift> shifts;
  double squared_distance = 0.0;
  double gap = 0.0;  ///< the separation strict comparisons were given
  std::vector<std::string> problems;
  std::string explanation;
  std::string proof;
  RepairStats stats;
};

/// Requires model::validate(instance) to be empty (the allocation may be
/// anything: what is wrong with its cut or winners comes back as problems).
[[nodiscard]] RepairResult repair_schedule(const model::Instance& instance, const model::Allocation& allocation,
                                           const RepairOptions& options = {});

}  // namespace coba::solver
