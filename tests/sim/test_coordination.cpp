// sim/coordination: the invariants of the issue on short runs of every
// approach — an award only to a robot that hears the auction or through an
// acquaintance, one current task per robot, counts that add up — and that
// indirect awards happen when communication is poor.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "coba/sim/coordination.hpp"
#include "coba/sim/simulation.hpp"

namespace coba::sim {
namespace {

/// Many sites, short deadlines, and (with mu2 = 80) a fragmented network.
SimConfig busy_config(double mu2) {
  SimConfig c;
  c.arrivals = {8.0, 500.0};
  c.site.deadline = 900.0;
  c.comm.mu2 = mu2;
  return c;
}

struct Checked {
  CoordinationStats stats;
  WorldStats world;
};

/// Steps the world and the coordinator, checking every invariant each step.
Checked run_checked(const SimConfig& c, Approach approach, std::uint64_t seed, int steps) {
  World world(c, seed);
  Coordinator coordinator(c, approach, seed, c.robot_count());
  Trace trace(false);
  const std::string rerun = fmt::format("seed {} approach {} mu2 {}", seed, to_string(approach), c.comm.mu2);
  for (int t = 0; t < steps; ++t) {
    world.begin_step(trace);
    coordinator.step(world, trace);
    for (const AwardRecord& a : coordinator.awards_now()) {
      const Topology& topo = world.topology();
      switch (a.kind) {
        case model::WinnerKind::Reserve: EXPECT_EQ(a.robot, a.auctioneer) << rerun; break;
        case model::WinnerKind::Direct:
          EXPECT_TRUE(topo.same_subnetwork(a.auctioneer, a.robot)) << rerun << " step " << world.now();
          EXPECT_EQ(a.robot, a.executor);
          break;
        case model::WinnerKind::Indirect:
          EXPECT_EQ(approach, Approach::Coba) << rerun;
          EXPECT_TRUE(topo.same_subnetwork(a.auctioneer, a.robot)) << rerun << " step " << world.now();
          EXPECT_FALSE(topo.same_subnetwork(a.auctioneer, a.executor)) << rerun;
          EXPECT_GT(a.degree, 0.0) << rerun;
          EXPECT_EQ(a.degree, coordinator.acquaintances().degree(a.robot, a.executor));
          break;
      }
      EXPECT_EQ(world.sites()[static_cast<std::size_t>(a.site)].finder, a.auctioneer);
    }
    // Each robot acts on at most one task, the front of its queue, which is
    // its own (as executor, or as relay while relaying).
    for (int r = 0; r < c.robot_count(); ++r) {
      const auto& q = coordinator.queue(r);
      EXPECT_EQ(world.robots()[static_cast<std::size_t>(r)].task, q.empty() ? -1 : q.front()) << rerun;
      for (const int id : q) {
        const Task& task = coordinator.task(id);
        EXPECT_TRUE(task.phase != TaskPhase::Done && task.phase != TaskPhase::Abandoned) << rerun;
        EXPECT_EQ(task.phase == TaskPhase::Relaying ? task.relay : task.executor, r) << rerun;
        EXPECT_EQ(world.sites()[static_cast<std::size_t>(task.site)].status, SiteStatus::Discovered) << rerun << " step " << world.now();
      }
    }
    world.end_step(trace);
    EXPECT_LE(world.stats().nct + world.stats().nft, world.stats().sites_issued);
  }
  for (const Site& s : world.sites()) {
    if (s.status == SiteStatus::Completed) {
      EXPECT_LE(static_cast<double>(s.closed_at), s.deadline);
    }
  }
  return {coordinator.stats(), world.stats()};
}

TEST(Coordination, InvariantsHoldForEveryApproach) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    for (const double mu2 : {80.0, 120.0}) {
      const Checked r = run_checked(busy_config(mu2), approach, 3, 4000);
      EXPECT_GT(r.world.nct, 0) << to_string(approach) << " " << mu2;
      EXPECT_GT(r.stats.auctions_allocated, 0);
      EXPECT_LE(r.stats.tasks_done + r.stats.tasks_abandoned, r.stats.awards);
      EXPECT_EQ(r.stats.messages.sent, r.stats.messages.delivered + r.stats.messages.lost);
      if (approach != Approach::Coba) {
        EXPECT_EQ(r.stats.indirect_awards, 0);
      }
    }
  }
}

TEST(Coordination, PoorCommunicationMakesIndirectAwardsThatRelaysDeliver) {
  std::int64_t indirect = 0, delivered = 0;
  for (const std::uint64_t seed : {1ULL, 2ULL}) {
    const Checked r = run_checked(busy_config(80.0), Approach::Coba, seed, 6000);
    indirect += r.stats.indirect_awards;
    delivered += r.stats.relays_delivered;
    EXPECT_LE(r.stats.relays_delivered + r.stats.relays_rejected, r.stats.indirect_awards);
  }
  EXPECT_GT(indirect, 0);
  EXPECT_GT(delivered, 0);
}

TEST(Coordination, RunsAreDeterministicPerSeedWithEveryApproach) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    SimConfig c = busy_config(90.0);
    c.approach = approach;
    const RunOptions opt{.seed = 11, .steps = 3000, .trace = true};
    const RunResult a = run_simulation(c, opt), b = run_simulation(c, opt);
    EXPECT_EQ(a.trace.events(), b.trace.events()) << to_string(approach);
    EXPECT_EQ(stat_items(a), stat_items(b)) << to_string(approach);
    EXPECT_GT(a.stats.nct, 0) << to_string(approach);
  }
}

TEST(Coordination, ApproachNamesRoundTrip) {
  for (const Approach a : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    Approach parsed{};
    ASSERT_TRUE(parse_approach(to_string(a), parsed));
    EXPECT_EQ(parsed, a);
  }
  Approach unused{};
  EXPECT_FALSE(parse_approach("greedy", unused));
}


// Algorithm 1 on departure: robot 1 leaves {0, 1, 2} for {3}. The robots it
// leaves (0, 2) learn its acquaintance 4 (the departure broadcast), then 3
// learns 0, 2 and 4 (the arrival). Before the fix only the arrival happened,
// so 0 and 2 never heard of 4.
TEST(Acquaintances, ARobotThatLeavesBroadcastsToTheSubnetworkItLeaves) {
  const CommConfig comm{.mu2 = 10.0, .sigma2_squared = 1.0};
  // Robot 4 far from everyone throughout; robot 1 moves from near 0 and 2 to near 3.
  const Topology before = compute_topology({{0, 0}, {5, 0}, {10, 0}, {100, 0}, {300, 300}}, comm);
  const Topology after = compute_topology({{0, 0}, {95, 0}, {10, 0}, {100, 0}, {300, 300}}, comm);
  ASSERT_TRUE(before.same_subnetwork(0, 1) && before.same_subnetwork(1, 2) && !before.same_subnetwork(1, 3));
  ASSERT_TRUE(after.same_subnetwork(1, 3) && !after.same_subnetwork(0, 1) && after.same_subnetwork(0, 2));

  const heuristic::AcquaintanceParams params{300.0, 20.0, 0.2};
  heuristic::AcquaintanceNetwork network(5, params);
  ASSERT_TRUE(network.meet(1, {4}, 2.0).ok());  // 1 met 4 at t = 2
  // Robots 0 and 2 changed too (1 left them), and 3 (1 joined it).
  const std::vector<int> changed = {0, 1, 2, 3};
  heuristic::AcquaintanceNetwork expected = network;
  const int meetings = exchange_on_changes(network, before, after, changed, 10.0);

  // The same as the calls Algorithm 1 prescribes, in this order.
  ASSERT_TRUE(expected.meet(0, {1}, 10.0).ok());     // 0 departs from 1
  ASSERT_TRUE(expected.meet(0, {0, 2}, 10.0).ok());  // and is (still) with 2
  ASSERT_TRUE(expected.meet(1, {0, 2}, 10.0).ok());  // 1 departs from 0 and 2
  ASSERT_TRUE(expected.meet(1, {1, 3}, 10.0).ok());  // and arrives at 3
  ASSERT_TRUE(expected.meet(2, {1}, 10.0).ok());
  ASSERT_TRUE(expected.meet(2, {0, 2}, 10.0).ok());
  ASSERT_TRUE(expected.meet(3, {1, 3}, 10.0).ok());  // 3 left nobody
  EXPECT_EQ(meetings, 7);
  EXPECT_EQ(network.matrix(), expected.matrix());

  EXPECT_GT(network.degree(0, 4), 0.0);  // learnt on 1's departure
  EXPECT_GT(network.degree(2, 4), 0.0);
  EXPECT_GT(network.degree(3, 4), 0.0);  // learnt on 1's arrival
  EXPECT_GT(network.degree(3, 0), 0.0);
  EXPECT_EQ(network.established(0, 4), network.established(1, 4));  // on the source's curve (t = 2)

  // Arrival alone (the old behaviour) would leave 0 and 2 ignorant of 4.
  heuristic::AcquaintanceNetwork arrival_only(5, params);
  ASSERT_TRUE(arrival_only.meet(1, {4}, 2.0).ok());
  for (const int r : changed) ASSERT_TRUE(arrival_only.meet(r, after.members_of(r), 10.0).ok());
  EXPECT_EQ(arrival_only.degree(0, 4), 0.0);
}

TEST(Acquaintances, NoMeetingForARobotAloneBeforeAndAfter) {
  const CommConfig comm{.mu2 = 10.0, .sigma2_squared = 1.0};
  const Topology alone = compute_topology({{0, 0}, {100, 100}}, comm);
  heuristic::AcquaintanceNetwork network(2, {300.0, 20.0, 0.2});
  EXPECT_EQ(exchange_on_changes(network, alone, alone, {0, 1}, 5.0), 0);
  EXPECT_EQ(network.degree(0, 1), 0.0);
}

}  // namespace
}  // namespace coba::sim
