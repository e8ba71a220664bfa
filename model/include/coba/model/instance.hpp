// The domain of one auction round (SPEC §2-§4): robots, robot types,
// sub-networks, the acquaintance matrix, the AND/OR task tree with its sibling
// constraints, bids and the auctioneer's reserve.
//
// Cross-references are by id (strings), exactly as in the JSON instance
// format (docs/instance-format.md), so that an instance with a dangling
// reference can still be represented and `validate()` can say what is wrong.
// Solvers work on the index-resolved view of indexed.hpp, built from an
// instance that validates.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "coba/temporal/relation.hpp"

namespace coba::model {

/// A position in the plane.
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// [release, deadline] on a node's interval: start >= release, end <= deadline.
/// Invariant: both finite when set; release <= deadline when both are set.
struct Window {
  std::optional<double> release;
  std::optional<double> deadline;
  [[nodiscard]] bool empty() const { return !release && !deadline; }
};

/// A capability class. Invariants: id unique and an id token (Instance);
/// speed > 0 (the default speed of its robots); work_factor > 0 (execution
/// time of a leaf is its nominal duration times this factor, in the cost
/// model).
struct RobotType {
  std::string id;
  double speed = 1.0;
  double work_factor = 1.0;
};

/// Invariants: id unique, an id token (Instance), not "reserve"; type names a
/// RobotType; speed > 0; subnetwork names one of Instance::subnetworks.
struct Robot {
  std::string id;
  std::string type;
  Point2 position;
  double speed = 1.0;
  std::string subnetwork;
};

enum class NodeKind { And, Or, Leaf };
[[nodiscard]] const char* to_string(NodeKind kind);

/// A named time point of an AND node: it lies within the node's interval.
/// Invariant: id unique among all node and milestone ids, an id token
/// (Instance); `at` finite if set.
struct Milestone {
  std::string id;
  std::optional<double> at;  ///< fixed time, when the milestone is not free
};

/// `first` relation `second` between two sibling intervals of an AND node, an
/// Allen relation set (interval-interval names `= < > d di o oi m mi s si f fi`).
/// Invariants: first != second, both children of the AND node carrying it;
/// relation non-empty.
struct IntervalConstraint {
  std::string first;
  std::string second;
  temporal::Relation relation;
};

/// `node` relation `point`: an interval-point relation set (names
/// `> si di fi <`: node after / started by / contains / finished by / before
/// the point) between a child of the AND node and a milestone of that node
/// or an absolute time. Invariants: exactly one of milestone, time is set;
/// node is a child of the AND node; relation non-empty.
struct PointConstraint {
  std::string node;
  std::optional<std::string> milestone;
  std::optional<double> time;
  temporal::Relation relation;
};

/// A task node. Invariants: id unique and an id token (Instance); a Leaf has
/// no children, capable_types non-empty (each names a RobotType), duration > 0
/// and finite; an And/Or node has at least one child; only And nodes carry
/// milestones and constraints; every constraint relates children of this node.
struct TaskNode {
  std::string id;
  NodeKind kind = NodeKind::Leaf;
  std::vector<std::string> children;
  Window window;
  // Leaf only.
  Point2 location;
  std::vector<std::string> capable_types;
  double duration = 1.0;
  // And only.
  std::vector<Milestone> milestones;
  std::vector<IntervalConstraint> interval_constraints;
  std::vector<PointConstraint> point_constraints;
};

/// A rooted tree. Invariants: root names a node; every other node is the
/// child of exactly one node; no cycles; every node is reachable from root.
struct TaskTree {
  std::string root;
  std::vector<TaskNode> nodes;
};

/// A bid (SPEC §3). Direct when executor is empty: `robot` executes `node`
/// itself (an inner node by its own decomposition). Indirect otherwise:
/// `robot` is the relay bidding on behalf of its acquaintance `executor`.
/// Invariants: robot and executor name robots, executor != robot; node names
/// a node; cost >= 0, duration > 0, earliest_start >= 0, all finite; at most
/// one bid per (robot, node, executor); a robot bids indirectly on a node only
/// if it has no direct bid on it (eq. 2 is made only when c_r is infinite);
/// the relay is in the auction's sub-network and is not the auctioneer.
struct Bid {
  std::string robot;
  std::string node;
  double cost = 0.0;
  double duration = 1.0;
  double earliest_start = 0.0;
  std::string executor;
  [[nodiscard]] bool indirect() const { return !executor.empty(); }
};

/// The auctioneer's reserve for a leaf it can execute itself (SPEC §4); leaves
/// without one have reserve cost ∞. Invariants: node names a leaf, at most one
/// reserve per leaf; cost >= 0, duration > 0, earliest_start >= 0, finite.
struct Reserve {
  std::string node;
  double cost = 0.0;
  double duration = 1.0;
  double earliest_start = 0.0;
};

/// One step of a robot's own decomposition: a basic action at `location`
/// taking `duration` (nominal; times the robot's work_factor, as a tree leaf).
/// Invariants: location finite; duration > 0 and finite.
struct DecompositionLeaf {
  Point2 location;
  double duration = 1.0;
};

/// A robot's own decomposition of an inner node of the tree (eq. 1's c^dec,
/// paper Fig. 3's shaded zones): leaves the robot executes itself, one after
/// another in the order given, travelling between them. Private to the robot:
/// the auctioneer sees only the bid the cost model makes from it
/// (docs/cost-model.md); an instance with a bid table ignores it.
/// Invariants: robot names a robot; node names an AND or OR node; leaves
/// non-empty. A robot may give several decompositions of one node.
struct Decomposition {
  std::string robot;
  std::string node;
  std::vector<DecompositionLeaf> leaves;
};

/// Invariant: auctioneer names a robot; the auction's sub-network is its.
struct Auction {
  std::string auctioneer;
  std::vector<Reserve> reserves;
};

/// How bids and reserves are made when the file gives none (cost_model.hpp).
/// Invariants: relay_cost_factor >= 0.
struct CostModelOptions {
  bool inner_bids = false;         ///< also bid on inner nodes (serial execution)
  bool indirect_bids = true;       ///< eq. 2 bids through acquaintances
  double relay_cost_factor = 1.0;  ///< c_r(s) = factor · distance(r, s) / speed_r
  /// The auctioneer, too, bids indirectly (eq. 2 through its own
  /// acquaintances, a_ii = 1) on each leaf its type cannot do and it keeps
  /// no reserve on (docs/sim.md, reading A7). Needs indirect_bids.
  bool auctioneer_relays = false;
};

/// One auction round. Invariants: acquaintance is robots.size() square, entries
/// in [0, 1], diagonal 1 (row i is robot i's acquaintance row, not symmetric);
/// subnetwork ids unique; everything above. Every id (type, sub-network,
/// robot, node, milestone) is an id token: non-empty, no byte below 0x21 and
/// no 0x7f (no whitespace or control characters; UTF-8 is fine), one token
/// of the line formats; `name` has no control characters. The bid costs and
/// the reserve costs, summed (bids then reserves), are finite, so every total
/// cost is a number.
struct Instance {
  std::string name;
  std::vector<RobotType> types;
  std::vector<std::string> subnetworks;
  std::vector<Robot> robots;
  Eigen::MatrixXd acquaintance;
  TaskTree tree;
  std::vector<Bid> bids;
  Auction auction;
  /// The robots' own decompositions. The file lists them on each robot
  /// (`robots[i].decompositions`): the reader keeps that order, the writer
  /// lists each robot's under it in the order they come here.
  std::vector<Decomposition> decompositions;
};

}  // namespace coba::model
