#include "coba/sim/comm.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <span>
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

Sections Sections::of(const SimConfig& config) {
  return {config.width, config.height, config.comm.sections[0], config.comm.sections[1]};
}

int Sections::section_of(model::Point2 p) const {
  if (columns == 1 && rows == 1) return 0;
  const auto index = [](double v, double side, int count) {
    const double k = std::floor(v / side * count);
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(count - 1)));
  };
  return index(p.y, height, rows) * columns + index(p.x, width, columns);
}

std::vector<int> Topology::members_of(int r) const {
  std::vector<int> out;
  const int label = component[static_cast<std::size_t>(r)];
  for (std::size_t i = 0; i < component.size(); ++i) {
    if (component[i] == label) out.push_back(static_cast<int>(i));
  }
  return out;
}

void compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, const Sections& sections, Topology& out,
                      TopologyGrid& grid) {
  const int n = static_cast<int>(positions.size());
  out.components = 0;
  out.positions.assign(positions.begin(), positions.end());  // keeps its capacity
  out.section.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) out.section[i] = sections.section_of(positions[i]);
  DisjointSets sets(n);
  const auto heard = [&](int i, int j) {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    return out.section[a] == out.section[b] && hears(positions[a], positions[b], comm);
  };
  const auto unite_if_heard = [&](int i, int j) {
    if (heard(i, j)) sets.unite(i, j);
  };
  if (!(comm.mu2 > 0.0) || !std::isfinite(comm.mu2)) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) unite_if_heard(i, j);
    }
  } else {
    // Cells μ₂/√2 wide: two robots of one cell hear each other (the cell's
    // diagonal is μ₂), and robots that hear each other are at most two cells
    // apart. So each cell is one union, and two nearby cells need one heard
    // pair between them, not every pair.
    // A hair narrower, so that rounding can never put two robots more than μ₂
    // apart in one cell.
    const double side = comm.mu2 / std::sqrt(2.0) * (1.0 - 1e-9);
    grid.key.resize(positions.size());
    grid.order.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const auto cx = static_cast<std::int64_t>(std::floor(positions[i].x / side));
      const auto cy = static_cast<std::int64_t>(std::floor(positions[i].y / side));
      grid.key[i] = {out.section[i], cx, cy};
      grid.order[i] = static_cast<int>(i);
    }
    std::sort(grid.order.begin(), grid.order.end(), [&](int a, int b) {
      return std::pair(grid.key[static_cast<std::size_t>(a)], a) < std::pair(grid.key[static_cast<std::size_t>(b)], b);
    });
    grid.cells.clear();
    grid.start.clear();
    for (std::size_t k = 0; k < grid.order.size(); ++k) {
      const auto& key = grid.key[static_cast<std::size_t>(grid.order[k])];
      if (grid.cells.empty() || grid.cells.back() != key) {
        grid.cells.push_back(key);
        grid.start.push_back(static_cast<int>(k));
      }
    }
    grid.start.push_back(n);
    const auto members = [&](std::size_t c) {
      return std::span<const int>(grid.order.data() + grid.start[c], grid.order.data() + grid.start[c + 1]);
    };
    for (std::size_t c = 0; c < grid.cells.size(); ++c) {
      const std::span<const int> in = members(c);
      for (const int r : in.subspan(1)) sets.unite(in[0], r);
    }
    for (std::size_t c = 0; c < grid.cells.size(); ++c) {
      const TopologyCell here = grid.cells[c];
      for (std::int64_t dy = 0; dy <= 2; ++dy) {
        for (std::int64_t dx = -2; dx <= 2; ++dx) {
          if (dy == 0 && dx <= 0) continue;  // each pair of cells once
          const TopologyCell other{here.section, here.x + dx, here.y + dy};  // no link leaves a section
          const auto found = std::lower_bound(grid.cells.begin(), grid.cells.end(), other);
          if (found == grid.cells.end() || *found != other) continue;
          const std::span<const int> a = members(c), b = members(static_cast<std::size_t>(found - grid.cells.begin()));
          if (sets.find(a[0]) == sets.find(b[0])) continue;
          bool joined = false;
          for (std::size_t i = 0; i < a.size() && !joined; ++i) {
            for (std::size_t j = 0; j < b.size() && !joined; ++j) {
              joined = hears(positions[static_cast<std::size_t>(a[i])], positions[static_cast<std::size_t>(b[j])], comm);
            }
          }
          if (joined) sets.unite(a[0], b[0]);
        }
      }
    }
  }
  out.component.resize(positions.size());
  for (int i = 0; i < n; ++i) {
    out.component[static_cast<std::size_t>(i)] = sets.find(i);
    if (out.component[static_cast<std::size_t>(i)] == i) ++out.components;
  }
}

Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm, const Sections& sections) {
  Topology t;
  TopologyGrid grid;
  compute_topology(positions, comm, sections, t, grid);
  return t;
}

Topology compute_topology(const std::vector<model::Point2>& positions, const CommConfig& comm) {
  return compute_topology(positions, comm, Sections{});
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

std::vector<int> message_path(const Topology& topology, const CommConfig& comm, int from, int to) {
  if (from == to) return {from};
  if (!topology.same_subnetwork(from, to)) return {};
  // Breadth-first from the sender over who hears whom, each robot's
  // neighbours in ascending order, so ties go to lower indices.
  const std::size_t n = topology.positions.size();
  std::vector<int> previous(n, -1);
  std::vector<int> queue{from};
  previous[static_cast<std::size_t>(from)] = from;
  for (std::size_t head = 0; head < queue.size() && previous[static_cast<std::size_t>(to)] < 0; ++head) {
    const auto u = static_cast<std::size_t>(queue[head]);
    for (std::size_t next = 0; next < n; ++next) {
      // One component is one section: a link within it never crosses a border.
      if (previous[next] >= 0 || topology.component[next] != topology.component[u] ||
          !hears(topology.positions[u], topology.positions[next], comm)) {
        continue;
      }
      previous[next] = queue[head];
      queue.push_back(static_cast<int>(next));
    }
  }
  if (previous[static_cast<std::size_t>(to)] < 0) return {};  // not reached: cannot be, labels are of hearing
  std::vector<int> path{to};
  for (int at = to; at != from; at = previous[static_cast<std::size_t>(at)]) path.push_back(previous[static_cast<std::size_t>(at)]);
  std::reverse(path.begin(), path.end());
  return path;
}

double delivery_probability(const Topology& topology, const std::vector<model::Point2>& positions, int from, int to, const CommConfig& comm) {
  const std::vector<int> path = message_path(topology, comm, from, to);
  if (path.empty()) return 0.0;
  // Hop by hop from the receiver back, the order the product was always
  // taken in (a floating-point product depends on it).
  double p = 1.0;
  for (std::size_t k = path.size() - 1; k > 0; --k) {
    const auto at = static_cast<std::size_t>(path[k]), before = static_cast<std::size_t>(path[k - 1]);
    p *= 1.0 - packet_loss(model::distance(positions[at], positions[before]), comm);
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
