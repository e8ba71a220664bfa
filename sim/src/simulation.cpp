#include "coba/sim/simulation.hpp"

#include "coba/sim/sweep.hpp"

namespace coba::sim {

std::vector<std::pair<std::string, double>> stat_items(const RunResult& r) {
  const WorldStats& s = r.stats;
  const CoordinationStats& c = r.coordination;
  const auto d = [](std::int64_t v) { return static_cast<double>(v); };
  return {
      {"seed", static_cast<double>(r.seed)},
      {"steps", d(s.steps)},
      {"sites_issued", d(s.sites_issued)},
      {"sites_discovered", d(s.sites_discovered)},
      {"nct", d(s.nct)},
      {"nft", d(s.nft)},
      {"sites_open", d(s.sites_issued - s.nct - s.nft)},
      {"subnetwork_changes", d(s.subnetwork_changes)},
      {"mean_subnetworks", s.steps > 0 ? s.subnetworks_sum / d(s.steps) : 0.0},
      {"auctions", d(c.auctions)},
      {"auctions_allocated", d(c.auctions_allocated)},
      {"auctions_candidate_absent", d(c.auctions_candidate_absent)},
      {"auctions_failed_other", d(c.auctions_failed_other)},
      {"bidders", d(c.bidders)},
      {"awards", d(c.awards)},
      {"indirect_awards", d(c.indirect_awards)},
      {"awards_lost", d(c.awards_lost)},
      {"relays_delivered", d(c.relays_delivered)},
      {"relays_rejected", d(c.relays_rejected)},
      {"reauctions", d(c.reauctions)},
      {"tasks_done", d(c.tasks_done)},
      {"tasks_abandoned", d(c.tasks_abandoned)},
      {"meetings", d(c.meetings)},
      {"subcontracts", d(c.subcontracts)},
      {"subcontracts_allocated", d(c.subcontracts_allocated)},
      {"reports_sent", d(c.reports.sent)},
      {"reports_delivered", d(c.reports.delivered)},
      {"reports_retries", d(c.reports.retries)},
      {"notifications_sent", d(c.notifications.sent)},
      {"notifications_delivered", d(c.notifications.delivered)},
      {"notifications_retries", d(c.notifications.retries)},
      {"reassignments_sent", d(c.reassignments.sent)},
      {"reassignments_delivered", d(c.reassignments.delivered)},
      {"reassignments_retries", d(c.reassignments.retries)},
      {"messages_obsolete", d(c.messages_obsolete)},
      {"messages_sent", d(c.messages.sent)},
      {"messages_lost", d(c.messages.lost)},
  };
}

RunResult run_simulation(const SimConfig& config, const RunOptions& options) {
  RunResult result;
  result.seed = options.seed;
  result.trace = Trace(options.trace);
  World world(config, options.seed);
  Coordinator coordinator(config, config.approach, options.seed, config.robot_count());
  for (std::int64_t t = 0; t < options.steps; ++t) {
    world.begin_step(result.trace);
    coordinator.step(world, result.trace);
    world.end_step(result.trace);
  }
  result.stats = world.stats();
  result.coordination = coordinator.stats();
  return result;
}

std::vector<RunResult> run_many(const SimConfig& config, const std::vector<std::uint64_t>& seeds, std::int64_t steps, unsigned jobs) {
  std::vector<RunResult> results(seeds.size());
  // Runs share nothing but `config`.
  parallel_for(seeds.size(), jobs, [&](std::size_t k) {
    results[k] = run_simulation(config, RunOptions{.seed = seeds[k], .steps = steps, .trace = false});
  });
  return results;
}

}  // namespace coba::sim
