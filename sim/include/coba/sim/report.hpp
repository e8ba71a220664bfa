// What `coba sim` reports of a run (docs/sim.md "Output"): the headline
// figures of its table and the JSON object of `coba sim --json`, which
// Python's coba.sim.run returns as well.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coba/sim/config.hpp"
#include "coba/sim/simulation.hpp"

namespace coba::sim {

/// The headline figures of a run. Invariant: nct + nft + open == sites_issued.
struct Headline {
  std::int64_t steps = 0;
  std::int64_t sites_issued = 0;
  std::int64_t nct = 0;
  std::int64_t nft = 0;
  std::int64_t open = 0;              ///< sites still waiting or discovered after the last step (RunResult::sites_open)
  std::optional<double> success_pct;  ///< 100 · nct / sites_issued (the paper's "percentage of successful tasks"); none when no site was issued
  double mean_subnetworks = 0.0;
  std::int64_t auctions = 0;
  std::int64_t candidate_absent = 0;  ///< auctions that failed because no capable robot took part
  std::int64_t indirect_awards = 0;
  std::int64_t busy_bids = 0;         ///< CoordinationStats::busy_bids: 0 in today's model, where only idle robots bid
};
[[nodiscard]] Headline headline(const RunResult& result);

/// The numbers of a Headline by their JSON names, in a fixed order, steps
/// excluded and success_pct only when defined: what `coba sim --runs` summarises.
[[nodiscard]] std::vector<std::pair<std::string, double>> headline_items(const Headline& headline);

/// A statistic as JSON text: a whole number within 2^53 as an integer,
/// anything else as the shortest double that reads back to it.
[[nodiscard]] bool stat_is_integer(double value);

/// The object `coba sim --json` prints for a run, on one line:
/// {"type": "run", ["run": k,] "approach", "seed" (an integer), "steps",
/// the Headline's members by name (success_pct null when no site was
/// issued), "stats": {every stat_items() entry}}. `run`: the run's index
/// among `--runs` (omitted for a single run).
[[nodiscard]] std::string run_json(const RunResult& result, Approach approach, std::optional<std::size_t> run = std::nullopt);

}  // namespace coba::sim
