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

/// A network of the given sorts with every pair universal.
[[nodiscard]] Network make_network(std::vector<Sort> sorts, std::string name = {});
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
