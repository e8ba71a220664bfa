// Nogoods the search learns at its restarts (internal to coba::temporal).
//
// Lecoutre et al.'s nld-nogoods (2007), for k-way splits: when the search
// restarts, its path is splits F_1 … F_d, each on its current piece c_l, and
// the pieces split F_k tried before c_k were refuted. So every solution that
// has R_{F_l} ⊆ c_l for all l < k avoids those pieces on F_k: if its basic
// relation on F_k were in a refuted piece it would solve that branch. One
// nogood per frame records this; later descents apply it as soon as its
// conditions hold, so a restart never searches a refuted subtree again.
//
// A nogood watches one condition that does not hold (the last decision, when
// it is added); only a change of that edge's label can complete it. Labels
// only narrow between backtracks, and a backtrack undoes a whole search node,
// so the watched condition is always the last to have come to hold: one watch
// is enough, and backtracking needs no undo here.
#pragma once

#include <cstdint>
#include <vector>

#include "coba/temporal/network.hpp"

namespace coba::temporal::detail {

struct NogoodCondition {
  int i = 0, j = 0;  ///< i < j
  Relation within;   ///< holds when R_ij ⊆ within
};

/// R_ij ← R_ij ∩ allowed, implied once a nogood's conditions hold.
struct NogoodConsequence {
  int i = 0, j = 0;  ///< i < j
  Relation allowed;
  int lemma = 0, depth = 0;  ///< its name in a proof: the restart that learnt it, the split's depth
};

/// A nogood as the search learns it, before it is stored.
struct LearntNogood {
  std::vector<NogoodCondition> conditions;  ///< empty: it holds at the root
  NogoodConsequence consequence;
};

class NogoodStore {
 public:
  explicit NogoodStore(int variables);

  /// Adds "conditions ⇒ consequence" (conditions non-empty), at a state no
  /// backtrack undoes (the search's root). Returns true when
  /// the conditions all hold in `net` already; the caller then applies the
  /// consequence itself (it stays stored, watching its last condition).
  bool add(std::vector<NogoodCondition> conditions, NogoodConsequence consequence, const Network& net);

  /// The label of (a, b) narrowed (either order): appends the consequences of
  /// the nogoods this completed to `fired`.
  void on_change(int a, int b, const Network& net, std::vector<NogoodConsequence>& fired);

  [[nodiscard]] std::size_t size() const { return nogoods_.size(); }
  /// Conditions stored over all nogoods (the store's memory, in entries).
  [[nodiscard]] std::size_t conditions() const { return condition_count_; }

 private:
  struct Nogood {
    std::vector<NogoodCondition> conditions;
    NogoodConsequence consequence;
    std::uint32_t watched = 0;  ///< index into conditions
  };
  [[nodiscard]] std::size_t key(int a, int b) const {
    return a < b ? static_cast<std::size_t>(a) * n_ + static_cast<std::size_t>(b)
                 : static_cast<std::size_t>(b) * n_ + static_cast<std::size_t>(a);
  }
  [[nodiscard]] static bool holds(const NogoodCondition& c, const Network& net) {
    return c.within.contains(net.at(c.i, c.j));
  }

  std::size_t n_;
  std::vector<Nogood> nogoods_;
  std::vector<std::vector<std::uint32_t>> watches_;  ///< per edge key: nogoods watching it
  std::size_t condition_count_ = 0;
};

}  // namespace coba::temporal::detail
