#include "coba/temporal/stn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coba::temporal {
namespace {

// A bound c + s·δ for an infinitesimal δ > 0; a strict constraint has s = -1.
struct Weight {
  double c = 0.0;
  long s = 0;
  friend bool operator<(const Weight& a, const Weight& b) { return a.c < b.c || (a.c == b.c && a.s < b.s); }
  friend Weight operator+(const Weight& a, const Weight& b) { return {a.c + b.c, a.s + b.s}; }
};

}  // namespace

StnResult solve_stn(const Stn& stn, double max_gap) {
  const auto n = static_cast<std::size_t>(stn.nodes);
  // Every node is at or after the origin: implicit constraints t_0 - t_v <= 0,
  // numbered after the given ones.
  std::vector<DifferenceConstraint> all = stn.constraints;
  for (int v = 1; v < stn.nodes; ++v) all.push_back({v, 0, 0.0, false});
  // d[v] = shortest distance from v to the origin; the earliest time is -d[v].
  // "t_to - t_from <= w" relaxes d[from] <= d[to] + w.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<Weight> d(n, Weight{kInf, 0});
  d[0] = Weight{};
  std::vector<std::ptrdiff_t> pred(n, -1);
  StnResult result;
  std::ptrdiff_t changed_node = -1;
  for (std::size_t round = 0; round <= n; ++round) {
    changed_node = -1;
    for (std::size_t k = 0; k < all.size(); ++k) {
      const DifferenceConstraint& c = all[k];
      const Weight& dt = d[static_cast<std::size_t>(c.to)];
      if (dt.c == kInf) continue;
      const Weight via = dt + Weight{c.bound, c.strict ? -1L : 0L};
      if (via < d[static_cast<std::size_t>(c.from)]) {
        d[static_cast<std::size_t>(c.from)] = via;
        pred[static_cast<std::size_t>(c.from)] = static_cast<std::ptrdiff_t>(k);
        changed_node = c.from;
      }
    }
    if (changed_node < 0) break;
  }
  if (changed_node >= 0) {
    // Walk predecessors n times to land on the cycle, then collect it.
    auto v = static_cast<std::size_t>(changed_node);
    for (std::size_t step = 0; step < n; ++step) v = static_cast<std::size_t>(all[static_cast<std::size_t>(pred[v])].to);
    const std::size_t start = v;
    do {
      const auto k = static_cast<std::size_t>(pred[v]);
      result.negative_cycle.push_back(k);
      v = static_cast<std::size_t>(all[k].to);
    } while (v != start && result.negative_cycle.size() <= n);
    return result;
  }

  // Concrete gap: t(δ) = -c - s·δ must keep each constraint for the δ chosen.
  double gap = max_gap;
  for (const DifferenceConstraint& c : all) {
    const Weight& f = d[static_cast<std::size_t>(c.from)];
    const Weight& t = d[static_cast<std::size_t>(c.to)];
    const double slack = c.bound - (f.c - t.c);                      // >= 0
    const double rate = static_cast<double>((f.s - t.s) - (c.strict ? -1L : 0L));
    if (rate > 0.0 && slack > 0.0) gap = std::min(gap, slack / rate);
  }
  // Round down to a power of two: any gap in (0, limit] keeps every
  // constraint, and a dyadic one makes -c - s·gap exact, so a constraint that
  // is tight (e.g. with a limit of 1/3) is not broken by rounding.
  if (gap > 0.0) {
    int exponent = 0;
    (void)std::frexp(gap, &exponent);
    gap = std::ldexp(1.0, exponent - 1);
  }
  result.consistent = true;
  result.gap = gap;
  result.times.resize(n);
  for (std::size_t v = 0; v < n; ++v) result.times[v] = -d[v].c - static_cast<double>(d[v].s) * gap + 0.0;
  result.times[0] = 0.0;
  return result;
}

}  // namespace coba::temporal
