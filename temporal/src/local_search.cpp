#include "coba/temporal/local_search.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <chrono>
#include <numeric>

#include "coba/temporal/random.hpp"

namespace coba::temporal {
namespace {

// Endpoints live on multiples of kSpacing after a renumbering, so that "just
// before" and "just after" an existing endpoint (value ± 1) are free integers
// for many moves; renumbering every kRenumberEvery moves keeps it so.
constexpr std::int64_t kSpacing = std::int64_t{1} << 20;
constexpr std::uint64_t kRenumberEvery = 256;

}  // namespace

class LocalSearch::Impl {
 public:
  Impl(const Network& net, std::uint64_t seed, double noise, bool breakout)
      : net_(net), n_(net.size()), rng_(seed), noise_(noise), adj_(static_cast<std::size_t>(n_)), breakout_(breakout) {
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        if (i != j && net.at(i, j) != Relation::universal(net.pair(i, j))) adj_[static_cast<std::size_t>(i)].push_back(j);
      }
    }
    for (int i = 0; i < n_; ++i) {
      for (const int j : adj_[static_cast<std::size_t>(i)]) {
        if (i < j) edges_.emplace_back(i, j);
      }
    }
    where_.assign(edges_.size(), kNone);
    weight_.assign(edges_.size(), 1);
    adj_edge_.resize(static_cast<std::size_t>(n_));
    adj_label_.resize(static_cast<std::size_t>(n_));
    adj_table_.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      for (const int j : adj_[ui]) {
        adj_edge_[ui].push_back(edge_index(i, j));
        adj_label_[ui].push_back(net.at(i, j));
        adj_table_[ui].push_back(static_cast<std::uint8_t>(net.pair(i, j).index()));
      }
    }
    // Start from a random order of 2n endpoints.
    ends_.resize(static_cast<std::size_t>(n_));
    for (int v = 0; v < n_; ++v) {
      const auto a = static_cast<std::int64_t>(rng_.below(static_cast<std::uint64_t>(4 * n_ + 4)));
      const auto b = static_cast<std::int64_t>(rng_.below(static_cast<std::uint64_t>(4 * n_ + 4)));
      ends_[static_cast<std::size_t>(v)] = point(v) ? Endpoints{a, a} : Endpoints{std::min(a, b), std::max(a, b) + 1};
    }
    renumber();
    for (std::size_t e = 0; e < edges_.size(); ++e) refresh(e);
  }

  bool run(std::uint64_t budget, double seconds, const std::atomic<bool>* stop) {
    const auto start = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < budget && !violated_.empty(); ++k) {
      const auto [i, j] = edges_[violated_[rng_.below(violated_.size())]];
      move(rng_.chance(0.5) ? i : j);
      if (++moves_ % kRenumberEvery == 0) {
        renumber();
        if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
        if (seconds > 0.0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= seconds) break;
      }
    }
    return violated_.empty();
  }

  [[nodiscard]] std::vector<Endpoints> solution() {
    renumber();
    std::vector<Endpoints> out = ends_;
    for (Endpoints& e : out) e = {e.lo / kSpacing, e.hi / kSpacing};
    return out;
  }

  [[nodiscard]] std::uint64_t moves() const { return moves_; }
  [[nodiscard]] std::size_t pairs() const { return edges_.size(); }

 private:
  static constexpr std::size_t kNone = ~std::size_t{0};

  [[nodiscard]] bool point(int v) const { return net_.sorts[static_cast<std::size_t>(v)] == Sort::Point; }

  [[nodiscard]] bool holds(int u, Endpoints eu, int v, Endpoints ev) const {
    const int b = basic_between(net_.pair(u, v), eu, ev);
    return b >= 0 && net_.at(u, v).has(b);
  }

  // Weight of v's constraints that ev breaks.
  std::int64_t conflicts(int v, Endpoints ev) const {
    std::int64_t c = 0;
    const auto& adj = adj_[static_cast<std::size_t>(v)];
    const auto& ids = adj_edge_[static_cast<std::size_t>(v)];
    for (std::size_t k = 0; k < adj.size(); ++k) {
      c += holds(v, ev, adj[k], ends_[static_cast<std::size_t>(adj[k])]) ? 0 : weight_[ids[k]];
    }
    return c;
  }

  // Keeps violated_ (an indexable set of edge ids) in step with edge e.
  void refresh(std::size_t e) {
    const auto [i, j] = edges_[e];
    const bool bad = !holds(i, ends_[static_cast<std::size_t>(i)], j, ends_[static_cast<std::size_t>(j)]);
    if (bad && where_[e] == kNone) {
      where_[e] = violated_.size();
      violated_.push_back(e);
    } else if (!bad && where_[e] != kNone) {
      const std::size_t last = violated_.back();
      violated_[where_[e]] = last;
      where_[last] = where_[e];
      violated_.pop_back();
      where_[e] = kNone;
    }
  }

  // Re-places one endpoint of v (or the point v) where it breaks the fewest of
  // its constraints. Only the order against the neighbours' endpoints
  // matters, so the candidates are each neighbour endpoint and each gap
  // between two (sorted); for one neighbour the relation is constant on each
  // of the five zones its endpoints cut (a table look-up, zone_basic_), so
  // all candidates are scored in one sweep over a difference array.
  void move(int v) {
    const auto uv = static_cast<std::size_t>(v);
    const auto& adj = adj_[uv];
    if (adj.empty()) return;
    // Neighbour endpoints sorted with their owners, so that each one's
    // candidate index is known without searching.
    tagged_.clear();
    for (std::size_t nb = 0; nb < adj.size(); ++nb) {
      const Endpoints eu = ends_[static_cast<std::size_t>(adj[nb])];
      tagged_.emplace_back(eu.lo, 2 * nb);
      tagged_.emplace_back(eu.hi, 2 * nb + 1);
    }
    std::sort(tagged_.begin(), tagged_.end());
    candidates_.clear();
    position_.resize(tagged_.size());
    std::int64_t previous = std::numeric_limits<std::int64_t>::min();
    for (const auto& [x, tag] : tagged_) {
      if (x != previous) {
        if (x - 1 > previous) candidates_.push_back(x - 1);
        candidates_.push_back(x);
        previous = x;
      }
      position_[tag] = candidates_.size() - 1;
    }
    candidates_.push_back(previous + 1);
    const std::size_t count = candidates_.size();

    const Endpoints now = ends_[uv];
    const bool is_point = point(v);
    Endpoints chosen = now;
    const std::int64_t current = conflicts(v, now);
    std::int64_t best = current;
    int ties = 1;
    for (int side = 0; side < (is_point ? 1 : 2); ++side) {
      // Valid candidates: a prefix (moving x- below x+) or a suffix (x+ above x-).
      const std::size_t first = (is_point || side == 0) ? 0 : static_cast<std::size_t>(
          std::upper_bound(candidates_.begin(), candidates_.end(), now.lo) - candidates_.begin());
      const std::size_t last = (is_point || side == 1) ? count : static_cast<std::size_t>(
          std::lower_bound(candidates_.begin(), candidates_.end(), now.hi) - candidates_.begin());
      if (first >= last) continue;
      auto option = [&](std::int64_t c) {
        return is_point ? Endpoints{c, c} : (side == 0 ? Endpoints{c, now.hi} : Endpoints{now.lo, c});
      };
      if (rng_.chance(noise_)) {
        chosen = option(candidates_[first + rng_.below(last - first)]);
        best = -1;  // a random-walk step: taken whatever it scores
        break;
      }
      const std::int64_t fixed = side == 0 ? now.hi : now.lo;  // the endpoint that stays (a point: unused)
      diff_.assign(count + 1, 0);
      for (std::size_t nb = 0; nb < adj.size(); ++nb) {
        const Endpoints eu = ends_[static_cast<std::size_t>(adj[nb])];
        const std::size_t a = position_[2 * nb], b = position_[2 * nb + 1];
        const bool u_point = a == b;
        const auto& basics = zone_basic_[static_cast<std::size_t>(adj_table_[uv][nb])][static_cast<std::size_t>(side)]
                                        [static_cast<std::size_t>(is_point ? 0 : zone_of(fixed, eu))];
        const Relation label = adj_label_[uv][nb];
        const std::int64_t w = weight_[adj_edge_[uv][nb]];
        // Zones: before u-, at u-, between, at u+, after u+ (three for a point u).
        const std::array<std::size_t, 6> bounds =
            u_point ? std::array<std::size_t, 6>{0, a, a + 1, count, count, count}
                    : std::array<std::size_t, 6>{0, a, a + 1, b, b + 1, count};
        for (std::size_t zone = 0; zone < (u_point ? 3U : 5U); ++zone) {
          const std::size_t from = std::max(bounds[zone], first), to = std::min(bounds[zone + 1], last);
          if (from >= to) continue;
          const int basic = basics[zone];
          if (basic < 0 || !label.has(basic)) {
            diff_[from] += w;
            diff_[to] -= w;
          }
        }
      }
      std::int64_t running = 0;
      for (std::size_t k = 0; k < last; ++k) {
        running += diff_[k];
        if (k < first) continue;
        if (running < best) {
          best = running;
          chosen = option(candidates_[k]);
          ties = 1;
        } else if (running == best && rng_.below(static_cast<std::uint64_t>(++ties)) == 0) {
          chosen = option(candidates_[k]);
        }
      }
    }
    if (breakout_ && best >= current && best >= 0) {
      // No move of v improves (not a random-walk step): its violated
      // constraints weigh more from now on (Morris's breakout), so the search
      // is pushed out of the minimum instead of circling in it. Without
      // weights it stalls on tight networks (an A(300, 9.5, 6.5) network:
      // not realised in 1.2M moves without, in 0.36M with them).
      for (const std::size_t e : adj_edge_[uv]) {
        if (where_[e] != kNone) ++weight_[e];
      }
    }
    if (chosen.lo == now.lo && chosen.hi == now.hi) return;
    ends_[uv] = chosen;
    for (const std::size_t e : adj_edge_[uv]) refresh(e);
  }

  // Where x lies against u's endpoints: 0 before, 1 at u-, 2 between, 3 at
  // u+, 4 after (a point u: 0, 1, 2).
  static int zone_of(std::int64_t x, Endpoints eu) {
    if (x < eu.lo) return 0;
    if (x == eu.lo) return 1;
    if (eu.lo == eu.hi) return 2;
    if (x < eu.hi) return 2;
    return x == eu.hi ? 3 : 4;
  }

  // zone_basic_[pair][side][fixed zone][moving zone]: the basic relation of
  // v to u when v's moving endpoint (side 0: v-, side 1: v+; a point v: side
  // 0, fixed zone 0) lies in one zone of u and its other endpoint in
  // another, from basic_between on representative endpoints; -1 where the
  // zones leave v no valid endpoints.
  using ZoneTable = std::array<std::array<std::array<std::array<std::int8_t, 5>, 5>, 2>, 4>;
  static ZoneTable derive_zone_table() {
    ZoneTable table{};
    for (int p = 0; p < 4; ++p) {
      const SortPair pair{static_cast<Sort>(p / 2), static_cast<Sort>(p % 2)};
      const bool v_point = pair.x == Sort::Point, u_point = pair.y == Sort::Point;
      const Endpoints eu = u_point ? Endpoints{20, 20} : Endpoints{20, 40};
      const int zones = u_point ? 3 : 5;
      // A representative coordinate of each zone; `bias` separates two
      // coordinates in the same open zone.
      auto at = [&](int zone, int bias) -> std::int64_t {
        const std::array<std::int64_t, 5> rep = u_point ? std::array<std::int64_t, 5>{10, 20, 30, 0, 0}
                                                        : std::array<std::int64_t, 5>{10, 20, 30, 40, 50};
        return rep[static_cast<std::size_t>(zone)] + (zone % 2 == 0 ? bias : 0);
      };
      for (int side = 0; side < 2; ++side) {
        for (int f = 0; f < 5; ++f) {
          for (int z = 0; z < 5; ++z) {
            std::int8_t basic = -1;
            if (z < zones && f < zones) {
              Endpoints ev{};
              if (v_point) {
                ev = {at(z, 0), at(z, 0)};
              } else if (side == 0) {
                ev = {at(z, -1), at(f, 1)};
              } else {
                ev = {at(f, -1), at(z, 1)};
              }
              basic = static_cast<std::int8_t>(basic_between(pair, ev, eu));
            }
            table[static_cast<std::size_t>(p)][static_cast<std::size_t>(side)][static_cast<std::size_t>(f)]
                 [static_cast<std::size_t>(z)] = basic;
          }
        }
      }
    }
    return table;
  }

  std::size_t edge_index(int a, int b) {
    if (a > b) std::swap(a, b);
    const auto it = std::lower_bound(edges_.begin(), edges_.end(), std::make_pair(a, b));
    return static_cast<std::size_t>(it - edges_.begin());
  }

  // Values back onto multiples of kSpacing, order (and ties) kept.
  void renumber() {
    values_.clear();
    for (const Endpoints& e : ends_) {
      values_.push_back(e.lo);
      values_.push_back(e.hi);
    }
    std::sort(values_.begin(), values_.end());
    values_.erase(std::unique(values_.begin(), values_.end()), values_.end());
    auto rank = [&](std::int64_t x) {
      return kSpacing * static_cast<std::int64_t>(std::lower_bound(values_.begin(), values_.end(), x) - values_.begin());
    };
    for (Endpoints& e : ends_) e = {rank(e.lo), rank(e.hi)};
  }

  const Network& net_;
  int n_;
  Rng rng_;
  double noise_;
  std::uint64_t moves_ = 0;
  std::vector<std::vector<int>> adj_;
  std::vector<std::pair<int, int>> edges_;  // sorted, i < j
  std::vector<std::size_t> violated_, where_;
  std::vector<std::vector<std::size_t>> adj_edge_;  // edge ids, parallel to adj_
  std::vector<std::int64_t> weight_;                 // per edge, >= 1
  bool breakout_ = true;
  std::vector<Endpoints> ends_;
  std::vector<std::vector<Relation>> adj_label_;    // v's relation to each neighbour, parallel to adj_
  std::vector<std::vector<std::uint8_t>> adj_table_; // SortPair::index() of (v, neighbour), parallel to adj_
  ZoneTable zone_basic_ = derive_zone_table();
  std::vector<std::pair<std::int64_t, std::size_t>> tagged_;  // neighbour endpoint, 2 * slot + (is upper)
  std::vector<std::size_t> position_;                         // per tag: its index in candidates_
  std::vector<std::int64_t> candidates_, values_;
  std::vector<std::int64_t> diff_;
};

LocalSearch::LocalSearch(const Network& net, std::uint64_t seed, double noise, bool breakout)
    : impl_(std::make_unique<Impl>(net, seed, noise, breakout)) {}
LocalSearch::~LocalSearch() = default;
bool LocalSearch::run(std::uint64_t moves, double seconds, const std::atomic<bool>* stop) { return impl_->run(moves, seconds, stop); }
std::vector<Endpoints> LocalSearch::solution() const { return impl_->solution(); }
std::uint64_t LocalSearch::moves() const { return impl_->moves(); }
std::size_t LocalSearch::pairs() const { return impl_->pairs(); }

}  // namespace coba::temporal
