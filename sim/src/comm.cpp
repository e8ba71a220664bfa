#include "coba/sim/comm.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "coba/sim/random.hpp"

namespace coba::sim {
namespace {

/// Disjoint sets with path halving and union by smaller root index, so that
/// each root is its set's smallest element.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(n)) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      int& p = parent_[static_cast<std::size_t>(x)];
      p = parent_[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent_[static_cast<std::size_t>(b)] = a;
    else parent_[static_cast<std::size_t>(a)] = b;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace

double packet_loss(double distance, const CommConfig& comm) {
  const double z = (distance - comm.mu2) / std::sqrt(comm.sigma2_squared);
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

bool hears(model::Point2 a, model::Point2 b, const CommConfig& comm) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy <= comm.mu2 * comm.mu2;
}

std::vector<int> Topology::members_of(int r) const {
  std::vector<int> out;
  const int label = component[static_cast<std::size_t>(r)];
  for (std::size_t i = 0; i < component.size(); ++i) {
    if (component[i] == label) out.push_back(static_cast<int>(i));
  }
  return out;
}

void compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, Topology& out) {
  const int n = static_cast<int>(positions.size());
  out.neighbours.resize(positions.size());
  for (std::vector<int>& list : out.neighbours) list.clear();  // keeps their capacity: no allocation per step
  out.components = 0;
  DisjointSets sets(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!hears(positions[static_cast<std::size_t>(i)], positions[static_cast<std::size_t>(j)], comm)) continue;
      out.neighbours[static_cast<std::size_t>(i)].push_back(j);
      out.neighbours[static_cast<std::size_t>(j)].push_back(i);
      sets.unite(i, j);
    }
  }
  // Robot j receives its smaller neighbours (as the outer loop reaches them)
  // before its larger ones: every list ascends.
  out.component.resize(positions.size());
  for (int i = 0; i < n; ++i) {
    out.component[static_cast<std::size_t>(i)] = sets.find(i);
    if (out.component[static_cast<std::size_t>(i)] == i) ++out.components;
  }
}

Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm) {
  Topology t;
  compute_topology(positions, comm, t);
  return t;
}

std::vector<int> robots_whose_subnetwork_changed(const Topology& before, const Topology& after) {
  std::vector<int> changed;
  if (before.component == after.component) return changed;  // canonical labels: the same partition
  const std::size_t n = after.component.size();
  // Robot r keeps its sub-network iff the robots sharing its old label and
  // its new one are all of its old sub-network and all of its new one.
  std::vector<int> old_size(n, 0), new_size(n, 0);
  std::map<std::pair<int, int>, int> both;
  for (std::size_t r = 0; r < n; ++r) {
    ++old_size[static_cast<std::size_t>(before.component[r])];
    ++new_size[static_cast<std::size_t>(after.component[r])];
    ++both[{before.component[r], after.component[r]}];
  }
  for (std::size_t r = 0; r < n; ++r) {
    const int shared = both[{before.component[r], after.component[r]}];
    if (shared != old_size[static_cast<std::size_t>(before.component[r])] || shared != new_size[static_cast<std::size_t>(after.component[r])]) {
      changed.push_back(static_cast<int>(r));
    }
  }
  return changed;
}

double delivery_probability(const Topology& topology, const std::vector<model::Point2>& positions, int from, int to, const CommConfig& comm) {
  if (from == to) return 1.0;
  if (!topology.same_subnetwork(from, to)) return 0.0;
  // Breadth-first from the sender; neighbours ascend, so ties go to lower indices.
  std::vector<int> previous(positions.size(), -1);
  std::vector<int> queue{from};
  previous[static_cast<std::size_t>(from)] = from;
  for (std::size_t head = 0; head < queue.size() && previous[static_cast<std::size_t>(to)] < 0; ++head) {
    for (const int next : topology.neighbours[static_cast<std::size_t>(queue[head])]) {
      if (previous[static_cast<std::size_t>(next)] >= 0) continue;
      previous[static_cast<std::size_t>(next)] = queue[head];
      queue.push_back(next);
    }
  }
  double p = 1.0;
  for (int at = to; at != from; at = previous[static_cast<std::size_t>(at)]) {
    p *= 1.0 - packet_loss(model::distance(positions[static_cast<std::size_t>(at)], positions[static_cast<std::size_t>(previous[static_cast<std::size_t>(at)])]), comm);
  }
  return p;
}

bool deliver(const Topology& topology, const std::vector<model::Point2>& positions, int from, int to, const CommConfig& comm,
             std::mt19937_64& rng, CommStats& stats) {
  ++stats.sent;
  // Always one draw per message, delivered or not, so the stream's position
  // depends only on how many messages the sender sent.
  const bool ok = bernoulli(rng, delivery_probability(topology, positions, from, to, comm));
  ++(ok ? stats.delivered : stats.lost);
  return ok;
}

}  // namespace coba::sim
