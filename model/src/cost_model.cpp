#include "coba/model/cost_model.hpp"

#include "allen_numbers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coba/model/indexed.hpp"

namespace coba::model {
namespace {

/// Solution subtrees enumerated per inner node before the model gives up
/// offering an inner bid on it (the count grows with the product of OR fan-outs).
constexpr std::size_t kMaxSubtrees = 256;

struct LeafCost {
  double travel = 0.0;   // time to reach the leaf
  double execute = 0.0;  // time to execute it
};

LeafCost leaf_cost(const Instance& inst, const IndexedInstance& ix, int robot, int leaf) {
  const Robot& r = inst.robots[static_cast<std::size_t>(robot)];
  const TaskNode& n = inst.tree.nodes[static_cast<std::size_t>(leaf)];
  const RobotType& t = inst.types[static_cast<std::size_t>(ix.robot_type[static_cast<std::size_t>(robot)])];
  return {distance(r.position, n.location) / r.speed, n.duration * t.work_factor};
}

/// The leaves (in tree order) of every solution subtree of `node`, up to a cap.
void solution_subtrees(const IndexedInstance& ix, int node, std::vector<std::vector<int>>& out) {
  const IndexedNode& n = ix.nodes[static_cast<std::size_t>(node)];
  if (n.kind == NodeKind::Leaf) {
    out.push_back({node});
    return;
  }
  if (n.kind == NodeKind::Or) {
    for (const int c : n.children) {
      std::vector<std::vector<int>> sub;
      solution_subtrees(ix, c, sub);
      for (auto& s : sub) {
        if (out.size() >= kMaxSubtrees) return;
        out.push_back(std::move(s));
      }
    }
    return;
  }
  std::vector<std::vector<int>> partial{{}};
  for (const int c : n.children) {
    std::vector<std::vector<int>> sub;
    solution_subtrees(ix, c, sub);
    std::vector<std::vector<int>> next;
    for (const auto& p : partial) {
      for (const auto& s : sub) {
        if (next.size() >= kMaxSubtrees) break;
        std::vector<int> joined = p;
        joined.insert(joined.end(), s.begin(), s.end());
        next.push_back(std::move(joined));
      }
    }
    partial = std::move(next);
  }
  for (auto& p : partial) {
    if (out.size() >= kMaxSubtrees) return;
    out.push_back(std::move(p));
  }
}

using detail::allen_between;

/// The serial execution of `leaves` by `robot`: cost, duration, earliest start;
/// nullopt when it breaks a sibling constraint inside `top` or the subtree has
/// interval-point constraints (the model does not place milestones).
struct Serial {
  double cost = 0.0, duration = 0.0, earliest_start = 0.0;
  std::vector<std::pair<int, double>> leaves;  ///< (leaf, its start after the first leaf's), in order
};

std::optional<Serial> serial_plan(const Instance& inst, const IndexedInstance& ix, int robot, int top,
                                  const std::vector<int>& leaves) {
  const Robot& r = inst.robots[static_cast<std::size_t>(robot)];
  std::vector<double> start(ix.nodes.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> end(ix.nodes.size(), std::numeric_limits<double>::quiet_NaN());
  Point2 at = r.position;
  double t = 0.0;
  double first_travel = 0.0;
  std::vector<std::pair<int, double>> plan_leaves;
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    const int leaf = leaves[k];
    if (!capable(ix, robot, leaf)) return std::nullopt;
    const TaskNode& n = inst.tree.nodes[static_cast<std::size_t>(leaf)];
    const double travel = distance(at, n.location) / r.speed;
    if (k == 0) first_travel = travel;
    t += travel;
    const LeafCost lc = leaf_cost(inst, ix, robot, leaf);
    start[static_cast<std::size_t>(leaf)] = t;
    plan_leaves.emplace_back(leaf, t - first_travel);
    t += lc.execute;
    end[static_cast<std::size_t>(leaf)] = t;
    at = n.location;
  }
  // Hull intervals of the inner nodes of the subtree, bottom up.
  std::vector<int> order;
  std::vector<int> stack{top};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    order.push_back(v);
    for (const int c : ix.nodes[static_cast<std::size_t>(v)].children) stack.push_back(c);
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const IndexedNode& n = ix.nodes[static_cast<std::size_t>(*it)];
    if (n.kind == NodeKind::Leaf) continue;
    for (const int c : n.children) {
      const auto cs = start[static_cast<std::size_t>(c)];
      if (std::isnan(cs)) continue;
      auto& s = start[static_cast<std::size_t>(*it)];
      auto& e = end[static_cast<std::size_t>(*it)];
      s = std::isnan(s) ? cs : std::min(s, cs);
      e = std::isnan(e) ? end[static_cast<std::size_t>(c)] : std::max(e, end[static_cast<std::size_t>(c)]);
    }
    if (std::isnan(start[static_cast<std::size_t>(*it)])) continue;
    if (!n.point_constraints.empty()) return std::nullopt;
    for (const IndexedConstraint& c : n.interval_constraints) {
      const auto a = static_cast<std::size_t>(c.first), b = static_cast<std::size_t>(c.second);
      if (std::isnan(start[a]) || std::isnan(start[b])) continue;
      if (!c.relation.has(allen_between(start[a], end[a], start[b], end[b]))) return std::nullopt;
    }
  }
  return Serial{t, t - first_travel, first_travel, std::move(plan_leaves)};
}

/// The cheapest serial plan of `robot` over the solution subtrees of `node`
/// (the first found among equals), or nullopt.
std::optional<Serial> cheapest_serial(const Instance& inst, const IndexedInstance& ix, int robot, int node,
                                      const std::vector<std::vector<int>>& subtrees) {
  std::optional<Serial> best;
  for (const auto& leaves : subtrees) {
    auto plan = serial_plan(inst, ix, robot, node, leaves);
    if (plan && (!best || plan->cost < best->cost)) best = std::move(plan);
  }
  return best;
}

/// Eq. 1's c^dec: `robot` executes its own decomposition, its leaves in the
/// order given, travelling between them (priced as a serial plan).
Serial own_plan(const Instance& inst, const IndexedInstance& ix, int robot, const Decomposition& d) {
  const Robot& r = inst.robots[static_cast<std::size_t>(robot)];
  const RobotType& type = inst.types[static_cast<std::size_t>(ix.robot_type[static_cast<std::size_t>(robot)])];
  Point2 at = r.position;
  double t = 0.0;
  double first_travel = 0.0;
  for (std::size_t k = 0; k < d.leaves.size(); ++k) {
    const double travel = distance(at, d.leaves[k].location) / r.speed;
    if (k == 0) first_travel = travel;
    t += travel + d.leaves[k].duration * type.work_factor;
    at = d.leaves[k].location;
  }
  return {t, t - first_travel, first_travel, {}};
}

/// Whether an award of `plan` on `node`, started as early as its earliest
/// start and the windows allow, ends by every deadline: the node's own window
/// and its ancestors' (an ancestor's interval contains the node's).
bool fits_windows(const Instance& inst, const IndexedInstance& ix, int node, const Serial& plan) {
  double start = plan.earliest_start;
  double deadline = std::numeric_limits<double>::infinity();
  for (int v = node; v >= 0; v = ix.nodes[static_cast<std::size_t>(v)].parent) {
    const Window& w = inst.tree.nodes[static_cast<std::size_t>(v)].window;
    if (w.release) start = std::max(start, *w.release);
    if (w.deadline) deadline = std::min(deadline, *w.deadline);
  }
  return start + plan.duration <= deadline;
}

}  // namespace

std::vector<Bid> model_bids(const Instance& instance, const CostModelOptions& options) {
  Instance no_bids = instance;
  no_bids.bids.clear();
  const IndexedInstance ix = index_instance(no_bids);
  std::vector<Bid> bids;
  const auto robots = static_cast<int>(instance.robots.size());
  const auto in_auction = [&](int r) {
    return r != ix.auctioneer && ix.robot_subnetwork[static_cast<std::size_t>(r)] == ix.auction_subnetwork;
  };
  // Per node: (robot, its own decomposition of the node).
  std::vector<std::vector<std::pair<int, const Decomposition*>>> own_decompositions(ix.nodes.size());
  for (const Decomposition& d : instance.decompositions) {
    own_decompositions[static_cast<std::size_t>(ix.ids.node.at(d.node))].emplace_back(ix.ids.robot.at(d.robot), &d);
  }
  for (const int node : ix.preorder) {
    const IndexedNode& n = ix.nodes[static_cast<std::size_t>(node)];
    const std::string& node_id = instance.tree.nodes[static_cast<std::size_t>(node)].id;
    if (n.kind == NodeKind::Leaf) {
      for (int r = 0; r < robots; ++r) {
        const bool auctioneer_relay = options.auctioneer_relays && r == ix.auctioneer && !capable(ix, r, node) &&
                                      ix.nodes[static_cast<std::size_t>(node)].reserve < 0;
        if (!in_auction(r) && !auctioneer_relay) continue;
        if (capable(ix, r, node)) {
          const LeafCost lc = leaf_cost(instance, ix, r, node);
          bids.push_back({instance.robots[static_cast<std::size_t>(r)].id, node_id, lc.travel + lc.execute, lc.execute,
                          lc.travel, {}});
          continue;
        }
        if (!options.indirect_bids) continue;
        // Eq. 2: the best acquaintance able to do the leaf.
        const Robot& relay = instance.robots[static_cast<std::size_t>(r)];
        double best = std::numeric_limits<double>::infinity();
        Bid bid;
        for (int s = 0; s < robots; ++s) {
          const double degree = instance.acquaintance(r, s);
          if (s == r || s == ix.auctioneer || degree <= 0.0 || !capable(ix, s, node)) continue;
          const Robot& executor = instance.robots[static_cast<std::size_t>(s)];
          const double relay_time = distance(relay.position, executor.position) / relay.speed;
          const LeafCost lc = leaf_cost(instance, ix, s, node);
          const double cost = (lc.travel + lc.execute + options.relay_cost_factor * relay_time) / (degree * degree);
          if (cost < best) {
            best = cost;
            bid = {relay.id, node_id, cost, lc.execute, relay_time + lc.travel, executor.id};
          }
        }
        if (std::isfinite(best)) bids.push_back(std::move(bid));
      }
      continue;
    }
    const auto& own = own_decompositions[static_cast<std::size_t>(node)];
    if (!options.inner_bids && own.empty()) continue;
    std::vector<std::vector<int>> subtrees;
    if (options.inner_bids) solution_subtrees(ix, node, subtrees);
    for (int r = 0; r < robots; ++r) {
      if (!in_auction(r)) continue;
      // c^val: the auctioneer's decomposition (option inner_bids).
      std::optional<Serial> best = cheapest_serial(instance, ix, r, node, subtrees);
      // c^dec: the robot's own, when an award on it can meet the windows.
      std::optional<Serial> best_own;
      for (const auto& [owner, d] : own) {
        if (owner != r) continue;
        const Serial plan = own_plan(instance, ix, r, *d);
        if (fits_windows(instance, ix, node, plan) && (!best_own || plan.cost < best_own->cost)) best_own = plan;
      }
      // Eq. 1: the cheaper; a c^val plan that cannot meet the windows is worth ∞.
      if (best_own && (!best || best_own->cost < best->cost || !fits_windows(instance, ix, node, *best))) {
        best = best_own;
      }
      if (best) {
        bids.push_back({instance.robots[static_cast<std::size_t>(r)].id, node_id, best->cost, best->duration,
                        best->earliest_start, {}});
      }
    }
  }
  return bids;
}

std::optional<SerialPlan> serial_plan_of(const Instance& instance, const std::string& robot, const std::string& node) {
  Instance no_bids = instance;
  no_bids.bids.clear();
  const IndexedInstance ix = index_instance(no_bids);
  const auto r = ix.ids.robot.find(robot);
  const auto v = ix.ids.node.find(node);
  if (r == ix.ids.robot.end() || v == ix.ids.node.end()) return std::nullopt;
  std::vector<std::vector<int>> subtrees;
  solution_subtrees(ix, v->second, subtrees);
  const std::optional<Serial> best = cheapest_serial(instance, ix, r->second, v->second, subtrees);
  if (!best) return std::nullopt;
  SerialPlan out{best->cost, best->duration, best->earliest_start, {}};
  for (const auto& [leaf, offset] : best->leaves) {
    const TaskNode& n = instance.tree.nodes[static_cast<std::size_t>(leaf)];
    const RobotType& t = instance.types[static_cast<std::size_t>(ix.robot_type[static_cast<std::size_t>(r->second)])];
    out.leaves.push_back({n.id, offset, n.duration * t.work_factor});
  }
  return out;
}

std::vector<Reserve> model_reserves(const Instance& instance) {
  Instance no_bids = instance;
  no_bids.bids.clear();
  no_bids.auction.reserves.clear();
  const IndexedInstance ix = index_instance(no_bids);
  std::vector<Reserve> reserves;
  for (const int node : ix.preorder) {
    if (ix.nodes[static_cast<std::size_t>(node)].kind != NodeKind::Leaf || !capable(ix, ix.auctioneer, node)) continue;
    const LeafCost lc = leaf_cost(instance, ix, ix.auctioneer, node);
    reserves.push_back({instance.tree.nodes[static_cast<std::size_t>(node)].id, lc.travel + lc.execute, lc.execute, lc.travel});
  }
  return reserves;
}

}  // namespace coba::model
