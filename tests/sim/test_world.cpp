// sim/random, sim/site and sim/world: Poisson arrivals (eq. 10), independent
// streams, the site's task tree, motion, discovery and deadlines.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>

#include "coba/model/validate.hpp"
#include "coba/sim/random.hpp"
#include "coba/sim/site.hpp"
#include "coba/sim/world.hpp"

namespace coba::sim {
namespace {

struct Moments {
  double mean = 0.0;
  double variance = 0.0;
};

Moments moments(const std::vector<double>& xs) {
  Moments m;
  for (const double x : xs) m.mean += x;
  m.mean /= static_cast<double>(xs.size());
  for (const double x : xs) m.variance += (x - m.mean) * (x - m.mean);
  m.variance /= static_cast<double>(xs.size() - 1);
  return m;
}

TEST(Poisson, SamplerHasMeanAndVarianceOfItsParameter) {
  for (const double mean : {0.05, 3.7, 40.0}) {  // 40: several chunks of 16
    std::mt19937_64 rng = make_stream(11, Stream::Arrivals);
    std::vector<double> xs;
    for (int k = 0; k < 50000; ++k) xs.push_back(static_cast<double>(poisson(rng, mean)));
    const Moments m = moments(xs);
    // Fixed seed: the bounds (> 6 standard errors) cannot flake.
    EXPECT_NEAR(m.mean, mean, 6.0 * std::sqrt(mean / 50000.0)) << mean;
    EXPECT_NEAR(m.variance, mean, 0.05 * mean + 0.01) << mean;
  }
  std::mt19937_64 rng = make_stream(1, Stream::Arrivals);
  EXPECT_EQ(poisson(rng, 0.0), 0);
}

TEST(Poisson, SiteArrivalsPerIntervalAreLambdaTau) {
  // Eq. 10: sites in (t, t + τ] ~ Poisson(λτ). λ = 8 per period of 10 steps,
  // counted over 5,000 periods; one robot, the arrivals stream alone.
  SimConfig c;
  c.types = {RobotTypeConfig{1, 1.0, 1.0, 1.0}, RobotTypeConfig{0, 1.0, 1.0, 1.0}, RobotTypeConfig{0, 1.0, 1.0, 1.0}};
  c.arrivals = {8.0, 10.0};
  c.site.deadline = 5.0;
  ASSERT_TRUE(validate(c).empty());
  for (const std::uint64_t seed : {1ULL, 2ULL}) {
    World world(c, seed);
    Trace trace(false);
    std::vector<double> per_period;
    for (int p = 0; p < 5000; ++p) {
      const std::int64_t before = world.stats().sites_issued;
      for (int s = 0; s < 10; ++s) {
        world.begin_step(trace);
        world.end_step(trace);
      }
      per_period.push_back(static_cast<double>(world.stats().sites_issued - before));
    }
    const Moments m = moments(per_period);
    EXPECT_NEAR(m.mean, 8.0, 0.2) << seed;      // standard error 0.04 (fixed seeds: cannot flake)
    EXPECT_NEAR(m.variance, 8.0, 0.9) << seed;  // standard error ≈ 0.17
  }
}

TEST(Streams, SiteArrivalsDoNotDependOnTheTeam) {
  // More robots draw more waypoints; the sites (their times, places and
  // trees) must not move, as each stream is seeded on its own.
  SimConfig small;
  SimConfig large;
  large.types[2].count = 16;
  small.arrivals.period = large.arrivals.period = 100.0;
  World a(small, 5), b(large, 5);
  Trace ta(false), tb(false);
  for (int t = 0; t < 2000; ++t) {
    a.begin_step(ta);
    a.end_step(ta);
    b.begin_step(tb);
    b.end_step(tb);
  }
  ASSERT_EQ(a.sites().size(), b.sites().size());
  ASSERT_GT(a.sites().size(), 50U);
  for (std::size_t k = 0; k < a.sites().size(); ++k) {
    EXPECT_EQ(a.sites()[k].arrival, b.sites()[k].arrival);
    EXPECT_EQ(a.sites()[k].centre.x, b.sites()[k].centre.x);
    EXPECT_EQ(a.sites()[k].duration, b.sites()[k].duration);
  }
}

TEST(Streams, DifferByStreamIndexAndSeed) {
  std::mt19937_64 a = make_stream(1, Stream::Motion, 0), b = make_stream(1, Stream::Motion, 1), c = make_stream(2, Stream::Motion, 0);
  const auto first = a();
  EXPECT_NE(first, b());
  EXPECT_NE(first, c());
  EXPECT_EQ(first, make_stream(1, Stream::Motion, 0)());
}

/// An instance around a site's tree, so model's validate() can judge it.
model::Instance instance_of(const model::TaskTree& tree) {
  model::Instance inst;
  inst.name = "site";
  for (const char* id : kTypeIds) inst.types.push_back({id, 1.0, 1.0});
  inst.subnetworks = {"N1"};
  inst.robots = {{"r0", "TYPE1", {0, 0}, 1.0, "N1"}};
  inst.acquaintance = Eigen::MatrixXd::Identity(1, 1);
  inst.tree = tree;
  inst.auction.auctioneer = "r0";
  return inst;
}

TEST(Site, TreeIsValidAndNeedsAllThreeTypes) {
  const SimConfig c;
  std::mt19937_64 rng = make_stream(3, Stream::SiteShape, 0);
  const Site site = make_site(0, 500, c, rng);
  EXPECT_EQ(site.deadline, 500.0 + c.site.deadline);
  for (std::size_t k = 0; k < kLeafCount; ++k) {
    EXPECT_LE(model::distance(site.location[k], site.centre), c.site.scatter + 1e-9);
    EXPECT_GT(site.duration[k], 0.0);
  }
  const model::TaskTree tree = site_task_tree(site, 600.0);
  const auto problems = model::validate(instance_of(tree));
  EXPECT_TRUE(problems.empty()) << problems[0].describe();
  ASSERT_EQ(tree.nodes[0].id, "site");
  EXPECT_EQ(*tree.nodes[0].window.release, 0.0);
  EXPECT_EQ(*tree.nodes[0].window.deadline, 500.0 + c.site.deadline - 600.0);
  // Each solution tree (sweep or push) has a leaf only TYPE1, one only TYPE2
  // and one only TYPE3 can do.
  for (const Leaf l : {Leaf::Find, Leaf::Garbage, Leaf::Push, Leaf::Transport}) {
    int capable = 0;
    for (int t = 0; t < kTypeCount; ++t) capable += type_can(t, l) ? 1 : 0;
    EXPECT_EQ(capable, 1) << to_string(l);
  }
  EXPECT_TRUE(type_can(0, Leaf::Find));
  EXPECT_TRUE(type_can(1, Leaf::Garbage) && type_can(1, Leaf::Push));
  EXPECT_TRUE(type_can(2, Leaf::Transport));
  // The tree's capable types are type_can's.
  for (int l = 0; l < kLeafCount; ++l) {
    const auto leaf = static_cast<Leaf>(l);
    const auto node = std::find_if(tree.nodes.begin(), tree.nodes.end(), [&](const auto& n) { return n.id == to_string(leaf); });
    ASSERT_NE(node, tree.nodes.end()) << to_string(leaf);
    for (int t = 0; t < kTypeCount; ++t) {
      const bool listed = std::find(node->capable_types.begin(), node->capable_types.end(), kTypeIds[t]) != node->capable_types.end();
      EXPECT_EQ(listed, type_can(t, leaf)) << to_string(leaf) << " " << kTypeIds[t];
    }
  }
}

TEST(WorldInvariants, ShortRunsKeepRobotsSitesAndCountsConsistent) {
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    SimConfig c;
    c.arrivals.period = 200.0;  // many sites in a short run
    c.site.deadline = 400.0;
    World world(c, seed);
    Trace trace(false);
    std::vector<model::Point2> previous = world.positions();
    for (int t = 0; t < 3000; ++t) {
      world.begin_step(trace);
      const auto& pos = world.positions();
      ASSERT_EQ(pos.size(), 20U);
      for (std::size_t r = 0; r < pos.size(); ++r) {
        // One place per robot, in the arena, reached at its speed.
        EXPECT_LE(model::distance(previous[r], pos[r]), world.speed(static_cast<int>(r)) + 1e-9);
        EXPECT_TRUE(pos[r].x >= 0 && pos[r].x <= c.width && pos[r].y >= 0 && pos[r].y <= c.height);
        // Each robot is in exactly one sub-network, whose label is a member.
        const int label = world.topology().component[r];
        EXPECT_EQ(world.topology().component[static_cast<std::size_t>(label)], label);
      }
      for (const int id : world.discovered_now()) {
        const Site& s = world.sites()[static_cast<std::size_t>(id)];
        const int f = s.finder;
        ASSERT_GE(f, 0);
        const double range = c.types[static_cast<std::size_t>(world.robots()[static_cast<std::size_t>(f)].type)].sensing_range;
        EXPECT_LE(model::distance(pos[static_cast<std::size_t>(f)], s.centre), range + 1e-9);
        EXPECT_EQ(s.discovered_at, world.now());
      }
      previous = pos;
      world.end_step(trace);
      const WorldStats& st = world.stats();
      ASSERT_LE(st.nct + st.nft, st.sites_issued);
    }
    std::map<SiteStatus, int> by_status;
    for (const Site& s : world.sites()) {
      ++by_status[s.status];
      EXPECT_EQ(s.finder >= 0, s.discovered_at >= 0);
      if (s.status == SiteStatus::Waiting) { EXPECT_LT(s.finder, 0); }
      if (s.status == SiteStatus::Discovered || s.status == SiteStatus::Completed) { EXPECT_GE(s.finder, 0); }
      EXPECT_EQ(s.closed_at >= 0, s.status == SiteStatus::Completed || s.status == SiteStatus::Failed);
      if (s.status == SiteStatus::Failed) { EXPECT_GE(static_cast<double>(s.closed_at), s.deadline); }
      if (s.status != SiteStatus::Failed) { EXPECT_GT(s.deadline, static_cast<double>(world.now())); }
    }
    EXPECT_EQ(by_status[SiteStatus::Failed], world.stats().nft);
    EXPECT_GT(world.stats().sites_discovered, 0);
    EXPECT_GT(world.stats().subnetwork_changes, 0);
  }
}

/// The world alone (no coordination) for `steps` steps at μ₂ = mu2.
WorldStats explore_only(double mu2, int steps) {
  SimConfig c;
  c.comm.mu2 = mu2;
  c.arrivals.period = 500.0;  // many sites, for many discoveries
  World world(c, 3);
  Trace trace(false);
  for (int t = 0; t < steps; ++t) {
    world.begin_step(trace);
    world.end_step(trace);
  }
  return world.stats();
}

TEST(WorldCalibration, ReachAndTeamsAtDiscoveryFollowTheLinkModel) {
  const int n = SimConfig{}.robot_count();
  // Nobody hears anybody: a robot reaches itself (1/n of the team) and its
  // sub-network never holds all three types.
  const WorldStats deaf = explore_only(1e-3, 3000);
  EXPECT_NEAR(deaf.reach_sum / static_cast<double>(deaf.steps), 1.0 / n, 1e-12);
  ASSERT_GT(deaf.sites_discovered, 0);
  EXPECT_EQ(deaf.discoveries_with_every_type, 0);
  // Everybody hears everybody: the whole team, at every discovery.
  const WorldStats loud = explore_only(1e4, 3000);
  EXPECT_NEAR(loud.reach_sum / static_cast<double>(loud.steps), 1.0, 1e-12);
  ASSERT_GT(loud.sites_discovered, 0);
  EXPECT_EQ(loud.discoveries_with_every_type, loud.sites_discovered);
  // In between, monotone in μ₂ (the same positions: motion does not depend on hearing).
  double previous = 0.0;
  for (const double mu2 : {40.0, 80.0, 120.0, 180.0}) {
    const WorldStats s = explore_only(mu2, 3000);
    const double reach = s.reach_sum / static_cast<double>(s.steps);
    EXPECT_GE(reach, previous) << mu2;
    EXPECT_LE(s.discoveries_with_every_type, s.sites_discovered);
    previous = reach;
  }
}

TEST(World, CompletesOnlyDiscoveredSitesBeforeTheirDeadline) {
  SimConfig c;
  c.arrivals.period = 50.0;
  World world(c, 9);
  Trace trace(true);
  int completed = -1;
  for (int t = 0; t < 2000 && completed < 0; ++t) {
    world.begin_step(trace);
    for (const Site& s : world.sites()) {
      if (s.status == SiteStatus::Waiting) { EXPECT_FALSE(world.complete_site(s.id, trace)); }
    }
    if (!world.discovered_now().empty()) {
      completed = world.discovered_now()[0];
      EXPECT_TRUE(world.complete_site(completed, trace));
      EXPECT_FALSE(world.complete_site(completed, trace));  // not twice
    }
    world.end_step(trace);
  }
  ASSERT_GE(completed, 0);
  EXPECT_EQ(world.stats().nct, 1);
  EXPECT_EQ(std::count_if(trace.events().begin(), trace.events().end(), [](const Event& e) { return e.kind == EventKind::SiteCompleted; }), 1);
}

}  // namespace
}  // namespace coba::sim
