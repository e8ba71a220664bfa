// Random instances (SPEC §2-§3) from a seed and parameters: `coba gen`, and
// every test and benchmark that needs instances.
//
// Trees are built top-down to a depth, with a share of OR nodes. Constraints
// are *planted*: a hidden schedule of every node is drawn first (children
// inside their parent, OR alternatives each a possible execution), and every
// sibling relation set, interval-point relation and window is drawn to contain
// what the hidden schedule does, so the tree itself is consistent; tightness
// sets how few other relations a set admits. Bids come from the cost model
// (cost_model.hpp), thinned to a density and with their costs perturbed, so
// that winners differ in more than distance; some leaves are made
// candidate-absent (no direct bid), some robots bid on inner nodes.
#pragma once

#include <cstdint>

#include "coba/model/instance.hpp"

namespace coba::model {

/// The sizes check_options() accepts (docs/gap-study.md "Limits"): an
/// instance's bids grow with robots × leaves and its acquaintance matrix
/// with robots², so larger ones would not fit in memory, let alone solve.
inline constexpr int kMaxGeneratedRobots = 1000;
inline constexpr int kMaxGeneratedTypes = 1000;
inline constexpr int kMaxGeneratedNodes = 10000;  ///< max_nodes; also bounds depth and branching in effect
inline constexpr int kMaxGeneratedDepth = 100;
inline constexpr int kMaxGeneratedBranching = 100;  ///< an AND node's sibling constraints grow with its children²
/// robots × max_nodes: the bids, and the time to draw them (1000 × 100 or
/// 10 × 10000 take a few seconds and under 300 MB).
inline constexpr std::int64_t kMaxGeneratedRobotsTimesNodes = 100000;

/// Invariants: robots in [1, kMaxGeneratedRobots], types in [1,
/// kMaxGeneratedTypes], subnetworks in [1, robots], depth in [0,
/// kMaxGeneratedDepth], 1 <= min_branching <= max_branching <=
/// kMaxGeneratedBranching, every share/density in [0, 1], max_nodes in [1,
/// kMaxGeneratedNodes], robots × max_nodes <= kMaxGeneratedRobotsTimesNodes,
/// arena > 0, horizon > 0.
struct GenerateOptions {
  std::uint64_t seed = 1;
  int robots = 5;
  int types = 3;
  int subnetworks = 1;
  int depth = 2;
  int min_branching = 2;
  int max_branching = 3;
  int max_nodes = 25;
  double or_share = 0.3;             ///< inner nodes that are OR
  double constraint_density = 0.5;   ///< sibling pairs under an AND that get a constraint
  double tightness = 0.6;            ///< share of the other basic relations a set excludes
  double point_constraint_share = 0.2;  ///< AND nodes given a milestone or absolute-time constraint
  double window_share = 0.2;         ///< nodes given a window
  double window_slack = 0.5;         ///< window slack, as a share of the horizon
  double acquaintance_density = 0.3; ///< off-diagonal acquaintance degrees that are > 0
  double bid_density = 0.8;          ///< cost-model direct bids kept
  double absent_share = 0.1;         ///< leaves with no direct bid at all (candidate absent)
  double indirect_share = 1.0;       ///< cost-model indirect bids kept
  double inner_bid_share = 0.2;      ///< cost-model inner-node bids kept (0: none made)
  /// The auctioneer's cost-model indirect bids kept (CostModelOptions::
  /// auctioneer_relays: on leaves its type cannot do and it keeps no reserve
  /// on); 0: none made, and nothing else drawn differs.
  double auctioneer_relay_share = 0.0;
  double reserve_share = 0.5;        ///< auctioneer reserves kept
  double reserve_markup = 1.5;       ///< reserve cost = own cost × markup
  double cost_noise = 0.2;           ///< each bid's cost × U(1 − noise, 1 + noise)
  double arena = 100.0;              ///< side of the square the robots and leaves are in
  double horizon = 200.0;            ///< span of the hidden schedule
};

/// Empty string when the options meet their invariants; else what is wrong.
[[nodiscard]] std::string check_options(const GenerateOptions& options);

/// A valid instance (validate() is empty) with explicit bids and reserves.
/// The same options give the same instance on every platform.
[[nodiscard]] Instance generate_instance(const GenerateOptions& options);

}  // namespace coba::model
