// One run of the simulation, and many runs in parallel (one seed each).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coba/sim/config.hpp"
#include "coba/sim/coordination.hpp"
#include "coba/sim/trace.hpp"
#include "coba/sim/world.hpp"

namespace coba::sim {

/// Invariants: steps >= 0.
struct RunOptions {
  std::uint64_t seed = 1;
  std::int64_t steps = 100000;
  bool trace = false;  ///< record every event (RunResult::trace)
  /// The run ends after the step in which *stop becomes true (a caller's
  /// interrupt; RunResult::steps says how far it got). nullptr: none.
  const std::atomic<bool>* stop = nullptr;
};

/// The outcome of one run.
/// Invariant: stats.nct + stats.nft + sites_open == stats.sites_issued.
struct RunResult {
  std::uint64_t seed = 0;
  std::int64_t steps = 0;  ///< steps run: RunOptions::steps unless stopped
  WorldStats stats;
  /// Sites still waiting or discovered after the last step, counted from the
  /// sites' status (not derived from the counters, so the invariant is a check).
  std::int64_t sites_open = 0;
  CoordinationStats coordination;
  Trace trace;
};

/// The `name: value` lines of a run's statistics, in a fixed order; the seed
/// is not among them (RunResult::seed: a double cannot hold every seed).
[[nodiscard]] std::vector<std::pair<std::string, double>> stat_items(const RunResult& result);

/// Runs the world and the coordination of config.approach for
/// `options.steps` steps. Requires validate(config) empty.
[[nodiscard]] RunResult run_simulation(const SimConfig& config, const RunOptions& options);

/// Runs one simulation per seed on up to `jobs` threads (0: one per core);
/// results in the order of `seeds`, each identical to its run_simulation.
[[nodiscard]] std::vector<RunResult> run_many(const SimConfig& config, const std::vector<std::uint64_t>& seeds, std::int64_t steps,
                                              unsigned jobs);

/// Runs `count` simulations, run k with seed `seed_of(k)`, on up to `jobs`
/// threads, and hands each result to `on_result(k, result)` in the order of
/// k, as soon as it and every run before it are done; nothing is kept, so
/// memory does not grow with `count` (a few results wait while an earlier
/// run is still going). on_result is called on one thread at a time.
void run_each(const SimConfig& config, std::size_t count, const std::function<std::uint64_t(std::size_t)>& seed_of, std::int64_t steps,
              unsigned jobs, const std::function<void(std::size_t, const RunResult&)>& on_result);

}  // namespace coba::sim
