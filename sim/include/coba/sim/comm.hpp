// The lossy communication model (paper §5.1; docs/sim.md): packet loss grows
// with distance as the Gaussian CDF of the communication reliability factor
// (μ₂, σ₂²); who hears whom; sub-networks as the connected components of
// hearing; delivery of one message along the sub-network's shortest hop path.
#pragma once

#include <cstdint>
#include <random>
#include <utility>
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

/// The arena cut into a grid of sections that no link crosses
/// (CommConfig::sections; docs/sim.md, reading C1). Invariants: columns,
/// rows >= 1; width, height > 0 unless the grid is 1 × 1 (one section: the
/// arena's size is then irrelevant).
struct Sections {
  double width = 0.0;
  double height = 0.0;
  int columns = 1;
  int rows = 1;
  /// The arena of `config` cut as its communication.sections say.
  [[nodiscard]] static Sections of(const SimConfig& config);
  /// The section a point lies in, row-major from the origin's corner; a
  /// point on a border belongs to the section above or right of it, a point
  /// outside the arena to the nearest section.
  [[nodiscard]] int section_of(model::Point2 p) const;
};

/// The sub-networks of one step: the connected components of who hears whom
/// (hears(), within one section) at the robots' positions then. Invariants:
/// component[i] is the smallest robot index of i's connected component (so
/// labels are canonical); components == number of distinct labels;
/// positions.size() == component.size() == section.size(); robots of one
/// component share their section.
struct Topology {
  std::vector<int> component;
  std::vector<model::Point2> positions;  ///< where the robots were: who heard whom is decided here
  std::vector<int> section;              ///< of each robot at `positions`
  int components = 0;
  [[nodiscard]] bool same_subnetwork(int a, int b) const { return component[static_cast<std::size_t>(a)] == component[static_cast<std::size_t>(b)]; }
  /// The members of robot r's sub-network, ascending (r included).
  [[nodiscard]] std::vector<int> members_of(int r) const;
};

/// A cell of the grid compute_topology() buckets robots in: a section and a
/// square μ₂/√2 wide (a cell never spans two sections).
struct TopologyCell {
  int section = 0;
  std::int64_t x = 0;
  std::int64_t y = 0;
  friend auto operator<=>(const TopologyCell&, const TopologyCell&) = default;
};

/// The buffers compute_topology() reuses from step to step: robots by cell.
/// No invariant between calls.
struct TopologyGrid {
  std::vector<TopologyCell> key;    ///< robot → its cell
  std::vector<int> order;           ///< robots by cell, then index
  std::vector<TopologyCell> cells;  ///< the occupied cells, sorted
  std::vector<int> start;           ///< cell c holds order[start[c] .. start[c+1])
};

/// Union-find through a grid of cells μ₂/√2 wide within each section: a
/// cell's robots are one union, and two cells of one section at most two
/// apart are joined by the first pair found that hears each other: far fewer
/// distance tests than every pair when robots crowd (Table 1: ~56 neighbours
/// a robot). `out` is overwritten.
void compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, const Sections& sections, Topology& out,
                      TopologyGrid& grid);
/// One section: robots hear each other wherever they are.
[[nodiscard]] Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm);
[[nodiscard]] Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, const Sections& sections);

/// The robots (ascending) whose sub-network is not the same set of robots in
/// `after` as in `before` (both of the same team): O(n log n).
[[nodiscard]] std::vector<int> robots_whose_subnetwork_changed(const Topology& before, const Topology& after);

/// The hops a message from `from` to `to` takes: the robots of the shortest
/// hop path among who heard whom at the topology's positions (breadth-first,
/// each robot's neighbours in ascending index, so ties go to lower indices),
/// `from` first and `to` last; {from} when from == to; empty across
/// sub-networks.
[[nodiscard]] std::vector<int> message_path(const Topology& topology, const CommConfig& comm, int from, int to);

/// The probability that a message from `from` reaches `to`: the product of
/// 1 − loss over the hops of the shortest hop path in the sub-network (ties to
/// the lower index), each hop one independent packet; 0 across sub-networks,
/// 1 to oneself. The path is searched only here, when a message needs it,
/// among who heard whom when the topology was computed (its positions);
/// each hop's loss is at `positions` (where the robots are now).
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
