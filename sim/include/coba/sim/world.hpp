// The simulated world (paper §5.1): the arena, the robots of three types that
// explore by random waypoint when idle, sites that arrive by a Poisson
// process (eq. 10) and are discovered within sensing range, who hears whom,
// and the bookkeeping of completed (NCT) and failed (NFT) sites.
//
// One step, in this order: sites arrive; robots move; the topology and the
// sub-networks are recomputed; sites within a robot's sensing range are
// discovered; sites past their deadline fail. Coordination (coordination.hpp)
// acts between discovery and the deadline check.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "coba/model/instance.hpp"
#include "coba/sim/comm.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/site.hpp"
#include "coba/sim/trace.hpp"

namespace coba::sim {

/// A robot's state besides its position (World::positions() holds the one
/// position of each robot). Invariants: 0 <= type < kTypeCount; waypoint
/// inside the arena; task >= 0 ⇔ the robot is committed to a leaf of a site
/// (coordination sets it), otherwise it explores.
struct Robot {
  int type = 0;
  model::Point2 waypoint;
  int task = -1;  ///< index into the coordinator's task list, -1 when idle
};

/// Counters of a run, printed `name: value`. Invariants: nct + nft <=
/// sites_issued (the rest are open); nft == nft_allocation + nft_deadline +
/// nft_undiscovered.
struct WorldStats {
  std::int64_t steps = 0;
  std::int64_t sites_issued = 0;
  std::int64_t sites_discovered = 0;
  std::int64_t sites_urgent = 0;  ///< issued sites drawn urgent (SiteConfig::urgent_fraction)
  std::int64_t nct = 0;  ///< sites completed by their deadline
  std::int64_t nft = 0;  ///< sites failed: at allocation (urgent) or by their deadline (found or not)
  std::int64_t nft_allocation = 0;    ///< urgent sites whose candidate-absent round failed them (readings A2, M2)
  std::int64_t nft_deadline = 0;      ///< discovered sites whose deadline passed first
  std::int64_t nft_undiscovered = 0;  ///< sites whose deadline passed before any robot found them
  std::int64_t subnetwork_changes = 0;  ///< robot-steps at which a robot's sub-network changed
  double subnetworks_sum = 0.0;         ///< Σ over steps of the number of sub-networks
  /// The link model's calibration measures (docs/sim.md, *Calibrating the
  /// link model*): Σ over steps of the reach Σ_C |C|² / n_r² (the share of
  /// the team a robot can talk to, on average), and the discoveries whose
  /// finder's sub-network held a robot of every type.
  double reach_sum = 0.0;
  std::int64_t discoveries_with_every_type = 0;
};

class World {
 public:
  /// Requires validate(config) to be empty. Robots 0..n₁−1 are TYPE1, then TYPE2, then TYPE3.
  World(const SimConfig& config, std::uint64_t seed);

  /// Sites arrive, robots move, the topology is recomputed, sites are discovered.
  void begin_step(Trace& trace);
  /// Sites past their deadline fail; counts the step.
  void end_step(Trace& trace);

  /// Marks a discovered site completed at the current step (NCT).
  /// False (and nothing changes) unless the site is Discovered and its deadline not passed.
  bool complete_site(int site, Trace& trace);
  /// Marks a discovered site failed at allocation at the current step (NFT,
  /// nft_allocation): an urgent site whose round was candidate absent. False
  /// (and nothing changes) unless the site is Discovered.
  bool fail_at_allocation(int site, Trace& trace);

  [[nodiscard]] std::int64_t now() const { return now_; }
  [[nodiscard]] const SimConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<Robot>& robots() const { return robots_; }
  [[nodiscard]] std::vector<Robot>& robots() { return robots_; }
  [[nodiscard]] const std::vector<model::Point2>& positions() const { return positions_; }
  [[nodiscard]] const std::vector<Site>& sites() const { return sites_; }
  [[nodiscard]] const Topology& topology() const { return topology_; }
  /// The topology of the previous step (before this step's moves); equal to
  /// topology() at the first step.
  [[nodiscard]] const Topology& previous_topology() const { return previous_topology_; }
  /// Sites discovered this step, in discovery order.
  [[nodiscard]] const std::vector<int>& discovered_now() const { return discovered_now_; }
  /// Robots whose sub-network (its member set) changed this step, ascending.
  [[nodiscard]] const std::vector<int>& moved_subnetwork() const { return moved_subnetwork_; }
  [[nodiscard]] const WorldStats& stats() const { return stats_; }
  /// Speed of robot r (its type's).
  [[nodiscard]] double speed(int r) const;

  /// Moves robot r one step toward `target` at its speed; true when it is there.
  bool move_toward(int r, model::Point2 target);

 private:
  void arrive(Trace& trace);
  void explore();
  void update_topology(Trace& trace);
  void discover(Trace& trace);

  SimConfig config_;
  std::uint64_t seed_;
  std::int64_t now_ = 0;
  std::mt19937_64 arrivals_rng_;
  std::vector<std::mt19937_64> motion_rng_;  ///< per robot
  std::vector<Robot> robots_;
  std::vector<model::Point2> positions_;  ///< robot i is at positions_[i], and nowhere else
  std::vector<Site> sites_;
  std::vector<int> open_sites_;  ///< Waiting or Discovered, ascending
  Topology topology_;
  Topology previous_topology_;
  Topology next_topology_;  ///< scratch of update_topology()
  TopologyGrid grid_;       ///< scratch of compute_topology()
  std::vector<int> component_size_;  ///< scratch of update_topology(): robots per label
  std::vector<int> discovered_now_;
  std::vector<int> moved_subnetwork_;
  WorldStats stats_;
};

}  // namespace coba::sim
