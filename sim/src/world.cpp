#include "coba/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "coba/sim/random.hpp"

namespace coba::sim {
namespace {

model::Point2 random_point(std::mt19937_64& rng, const SimConfig& c) { return {uniform(rng, 0.0, c.width), uniform(rng, 0.0, c.height)}; }

bool within(model::Point2 a, model::Point2 b, double range) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy <= range * range;
}

}  // namespace

World::World(const SimConfig& config, std::uint64_t seed)
    : config_(config), seed_(seed), arrivals_rng_(make_stream(seed, Stream::Arrivals)) {
  for (int t = 0; t < kTypeCount; ++t) {
    for (int k = 0; k < config.types[static_cast<std::size_t>(t)].count; ++k) {
      const auto r = static_cast<std::uint64_t>(robots_.size());
      motion_rng_.push_back(make_stream(seed, Stream::Motion, r));
      std::mt19937_64& rng = motion_rng_.back();
      positions_.push_back(random_point(rng, config));
      robots_.push_back(Robot{t, random_point(rng, config), -1});
    }
  }
  topology_ = compute_topology(positions_, config_.comm, Sections::of(config_));
  previous_topology_ = topology_;
}

double World::speed(int r) const { return config_.types[static_cast<std::size_t>(robots_[static_cast<std::size_t>(r)].type)].speed; }

bool World::move_toward(int r, model::Point2 target) {
  model::Point2& p = positions_[static_cast<std::size_t>(r)];
  const double dx = target.x - p.x, dy = target.y - p.y;
  const double d = std::hypot(dx, dy);
  const double v = speed(r);
  if (d <= v) {
    p = target;
    return true;
  }
  p.x += dx * (v / d);
  p.y += dy * (v / d);
  return false;
}

void World::begin_step(Trace& trace) {
  ++now_;
  arrive(trace);
  explore();
  update_topology(trace);
  discover(trace);
}

void World::arrive(Trace& trace) {
  // Eq. 10 with τ = one step: Poisson(λ / period) sites in (now − 1, now].
  const std::int64_t count = poisson(arrivals_rng_, config_.arrivals.lambda / config_.arrivals.period);
  for (std::int64_t k = 0; k < count; ++k) {
    const int id = static_cast<int>(sites_.size());
    std::mt19937_64 shape = make_stream(seed_, Stream::SiteShape, static_cast<std::uint64_t>(id));
    sites_.push_back(make_site(id, now_, config_, shape));
    open_sites_.push_back(id);
    ++stats_.sites_issued;
    stats_.sites_urgent += sites_.back().urgent ? 1 : 0;
    trace.add({.step = now_, .kind = EventKind::SiteArrived, .site = id, .x = sites_.back().centre.x, .y = sites_.back().centre.y});
  }
}

void World::explore() {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    Robot& robot = robots_[r];
    if (robot.task >= 0) continue;  // the coordinator moves committed robots
    if (move_toward(static_cast<int>(r), robot.waypoint)) robot.waypoint = random_point(motion_rng_[r], config_);
  }
}

void World::update_topology(Trace& trace) {
  // Three buffers in turn (previous, current, next): no allocation per step.
  compute_topology(positions_, config_.comm, Sections::of(config_), next_topology_, grid_);
  moved_subnetwork_ = robots_whose_subnetwork_changed(topology_, next_topology_);
  // Sizes once per step, not a count per changed robot (n² when many move).
  component_size_.assign(next_topology_.component.size(), 0);
  for (const int label : next_topology_.component) ++component_size_[static_cast<std::size_t>(label)];
  double pairs = 0.0;
  for (const int size : component_size_) pairs += static_cast<double>(size) * size;
  const auto n = static_cast<double>(component_size_.size());
  stats_.reach_sum += n > 0 ? pairs / (n * n) : 0.0;
  for (const int r : moved_subnetwork_) {
    const int label = next_topology_.component[static_cast<std::size_t>(r)];
    const int size = component_size_[static_cast<std::size_t>(label)];
    trace.add({.step = now_, .kind = EventKind::SubnetworkChanged, .robot = r, .other = label, .value = static_cast<double>(size)});
  }
  stats_.subnetwork_changes += static_cast<std::int64_t>(moved_subnetwork_.size());
  std::swap(previous_topology_, topology_);
  std::swap(topology_, next_topology_);
  stats_.subnetworks_sum += topology_.components;
}

void World::discover(Trace& trace) {
  discovered_now_.clear();
  for (const int id : open_sites_) {
    Site& site = sites_[static_cast<std::size_t>(id)];
    if (site.status != SiteStatus::Waiting) continue;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      const double range = config_.types[static_cast<std::size_t>(robots_[r].type)].sensing_range;
      if (!within(positions_[r], site.centre, range)) continue;
      site.status = SiteStatus::Discovered;
      site.finder = static_cast<int>(r);
      site.discovered_at = now_;
      ++stats_.sites_discovered;
      std::array<bool, kTypeCount> present{};
      for (std::size_t m = 0; m < robots_.size(); ++m) {
        if (topology_.same_subnetwork(static_cast<int>(r), static_cast<int>(m))) present[static_cast<std::size_t>(robots_[m].type)] = true;
      }
      stats_.discoveries_with_every_type += std::all_of(present.begin(), present.end(), [](bool p) { return p; }) ? 1 : 0;
      discovered_now_.push_back(id);
      trace.add({.step = now_, .kind = EventKind::SiteDiscovered, .site = id, .robot = static_cast<int>(r)});
      break;
    }
  }
}

bool World::complete_site(int id, Trace& trace) {
  Site& site = sites_[static_cast<std::size_t>(id)];
  if (site.status != SiteStatus::Discovered || static_cast<double>(now_) > site.deadline) return false;
  site.status = SiteStatus::Completed;
  site.closed_at = now_;
  ++stats_.nct;
  std::erase(open_sites_, id);
  trace.add({.step = now_, .kind = EventKind::SiteCompleted, .site = id});
  return true;
}

bool World::fail_at_allocation(int id, Trace& trace) {
  Site& site = sites_[static_cast<std::size_t>(id)];
  if (site.status != SiteStatus::Discovered) return false;
  site.status = SiteStatus::Failed;
  site.closed_at = now_;
  ++stats_.nft;
  ++stats_.nft_allocation;
  std::erase(open_sites_, id);
  trace.add({.step = now_, .kind = EventKind::SiteFailed, .site = id, .value = 1.0});
  return true;
}

void World::end_step(Trace& trace) {
  std::erase_if(open_sites_, [&](int id) {
    Site& site = sites_[static_cast<std::size_t>(id)];
    if (static_cast<double>(now_) < site.deadline) return false;
    ++(site.status == SiteStatus::Waiting ? stats_.nft_undiscovered : stats_.nft_deadline);
    site.status = SiteStatus::Failed;
    site.closed_at = now_;
    ++stats_.nft;
    trace.add({.step = now_, .kind = EventKind::SiteFailed, .site = id});
    return true;
  });
  ++stats_.steps;
}

}  // namespace coba::sim
