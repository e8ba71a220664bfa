// The lossy communication model (paper §5.1; docs/sim.md): packet loss grows
// with distance as the Gaussian CDF of the communication reliability factor
// (μ₂, σ₂²); who hears whom; sub-networks as the connected components of
// hearing; delivery of one message along the sub-network's shortest hop path.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "coba/model/indexed.hpp"
#include "coba/sim/config.hpp"

namespace coba::sim {

/// Probability that one packet sent over distance d is lost:
/// Φ((d − μ₂)/σ₂), the chance that a packet's reach, distributed N(μ₂, σ₂²),
/// falls short of d. Increasing in d, 1/2 at d = μ₂.
[[nodiscard]] double packet_loss(double distance, const CommConfig& comm);

/// Two robots hear each other when a packet between them is more likely to
/// arrive than not: distance <= μ₂ (loss <= 1/2). Symmetric by construction.
[[nodiscard]] bool hears(model::Point2 a, model::Point2 b, const CommConfig& comm);

/// Who hears whom at one step and the sub-networks it makes.
/// Invariants: neighbours[i] ascending, i ∉ neighbours[i], j ∈ neighbours[i] ⇔
/// i ∈ neighbours[j]; component[i] is the smallest robot index of i's
/// connected component (so labels are canonical); components == number of
/// distinct labels.
struct Topology {
  std::vector<std::vector<int>> neighbours;
  std::vector<int> component;
  int components = 0;
  [[nodiscard]] bool same_subnetwork(int a, int b) const { return component[static_cast<std::size_t>(a)] == component[static_cast<std::size_t>(b)]; }
  /// The members of robot r's sub-network, ascending (r included).
  [[nodiscard]] std::vector<int> members_of(int r) const;
};

/// Union-find over every hearing pair. `out` is overwritten, its lists'
/// capacity kept (a step allocates nothing).
void compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, Topology& out);
[[nodiscard]] Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm);

/// The robots (ascending) whose sub-network is not the same set of robots in
/// `after` as in `before` (both of the same team): O(n log n).
[[nodiscard]] std::vector<int> robots_whose_subnetwork_changed(const Topology& before, const Topology& after);

/// The probability that a message from `from` reaches `to`: the product of
/// 1 − loss over the hops of the shortest hop path in the sub-network (ties to
/// the lower index), each hop one independent packet; 0 across sub-networks,
/// 1 to oneself.
[[nodiscard]] double delivery_probability(const Topology& topology, const std::vector<model::Point2>& positions, int from, int to,
                                          const CommConfig& comm);

/// Counts of messages, printed `name: value`.
struct CommStats {
  std::int64_t sent = 0;
  std::int64_t delivered = 0;
  std::int64_t lost = 0;
};

/// Sends one message: draws from the sender's own stream whether it arrives.
[[nodiscard]] bool deliver(const Topology& topology, const std::vector<model::Point2>& positions, int from, int to, const CommConfig& comm,
                           std::mt19937_64& rng, CommStats& stats);

}  // namespace coba::sim
