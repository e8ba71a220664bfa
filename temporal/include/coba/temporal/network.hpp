// Qualitative constraint networks over intervals and points.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coba/temporal/algebra.hpp"
#include "coba/temporal/relation.hpp"

namespace coba::temporal {

/// A QCN: a relation for every ordered pair of variables.
/// Invariants: relations.size() == n*n with n = sorts.size();
///   relations[i*n+j] == converse(relations[j*n+i]) for the pair's sorts;
///   relations[i*n+i] == identity(sorts[i]); every relation fits its sort pair.
struct Network {
  std::string name;
  std::vector<Sort> sorts;
  std::vector<Relation> relations;

  [[nodiscard]] int size() const { return static_cast<int>(sorts.size()); }
  [[nodiscard]] Relation at(int i, int j) const {
    return relations[static_cast<std::size_t>(i) * sorts.size() + static_cast<std::size_t>(j)];
  }
  [[nodiscard]] SortPair pair(int i, int j) const {
    return {sorts[static_cast<std::size_t>(i)], sorts[static_cast<std::size_t>(j)]};
  }
  [[nodiscard]] bool all_intervals() const;
};

/// One constraint of a network as written: R_ij ← R_ij ∩ relation.
struct Constraint {
  int i = 0;
  int j = 0;
  Relation relation;
};

/// A network as files hold it: its variables and its constraints in input
/// order. n² relations are made only by make_dense, so many large networks
/// can be held (read, validated) in space linear in their size.
/// Invariants: for every constraint 0 <= i, j < sorts.size(), i != j, and its
///   relation fits the sort pair (sorts[i], sorts[j]); a pair may repeat.
struct ConstraintList {
  std::string name;
  std::vector<Sort> sorts;
  std::vector<Constraint> constraints;

  [[nodiscard]] int size() const { return static_cast<int>(sorts.size()); }
  [[nodiscard]] SortPair pair(int i, int j) const {
    return {sorts[static_cast<std::size_t>(i)], sorts[static_cast<std::size_t>(j)]};
  }
};

/// A network of the given sorts with every pair universal.
[[nodiscard]] Network make_network(std::vector<Sort> sorts, std::string name = {});
/// Makes `out` the network of the given sorts with every pair universal,
/// reusing its storage: no fresh memory for a network no larger than the
/// last (fresh pages cost more than the path consistency of a sparse n = 1000 network).
void reset_network(Network& out, std::vector<Sort> sorts, std::string name = {});
/// The dense form of `list` in `out` (storage reused, as reset_network):
/// every pair universal, then each constraint intersected in order.
void make_dense(const ConstraintList& list, Network& out);
[[nodiscard]] Network make_dense(const ConstraintList& list);
/// A network of n intervals with every pair universal.
[[nodiscard]] Network make_interval_network(int n, std::string name = {});

/// R_ij ← R_ij ∩ rel and R_ji ← R_ji ∩ rel˘ (requires i != j).
/// Returns false when the relation became empty.
bool constrain(Network& net, int i, int j, Relation rel);

/// R_ij ← rel and R_ji ← rel˘ (i != j).
void assign(Network& net, int i, int j, Relation rel);

/// Number of pairs i < j whose relation is not universal.
[[nodiscard]] std::size_t constrained_pairs(const Network& net);

/// Empty string when the invariants hold; else what is wrong.
[[nodiscard]] std::string check_invariants(const Network& net);

}  // namespace coba::temporal
