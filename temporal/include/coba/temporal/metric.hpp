// The metric layer: a QCN whose intervals have durations and windows.
//
// A scenario (one basic relation per constrained pair) plus durations and
// windows is a conjunction of endpoint (in)equalities: an STN. Disjunctive
// relations are searched over scenarios of the constrained pairs, pruned by
// path consistency on the qualitative network and by the STN of what is
// already decided.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/solve.hpp"
#include "coba/temporal/stn.hpp"

namespace coba::temporal {

/// Invariants: 0 <= min_duration <= max_duration (both 0 for a point; > 0
/// min for an interval is not required, but an interval always has end > start);
/// release <= deadline when both are set.
struct TimeBounds {
  double min_duration = 1.0;
  double max_duration = 1.0;
  std::optional<double> release;   ///< start >= release
  std::optional<double> deadline;  ///< end <= deadline
};

/// Invariant: bounds.size() == qualitative.size().
struct MetricNetwork {
  Network qualitative;
  std::vector<TimeBounds> bounds;
};

struct MetricStats {
  std::uint64_t nodes = 0;
  std::uint64_t stn_checks = 0;
};

/// Invariants: Consistent ⇒ start/end hold a schedule meeting every relation,
/// duration and window; otherwise `explanation` says why (for an STN that
/// cannot be met, `cycle` names the endpoints and bounds of a negative cycle).
struct MetricResult {
  SolveStatus status = SolveStatus::Unknown;
  std::vector<double> start, end;
  std::string explanation;
  std::vector<std::string> cycle;
  MetricStats stats;
};

[[nodiscard]] MetricResult solve_metric(const MetricNetwork& net, const SolveOptions& options = {});

/// The STN of `net` with every constrained pair's relation restricted to the
/// endpoint orders its projections force (exact for basic relations).
/// Node 0 is the origin; variable v has start 2v+1 and end 2v+2.
[[nodiscard]] Stn compile_stn(const Network& qualitative, const std::vector<TimeBounds>& bounds);

}  // namespace coba::temporal
