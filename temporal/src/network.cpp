#include "coba/temporal/network.hpp"

#include <algorithm>

namespace coba::temporal {

bool Network::all_intervals() const {
  return std::all_of(sorts.begin(), sorts.end(), [](Sort s) { return s == Sort::Interval; });
}

void reset_network(Network& out, std::vector<Sort> sorts, std::string name) {
  out.name = std::move(name);
  out.sorts = std::move(sorts);
  const auto n = out.sorts.size();
  out.relations.assign(n * n, allen::kUniversal);
  const bool all_intervals = out.all_intervals();
  for (std::size_t i = 0; i < n; ++i) {
    if (!all_intervals) {
      for (std::size_t j = 0; j < n; ++j) {
        out.relations[i * n + j] = Relation::universal(out.pair(static_cast<int>(i), static_cast<int>(j)));
      }
    }
    out.relations[i * n + i] = Algebra::identity(out.sorts[i]);
  }
}

Network make_network(std::vector<Sort> sorts, std::string name) {
  Network net;
  reset_network(net, std::move(sorts), std::move(name));
  return net;
}

void make_dense(const ConstraintList& list, Network& out) {
  reset_network(out, list.sorts, list.name);
  for (const Constraint& c : list.constraints) constrain(out, c.i, c.j, c.relation);
}

Network make_dense(const ConstraintList& list) {
  Network net;
  make_dense(list, net);
  return net;
}

Network make_interval_network(int n, std::string name) {
  return make_network(std::vector<Sort>(static_cast<std::size_t>(n), Sort::Interval), std::move(name));
}

bool constrain(Network& net, int i, int j, Relation rel) {
  const auto n = static_cast<std::size_t>(net.size());
  const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
  net.relations[ui * n + uj] &= rel;
  net.relations[uj * n + ui] &= algebra().converse(rel, net.pair(i, j));
  return !net.relations[ui * n + uj].empty();
}

void assign(Network& net, int i, int j, Relation rel) {
  const auto n = static_cast<std::size_t>(net.size());
  const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
  net.relations[ui * n + uj] = rel;
  net.relations[uj * n + ui] = algebra().converse(rel, net.pair(i, j));
}

std::size_t constrained_pairs(const Network& net) {
  std::size_t count = 0;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      if (net.at(i, j) != Relation::universal(net.pair(i, j))) ++count;
    }
  }
  return count;
}

std::string check_invariants(const Network& net) {
  const int n = net.size();
  if (net.relations.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n)) {
    return "relation matrix is not n*n";
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Relation r = net.at(i, j);
      if (!Relation::universal(net.pair(i, j)).contains(r)) {
        return "relation " + std::to_string(i) + "," + std::to_string(j) + " has bits outside its sort pair";
      }
      if (i == j && r != Algebra::identity(net.sorts[static_cast<std::size_t>(i)])) {
        return "relation of variable " + std::to_string(i) + " with itself is not the identity";
      }
      if (i != j && net.at(j, i) != algebra().converse(r, net.pair(i, j))) {
        return "relation " + std::to_string(j) + "," + std::to_string(i) + " is not the converse of " +
               std::to_string(i) + "," + std::to_string(j);
      }
    }
  }
  return {};
}

}  // namespace coba::temporal
