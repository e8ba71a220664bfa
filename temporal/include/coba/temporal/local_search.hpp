// Min-conflicts local search for a realisation: a fast way to find endpoints
// for networks with room to spare (planted or under-constrained ones). It can
// only ever say "found": solve() keeps the complete search for everything else,
// and every realisation it returns is checked against the network.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::temporal {

/// Min-conflicts over endpoint orders: repeatedly takes a violated pair and
/// re-places one endpoint of one of its variables (at, just before or just
/// after a neighbour's endpoint) where the least weight of its constraints
/// breaks, with a little random walk. With `breakout`, every constraint
/// weighs 1 at first and a violated one gains 1 whenever its variable has no
/// improving move (Morris's breakout method); without, each weighs 1 always.
/// run() continues where the last call stopped (weights included).
class LocalSearch {
 public:
  /// Works on the non-universal relations of `net` (which must outlive it).
  explicit LocalSearch(const Network& net, std::uint64_t seed = 1, double noise = 0.05, bool breakout = true);
  ~LocalSearch();
  LocalSearch(const LocalSearch&) = delete;
  LocalSearch& operator=(const LocalSearch&) = delete;

  /// Makes up to `moves` more moves, for at most `seconds` (0: no limit),
  /// and stops early once `*stop` is true (checked every few hundred moves,
  /// so another thread can end it); true once every relation holds.
  bool run(std::uint64_t moves, double seconds = 0.0, const std::atomic<bool>* stop = nullptr);
  /// Integer endpoints satisfying every relation; valid after run() returned true.
  [[nodiscard]] std::vector<Endpoints> solution() const;
  [[nodiscard]] std::uint64_t moves() const;
  /// Number of constrained pairs i < j.
  [[nodiscard]] std::size_t pairs() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coba::temporal
