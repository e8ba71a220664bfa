// Simple temporal networks: difference constraints t_to - t_from <= bound
// (or < bound), decided by negative-cycle detection (Bellman-Ford).
#pragma once

#include <cstddef>
#include <vector>

namespace coba::temporal {

/// t_to - t_from <= bound, or < bound when strict.
struct DifferenceConstraint {
  int from = 0;
  int to = 0;
  double bound = 0.0;
  bool strict = false;
};

/// Node 0 is the origin, fixed at time 0; every node is at or after it.
/// Invariant: every constraint's nodes are in [0, nodes).
struct Stn {
  int nodes = 1;
  std::vector<DifferenceConstraint> constraints;
};

/// Invariants: consistent ⇒ times.size() == nodes, times[0] == 0, every
/// constraint holds (strict ones with a gap of at least `gap`);
/// !consistent ⇒ negative_cycle lists constraint indices forming a cycle
/// whose bounds sum below zero (or to zero through a strict constraint); an
/// index k >= constraints.size() is the implicit "node k - size + 1 >= origin".
struct StnResult {
  bool consistent = false;
  std::vector<double> times;
  std::vector<std::size_t> negative_cycle;
  double gap = 0.0;  ///< the separation used for strict constraints
};

/// The earliest schedule. Strict constraints are solved with an infinitesimal
/// separation first, which is then made concrete: the largest power of two
/// up to `max_gap` that keeps every constraint satisfied (a power of two keeps
/// the times exact for integer bounds).
[[nodiscard]] StnResult solve_stn(const Stn& stn, double max_gap = 1.0);

}  // namespace coba::temporal
