#include "coba/sim/site.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "coba/sim/random.hpp"
#include "coba/temporal/relation.hpp"

namespace coba::sim {
namespace {

model::TaskNode leaf(const Site& site, Leaf which, std::vector<std::string> types) {
  model::TaskNode n;
  n.id = to_string(which);
  n.kind = model::NodeKind::Leaf;
  n.location = site.location[static_cast<std::size_t>(which)];
  n.duration = site.duration[static_cast<std::size_t>(which)];
  n.capable_types = std::move(types);
  return n;
}

model::TaskNode inner(const char* id, model::NodeKind kind, std::vector<std::string> children) {
  model::TaskNode n;
  n.id = id;
  n.kind = kind;
  n.children = std::move(children);
  return n;
}

temporal::Relation before_or_meets() {
  return temporal::Relation::basic(temporal::allen::kBefore) | temporal::Relation::basic(temporal::allen::kMeets);
}

}  // namespace

const char* to_string(Leaf leaf) {
  switch (leaf) {
    case Leaf::Find: return "find";
    case Leaf::Garbage: return "garbage";
    case Leaf::Obstacles: return "obstacles";
    case Leaf::Push: return "push";
    case Leaf::Transport: return "transport";
  }
  return "?";
}

bool type_can(int type, Leaf leaf) {
  switch (leaf) {
    case Leaf::Find: return type == 0;
    case Leaf::Garbage: return type == 1;
    case Leaf::Obstacles: return type == 1 || type == 2;
    case Leaf::Push: return type == 1;
    case Leaf::Transport: return type == 2;
  }
  return false;
}

const char* to_string(SiteStatus status) {
  switch (status) {
    case SiteStatus::Waiting: return "waiting";
    case SiteStatus::Discovered: return "discovered";
    case SiteStatus::Completed: return "completed";
    case SiteStatus::Failed: return "failed";
  }
  return "?";
}

Site make_site(int id, std::int64_t now, const SimConfig& config, std::mt19937_64& rng) {
  Site s;
  s.id = id;
  s.arrival = now;
  s.deadline = static_cast<double>(now) + config.site.deadline;
  s.centre = {uniform(rng, 0.0, config.width), uniform(rng, 0.0, config.height)};
  const std::array<const DurationRange*, kLeafCount> ranges = {&config.site.find, &config.site.garbage, &config.site.obstacles,
                                                               &config.site.push, &config.site.transport};
  for (std::size_t k = 0; k < kLeafCount; ++k) {
    // Uniform in the disc of radius `scatter`, clamped to the arena.
    const double r = config.site.scatter * std::sqrt(uniform01(rng));
    const double angle = 2.0 * std::numbers::pi * uniform01(rng);
    s.location[k] = {std::clamp(s.centre.x + r * std::cos(angle), 0.0, config.width),
                     std::clamp(s.centre.y + r * std::sin(angle), 0.0, config.height)};
    s.duration[k] = uniform(rng, ranges[k]->min, ranges[k]->max);
  }
  // Last: the draws above do not depend on urgency (approaches stay paired
  // with and without it).
  s.urgent = bernoulli(rng, config.site.urgent_fraction);
  return s;
}

model::TaskTree site_task_tree(const Site& site, double now) {
  model::TaskTree tree;
  tree.root = "site";
  model::TaskNode root = inner("site", model::NodeKind::And, {"find", "clear", "transport"});
  root.window.release = std::max(0.0, static_cast<double>(site.arrival) - now);
  root.window.deadline = site.deadline - now;
  root.interval_constraints = {{"find", "clear", before_or_meets()}, {"clear", "transport", before_or_meets()}};
  // garbage and obstacles are unconstrained: in any order, or at once.
  const model::TaskNode sweep = inner("sweep", model::NodeKind::And, {"garbage", "obstacles"});
  tree.nodes = {std::move(root),
                leaf(site, Leaf::Find, {"TYPE1"}),
                inner("clear", model::NodeKind::Or, {"sweep", "push"}),
                sweep,
                leaf(site, Leaf::Garbage, {"TYPE2"}),
                leaf(site, Leaf::Obstacles, {"TYPE2", "TYPE3"}),
                leaf(site, Leaf::Push, {"TYPE2"}),
                leaf(site, Leaf::Transport, {"TYPE3"})};
  return tree;
}

}  // namespace coba::sim
