// The cost model: bids and reserves from robots and tasks, for instances that
// give no bid table (docs/cost-model.md).
//
// Direct bid of robot r on leaf L (eq. 1, auctioneer's decomposition):
//   travel  = |pos_r − loc_L| / speed_r
//   execute = duration_L · work_factor(type_r)
//   cost = travel + execute, duration = execute, earliest start = travel.
// Only robots of a capable type in the auction's sub-network bid directly
// (the others cannot hear the announcement); the auctioneer keeps its work as
// reserve instead of bidding.
// Indirect bid of r on L (eq. 2), made only when r cannot bid directly (by
// the auctioneer too, for a leaf its type cannot do, with option
// auctioneer_relays):
//   min over acquaintances s (a_rs > 0, s capable) of (c_s(L) + c_r(s)) / a_rs²
// with c_r(s) = relay_cost_factor · |pos_r − pos_s| / speed_r, duration that of
// s, earliest start = c_r(s)'s travel time + s's travel time to L.
// Inner-node bids, eq. 1: b_r(N) = min(c^val, c^dec).
//   c^val (option inner_bids): r executes a solution subtree of N alone, its
//   leaves one after another in tree order, travelling between them; offered
//   only when that serial order meets every sibling constraint inside N, and
//   priced at the cheapest such subtree.
//   c^dec (whenever r gives its own decompositions of N, Instance::decompositions):
//   r executes its own leaves in its order, priced the same way; a plan is
//   considered only when an award on it can meet N's window and its
//   ancestors'. A c^val plan that cannot meet them loses to any c^dec plan.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coba/model/instance.hpp"

namespace coba::model {

/// Bids the cost model makes for `instance` (its robots, tree, acquaintances).
/// Requires the instance, bids aside, to validate.
[[nodiscard]] std::vector<Bid> model_bids(const Instance& instance, const CostModelOptions& options);

/// The plan an inner-node bid's c^val is priced on: one robot doing the
/// leaves of a solution subtree of the node one after another, travelling
/// between them. Invariants: leaves non-empty, in execution order; the first
/// offset 0, each offset >= the previous one's plus its duration (travel
/// between); duration = the last offset + its duration.
struct SerialLeaf {
  std::string node;
  double offset = 0.0;    ///< start after the node's start
  double duration = 0.0;  ///< nominal duration × the robot's work factor
};
struct SerialPlan {
  double cost = 0.0;            ///< the c^val the bid is priced at
  double duration = 0.0;        ///< the node's interval, first start to last end
  double earliest_start = 0.0;  ///< travel to the first leaf
  std::vector<SerialLeaf> leaves;
};

/// The serial plan model_bids (option inner_bids) prices `robot`'s c^val
/// bid on inner node `node` by: the cheapest solution subtree whose serial
/// order keeps every sibling constraint inside `node` (the first among
/// equals), from the robot's position. nullopt when it has none, or when
/// either id is unknown. Requires the instance, bids aside, to validate.
[[nodiscard]] std::optional<SerialPlan> serial_plan_of(const Instance& instance, const std::string& robot, const std::string& node);

/// The auctioneer's reserves: a leaf its type can execute, priced as its own
/// direct bid would be.
[[nodiscard]] std::vector<Reserve> model_reserves(const Instance& instance);

}  // namespace coba::model
