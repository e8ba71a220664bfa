// The clearing problem of one auction round (SPEC §4) as a mixed-integer
// linear program, solved with COIN-OR CBC: an exact backend independent of
// the branch-and-bound reference, and the model behind `--write-lp`.
//
// The formulation:
//  - binaries: active(N) per node (N is in the solution tree, on or above the
//    cut), above(N) per inner node (N is above the cut), one award binary per
//    usable bid and per reserve; awarded(N) = Σ N's award binaries;
//    active(root) = 1; active(N) = awarded(N) + above(N); an AND node above
//    the cut activates every child, an OR node exactly one; a leaf is awarded
//    when active; a robot is the direct winner, relay or executor of at most
//    one award;
//  - continuous start(N), finish(N) per node and one time per free milestone,
//    within a box from the windows of N and its ancestors (which makes every
//    window a bound) and a horizon H (below);
//  - an awarded node lasts its winner's duration and starts no earlier than
//    its earliest start; a node above the cut spans its children: no later
//    than any child's start, no earlier than any child's end, and — where a
//    constraint needs the exact interval — equal to some child's start / end
//    (witness binaries); an OR node above the cut equals its chosen child;
//  - every Allen and interval-point relation set on children of an AND node
//    above the cut is a disjunction over its basic relations: one indicator
//    binary per basic relation, exactly one of them set when the parent is
//    above the cut; for each pair of endpoints (p, q) the indicators of the
//    basic relations that put p <, =, > q switch on p <= q − δ, p = q,
//    p >= q + δ through big-M rows (the endpoint conditions are derived from
//    temporal::basic_between, not typed in); a milestone lies in its AND
//    node's interval;
//  - two reserve leaves kept by the auctioneer are ordered (two order
//    binaries), the second starting at least the travel time
//    distance / auctioneer speed after the first ends;
//  - minimise Σ cost × award.
// Strict comparisons x < y are x ≤ y − δ, δ on the right-hand side. Every
// big-M is the largest value its row's left-hand side can exceed its bound
// by over the variables' boxes (but at least 1: no coefficient on a binary
// is small enough for CBC to take for noise); the horizon H bounds the earliest
// schedule of every feasible allocation (see horizon() in milp.cpp):
//   H = A + D + T + S + 1, A the largest release, earliest start, fixed
//   milestone or absolute time (+δ); D the most a solution tree can add up in
//   winning durations; T (reserve leaves − 1) × the longest reserve travel;
//   S δ × the number of strict endpoint comparisons the constraints can make.
// Numerics: δ next to big-Ms in the hundreds is close to what CBC resolves,
// so CBC runs on unscaled rows with primal and integer tolerances of 1e-9
// and without Clp's presolve, and an "infeasible" of its standard driver is
// re-solved by plain branch and bound before it is believed (each of these
// fixed a wrong "infeasible" that tests/regress/solver/ keeps).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "coba/model/indexed.hpp"
#include "coba/solver/clearing.hpp"

namespace coba::solver {

/// Invariants: strict_gap > 1e-6 (it must exceed the checker's ε so that a
/// strict comparison stays strict when read with the tolerance) and finite;
/// log_level in [0, 4]; limits as ClearingOptions.
struct MilpOptions {
  ClearingOptions limits;
  double strict_gap = 1e-5;  ///< δ: x < y is modelled as x <= y - δ
  /// Witness binaries (the exact hull) for every node above the cut, not only
  /// for the nodes whose constraints need them (a check of the reduction).
  bool exact_hulls_everywhere = false;
  int log_level = 0;  ///< CBC's log level; 0 is silent
  /// CbcModel::branchAndBound alone instead of CBC's standard driver
  /// (CbcMain1: presolve, preprocessing, cuts, heuristics): slower, a
  /// cross-check of the driver.
  bool plain_branch_and_bound = false;
};

/// Empty when the options meet their invariants; else what is wrong.
[[nodiscard]] std::string check_options(const MilpOptions& options);

/// The size of the model and what CBC did. Invariants: variables ==
/// binaries + continuous; all counts >= 0; infeasibility_overruled <=
/// infeasibility_checks; cbc_solves counts every CBC run: 0 when the
/// instance was decided without CBC (candidate absent), one more for each
/// infeasibility check (the standard driver's "infeasible" re-solved by
/// plain branch and bound) and one for naming the reason of an infeasible
/// model (solved again without its temporal constraints, without a node
/// limit but before the same deadline: one deadline, from
/// limits.time_limit_s, bounds the whole solve_milp() call, and CBC measures
/// it in wall-clock time).
struct MilpStats {
  int variables = 0;
  int binaries = 0;
  int continuous = 0;
  int constraints = 0;
  int nonzeros = 0;
  int witness_binaries = 0;   ///< hull witnesses (part of binaries)
  int relation_binaries = 0;  ///< basic-relation indicators (part of binaries)
  int order_binaries = 0;     ///< reserve orders (part of binaries)
  double horizon = 0.0;       ///< H
  double largest_big_m = 0.0;
  std::uint64_t cbc_nodes = 0;
  std::uint64_t cbc_iterations = 0;
  int cbc_solves = 0;
  int infeasibility_checks = 0;
  int infeasibility_overruled = 0;  ///< checks that found a solution after all
  double schedule_gap = 0.0;  ///< the separation strict comparisons got in the returned schedule
  double cbc_seconds = 0.0;
  double seconds = 0.0;       ///< everything, building and scheduling included
};

/// "variables: 12\nbinaries: 9\n...": one `name: value` line per field.
[[nodiscard]] std::string format_stats(const MilpStats& stats);

/// Invariants: error non-empty ⇔ nothing was solved (invalid options, CBC
/// failed), and then clearing.status == Limit without allocation; otherwise
/// `clearing` meets ClearingResult's invariants — an Optimal or Limit
/// allocation's times are the earliest schedule of the scenario CBC chose
/// (relations, hull witnesses, reserve order), recomputed exactly by the STN
/// solver and checked against every constraint of that scenario here.
/// Unallocatable results have lower_bound = cost = +∞.
struct MilpResult {
  ClearingResult clearing;
  MilpStats stats;
  std::string error;
};

/// Requires ix built from a valid instance. Uses only bids that are
/// IndexedBid::usable() and, for an indirect bid, whose relay has a positive
/// acquaintance degree for its executor (the checker rejects the others).
[[nodiscard]] MilpResult solve_milp(const model::IndexedInstance& ix, const MilpOptions& options = {});

/// Invariants: ok ⇔ error empty; rows/columns are the model's (a reader of
/// the file sees the same numbers: every row has one sense, none is ranged).
struct LpExport {
  bool ok = false;
  std::string error;
  int rows = 0;
  int columns = 0;
};

/// The model of solve_milp() (its temporal form) in CPLEX LP format, with
/// names from the instance's ids: award_<node>_<robot>[_for_<executor>],
/// reserve_<node>, active_<node>, above_<node>, start_<node>, finish_<node>,
/// milestone_<id>, rel_<first>_<second>_<basic>, pt_<node>_<point>_<basic>,
/// hullstart_<node>_<child>, hullfinish_<node>_<child>, order_<a>_<b>
/// (characters outside [A-Za-z0-9_] become '_'; a clash gets a suffix).
[[nodiscard]] LpExport write_lp(const model::IndexedInstance& ix, const MilpOptions& options, std::ostream& out);

}  // namespace coba::solver
