#include "coba/temporal/metric.hpp"

#include <algorithm>
#include <chrono>

#include "coba/temporal/path_consistency.hpp"

namespace coba::temporal {
namespace {

int start_node(int v) { return 2 * v + 1; }
int end_node(int v) { return 2 * v + 2; }

std::string node_name(int node) {
  if (node == 0) return "origin";
  const int v = (node - 1) / 2;
  return std::to_string(v) + ((node % 2 == 1) ? ".start" : ".end");
}

}  // namespace

Stn compile_stn(const Network& q, const std::vector<TimeBounds>& bounds) {
  Stn stn;
  stn.nodes = 2 * q.size() + 1;
  auto add = [&](int from, int to, double bound, bool strict) { stn.constraints.push_back({from, to, bound, strict}); };
  for (int v = 0; v < q.size(); ++v) {
    const TimeBounds& b = bounds[static_cast<std::size_t>(v)];
    const bool point = q.sorts[static_cast<std::size_t>(v)] == Sort::Point;
    const double lo = point ? 0.0 : b.min_duration, hi = point ? 0.0 : b.max_duration;
    add(start_node(v), end_node(v), hi, false);      // end - start <= max
    add(end_node(v), start_node(v), -lo, !point && lo <= 0.0);  // start - end <= -min (< 0 for an interval)
    if (b.release) add(start_node(v), 0, -*b.release, false);  // origin - start <= -release
    if (b.deadline) add(0, end_node(v), *b.deadline, false);   // end - origin <= deadline
  }
  const Algebra& alg = algebra();
  for (int i = 0; i < q.size(); ++i) {
    for (int j = i + 1; j < q.size(); ++j) {
      const Relation r = q.at(i, j);
      if (r == Relation::universal(q.pair(i, j))) continue;
      const std::uint16_t proj = alg.endpoint_projection(r, q.pair(i, j));
      for (unsigned k = 0; k < 4; ++k) {
        const int a = (k >> 1U) == 0 ? start_node(i) : end_node(i);
        const int b = (k & 1U) == 0 ? start_node(j) : end_node(j);
        const unsigned m = (proj >> (3 * k)) & 7U;  // bit 0 <, 1 =, 2 >
        if ((m & 4U) == 0) add(b, a, 0.0, m == 1U);  // a <= b (a < b)
        if ((m & 1U) == 0) add(a, b, 0.0, m == 4U);  // b <= a (b < a)
      }
    }
  }
  return stn;
}

MetricResult solve_metric(const MetricNetwork& input, const SolveOptions& options) {
  MetricResult result;
  const auto begin = std::chrono::steady_clock::now();
  Network net = input.qualitative;
  PathConsistency pc(net);
  if (const PcOutcome first = pc.close(); !first.consistent) {
    result.status = SolveStatus::Inconsistent;
    result.explanation = "the qualitative relations are inconsistent (path consistency empties the relation of " +
                         std::to_string(first.empty_i) + " and " + std::to_string(first.empty_j) + ")";
    return result;
  }
  pc.set_trail(true);
  std::vector<std::pair<int, int>> constrained;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      if (input.qualitative.at(i, j) != Relation::universal(net.pair(i, j))) constrained.emplace_back(i, j);
    }
  }
  const Algebra& alg = algebra();

  struct Frame {
    int i, j;
    std::vector<Relation> pieces;
    std::size_t next;
    std::size_t mark;
  };
  std::vector<Frame> frames;
  for (;;) {
    // At a qualitatively consistent node: check the STN of what is decided.
    ++result.stats.stn_checks;
    const Stn stn = compile_stn(net, input.bounds);
    const StnResult timed = solve_stn(stn);
    // A failure before any decision is explained by its negative cycle.
    if (!timed.consistent && result.stats.nodes == 0) {
      for (const std::size_t k : timed.negative_cycle) {
        const bool implicit = k >= stn.constraints.size();
        const DifferenceConstraint c =
            implicit ? DifferenceConstraint{static_cast<int>(k - stn.constraints.size()) + 1, 0, 0.0, false}
                     : stn.constraints[k];
        result.cycle.push_back(node_name(c.to) + " - " + node_name(c.from) + (c.strict ? " < " : " <= ") +
                               std::to_string(c.bound));
      }
    }
    if (timed.consistent) {
      // Next undecided constrained pair: the smallest label.
      int best = -1;
      for (std::size_t k = 0; k < constrained.size(); ++k) {
        const Relation r = net.at(constrained[k].first, constrained[k].second);
        if (r.is_basic()) continue;
        if (best < 0 || r.size() < net.at(constrained[static_cast<std::size_t>(best)].first,
                                          constrained[static_cast<std::size_t>(best)].second).size()) {
          best = static_cast<int>(k);
        }
      }
      if (best < 0) {
        result.status = SolveStatus::Consistent;
        for (int v = 0; v < net.size(); ++v) {
          result.start.push_back(timed.times[static_cast<std::size_t>(start_node(v))]);
          result.end.push_back(timed.times[static_cast<std::size_t>(end_node(v))]);
        }
        return result;
      }
      const auto [i, j] = constrained[static_cast<std::size_t>(best)];
      frames.push_back({i, j, alg.basics_most_generic_first(net.at(i, j), net.pair(i, j)), 0, pc.mark()});
    }
    // Next branch, backtracking through exhausted frames.
    bool advanced = false;
    while (!frames.empty() && !advanced) {
      Frame& top = frames.back();
      if (top.next == top.pieces.size()) {
        frames.pop_back();
        continue;
      }
      if (options.node_limit != 0 && result.stats.nodes >= options.node_limit) {
        result.status = SolveStatus::Unknown;
        result.explanation = "node limit reached";
        return result;
      }
      if (options.time_limit_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() >= options.time_limit_s) {
        result.status = SolveStatus::Unknown;
        result.explanation = "time limit reached";
        return result;
      }
      pc.undo(top.mark);
      ++result.stats.nodes;
      advanced = pc.restrict(top.i, top.j, top.pieces[top.next++]).consistent;
    }
    if (!advanced) {
      result.status = SolveStatus::Inconsistent;
      result.explanation = result.stats.nodes == 0
                               ? "the durations and windows cannot be met (negative cycle below)"
                               : "no scenario of the relations meets the durations and windows (" +
                                     std::to_string(result.stats.nodes) + " scenarios tried)";
      return result;
    }
  }
}

}  // namespace coba::temporal
