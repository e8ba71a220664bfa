// The index-resolved view of a valid instance, for code that computes: every
// id replaced by its position, the tree's parent links, the bids per node.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "coba/model/instance.hpp"

namespace coba::model {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Index maps of one instance. Invariant: each map is the inverse of the
/// corresponding id vector of the instance it was built from.
struct IdMaps {
  std::unordered_map<std::string, int> robot, type, subnetwork, node, milestone_owner;
};

struct IndexedConstraint {
  int first = 0, second = 0;  ///< node indices, children of the AND node
  temporal::Relation relation;
};
/// Invariant: exactly one of milestone >= 0 (index into the AND node's
/// milestones) and time (absolute) is meaningful.
struct IndexedPointConstraint {
  int node = 0;
  int milestone = -1;
  double time = 0.0;
  temporal::Relation relation;
};

/// Invariants: parent == -1 exactly for the root; children[k]'s parent is this
/// node; bids lists indices into IndexedInstance::bids on this node; reserve
/// is the reserve index or -1; depth(root) = 0.
struct IndexedNode {
  NodeKind kind = NodeKind::Leaf;
  int parent = -1;
  int depth = 0;
  std::vector<int> children;
  std::vector<int> capable_types;
  std::vector<IndexedConstraint> interval_constraints;
  std::vector<IndexedPointConstraint> point_constraints;
  std::vector<int> bids;
  int reserve = -1;
};

/// Invariants: executor == -1 for a direct bid; relay/robot indices valid.
struct IndexedBid {
  int robot = 0;
  int node = 0;
  int executor = -1;
  double cost = 0.0;
  double duration = 1.0;
  double earliest_start = 0.0;
  /// False when SPEC §3 drops the bid before clearing (an indirect bid whose
  /// executor is in the auction's sub-network and bid directly on the node)
  /// or when it is indirect through an acquaintance of degree 0 (eq. 2).
  bool valid = true;
  /// False when the bid is on a leaf that its executing robot's type cannot
  /// do (bids are claims; the checker reports an award on one as wrong-type).
  bool capable = true;
  /// What clearing may use.
  [[nodiscard]] bool usable() const { return valid && capable; }
};

/// Invariant: built from a valid instance (validate() empty), which it
/// references and must not outlive.
struct IndexedInstance {
  const Instance* source = nullptr;
  IdMaps ids;
  int root = 0;
  std::vector<IndexedNode> nodes;      ///< in the order of instance.tree.nodes
  std::vector<int> robot_type;         ///< per robot
  std::vector<int> robot_subnetwork;   ///< per robot
  std::vector<IndexedBid> bids;        ///< in the order of instance.bids
  int auctioneer = 0;
  int auction_subnetwork = 0;
  std::vector<int> preorder;           ///< node indices, root first
};

/// Requires validate(instance) to be empty.
[[nodiscard]] IndexedInstance index_instance(const Instance& instance);

/// True when robot `robot` may execute leaf `node` by its type.
[[nodiscard]] bool capable(const IndexedInstance& ix, int robot, int node);

/// Euclidean distance.
[[nodiscard]] double distance(Point2 a, Point2 b);

}  // namespace coba::model
