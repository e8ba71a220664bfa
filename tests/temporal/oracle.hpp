// Brute-force oracle for small networks: enumerate placements of endpoints,
// one variable at a time, into the order built so far (at an existing value
// or in a gap between values). Uses only the endpoint definitions of the basic
// relations (basic_between), none of the algebra's tables.
#pragma once

#include <algorithm>
#include <functional>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::temporal::testing {

class Oracle {
 public:
  explicit Oracle(const Network& net) : net_(net), ends_(static_cast<std::size_t>(net.size())) {}

  /// True when some endpoint assignment satisfies every relation; `witness` gets it.
  bool consistent(std::vector<Endpoints>* witness = nullptr) {
    stop_at_first_ = true;
    found_ = false;
    place(0);
    if (found_ && witness != nullptr) *witness = first_;
    return found_;
  }

  /// The minimal network: for each pair, the basic relations used by some
  /// solution (all empty when inconsistent). Exponential: keep n <= 4.
  std::vector<Relation> minimal_labels() {
    stop_at_first_ = false;
    found_ = false;
    minimal_.assign(static_cast<std::size_t>(net_.size() * net_.size()), Relation{});
    place(0);
    return minimal_;
  }

 private:
  // Values are kept at multiples of 3 (0, 3, 6, ...) so that each gap, and
  // the ends, have room for both endpoints of a new interval.
  void place(int v) {
    if (found_ && stop_at_first_) return;
    const int n = net_.size();
    if (v == n) {
      if (!found_) first_ = ends_;
      found_ = true;
      if (!stop_at_first_) {
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            if (i == j) continue;
            minimal_[static_cast<std::size_t>(i * n + j)] |=
                Relation::basic(basic_between(net_.pair(i, j), ends_[static_cast<std::size_t>(i)], ends_[static_cast<std::size_t>(j)]));
          }
        }
      }
      return;
    }
    std::int64_t top = -1;
    for (int u = 0; u < v; ++u) top = std::max(top, ends_[static_cast<std::size_t>(u)].hi);
    const std::int64_t limit = top + 2;  // positions -2..top+2
    const bool point = net_.sorts[static_cast<std::size_t>(v)] == Sort::Point;
    for (std::int64_t lo = -2; lo <= limit; ++lo) {
      for (std::int64_t hi = point ? lo : lo + 1; hi <= (point ? lo : limit); ++hi) {
        ends_[static_cast<std::size_t>(v)] = {lo, hi};
        bool ok = true;
        for (int u = 0; u < v && ok; ++u) {
          const int b = basic_between(net_.pair(u, v), ends_[static_cast<std::size_t>(u)], ends_[static_cast<std::size_t>(v)]);
          ok = b >= 0 && net_.at(u, v).has(b);
        }
        if (!ok) continue;
        const std::vector<Endpoints> saved = ends_;
        normalise(v);
        place(v + 1);
        ends_ = saved;
        if (found_ && stop_at_first_) return;
      }
    }
  }

  // Renumbers the used values of variables 0..v as 0, 3, 6, ...
  void normalise(int v) {
    std::vector<std::int64_t> values;
    for (int u = 0; u <= v; ++u) {
      values.push_back(ends_[static_cast<std::size_t>(u)].lo);
      values.push_back(ends_[static_cast<std::size_t>(u)].hi);
    }
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    auto rank = [&](std::int64_t x) {
      return 3 * static_cast<std::int64_t>(std::lower_bound(values.begin(), values.end(), x) - values.begin());
    };
    for (int u = 0; u <= v; ++u) {
      auto& e = ends_[static_cast<std::size_t>(u)];
      e = {rank(e.lo), rank(e.hi)};
    }
  }

  const Network& net_;
  std::vector<Endpoints> ends_;
  std::vector<Endpoints> first_;
  std::vector<Relation> minimal_;
  bool stop_at_first_ = true;
  bool found_ = false;
};

}  // namespace coba::temporal::testing
