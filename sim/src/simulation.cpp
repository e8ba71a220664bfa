#include "coba/sim/simulation.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "coba/sim/sweep.hpp"

namespace coba::sim {

std::vector<std::pair<std::string, double>> stat_items(const RunResult& r) {
  const WorldStats& s = r.stats;
  const CoordinationStats& c = r.coordination;
  const auto d = [](std::int64_t v) { return static_cast<double>(v); };
  return {
      {"steps", d(s.steps)},
      {"sites_issued", d(s.sites_issued)},
      {"sites_discovered", d(s.sites_discovered)},
      {"nct", d(s.nct)},
      {"nft", d(s.nft)},
      {"sites_open", d(r.sites_open)},
      {"subnetwork_changes", d(s.subnetwork_changes)},
      {"mean_subnetworks", s.steps > 0 ? s.subnetworks_sum / d(s.steps) : 0.0},
      {"auctions", d(c.auctions)},
      {"auctions_allocated", d(c.auctions_allocated)},
      {"auctions_candidate_absent", d(c.auctions_candidate_absent)},
      {"auctions_failed_other", d(c.auctions_failed_other)},
      {"bidders", d(c.bidders)},
      {"busy_bids", d(c.busy_bids)},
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
      // Urgency (docs/sim.md, readings A1, A2, M2): appended, so that the
      // items above keep their places.
      {"sites_urgent", d(s.sites_urgent)},
      {"nft_allocation", d(s.nft_allocation)},
      {"nft_deadline", d(s.nft_deadline)},
      {"nft_undiscovered", d(s.nft_undiscovered)},
      {"auctions_absent_def3", d(c.absent_def3)},
      {"auctions_no_capable_robot", d(c.no_capable_robot)},
      // The link model's calibration (docs/sim.md), appended likewise.
      {"mean_reach", s.steps > 0 ? s.reach_sum / d(s.steps) : 0.0},
      {"discoveries_with_every_type", d(s.discoveries_with_every_type)},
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
    result.steps = t + 1;
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) break;
  }
  result.stats = world.stats();
  result.sites_open = std::count_if(world.sites().begin(), world.sites().end(),
                                    [](const Site& s) { return s.status == SiteStatus::Waiting || s.status == SiteStatus::Discovered; });
  result.coordination = coordinator.stats();
  return result;
}

std::vector<RunResult> run_many(const SimConfig& config, const std::vector<std::uint64_t>& seeds, std::int64_t steps, unsigned jobs) {
  std::vector<RunResult> results(seeds.size());
  run_each(
      config, seeds.size(), [&](std::size_t k) { return seeds[k]; }, steps, jobs,
      [&](std::size_t k, const RunResult& r) { results[k] = r; });
  return results;
}

void run_each(const SimConfig& config, std::size_t count, const std::function<std::uint64_t(std::size_t)>& seed_of, std::int64_t steps,
              unsigned jobs, const std::function<void(std::size_t, const RunResult&)>& on_result) {
  std::mutex mutex;
  std::map<std::size_t, RunResult> waiting;  // done, but an earlier run is not
  std::size_t next = 0;                      // the next k to hand over
  // Runs share nothing but `config`.
  parallel_for(count, jobs, [&](std::size_t k) {
    RunResult r = run_simulation(config, RunOptions{.seed = seed_of(k), .steps = steps, .trace = false});
    const std::lock_guard lock(mutex);
    waiting.emplace(k, std::move(r));
    for (auto it = waiting.begin(); it != waiting.end() && it->first == next; it = waiting.erase(it), ++next) on_result(it->first, it->second);
  });
}

}  // namespace coba::sim
