// sim/coordination: the invariants of the issue on short runs of every
// approach — an award only to a robot that hears the auction or through an
// acquaintance, one current task per robot, counts that add up — that
// indirect awards happen when communication is poor, that a waiting leaf
// starts only once its robot was told of its predecessors (§4.1), and that a
// rejected indirect award is subcontracted by its relay (§4.2).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <map>
#include <set>
#include <utility>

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
  std::int64_t subcontract_awards = 0;
};

/// Steps the world and the coordinator, checking every invariant each step.
Checked run_checked(const SimConfig& c, Approach approach, std::uint64_t seed, int steps) {
  World world(c, seed);
  Coordinator coordinator(c, approach, seed, c.robot_count());
  Trace trace(true);
  const std::string rerun = fmt::format("seed {} approach {} mu2 {}", seed, to_string(approach), c.comm.mu2);
  std::int64_t subcontract_awards = 0;
  std::size_t seen = 0;
  for (int t = 0; t < steps; ++t) {
    world.begin_step(trace);
    coordinator.step(world, trace);
    // (site, relay) of the indirect awards rejected at this step.
    std::set<std::pair<int, int>> rejected_now;
    for (; seen < trace.events().size(); ++seen) {
      const Event& e = trace.events()[seen];
      if (e.kind == EventKind::AwardRejected) rejected_now.insert({e.site, e.other});
    }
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
      // A site's auction is its finder's; a subcontract is the auction of the
      // relay whose award was just rejected, so the checks above apply to it.
      if (a.subcontract) {
        EXPECT_TRUE(rejected_now.contains({a.site, a.auctioneer})) << rerun << " step " << world.now();
        ++subcontract_awards;
      } else {
        EXPECT_EQ(world.sites()[static_cast<std::size_t>(a.site)].finder, a.auctioneer);
      }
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
        if (task.phase == TaskPhase::Working) {
          for (int l = 0; l < kLeafCount; ++l) {
            EXPECT_TRUE(!task.awaits[static_cast<std::size_t>(l)] || task.told_done[static_cast<std::size_t>(l)]) << rerun;
          }
        }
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
  return {coordinator.stats(), world.stats(), subcontract_awards};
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

/// The order the site's constraints impose, as docs/sim.md states it:
/// find before clear (garbage, obstacles or push) before transport.
int stage_of(int leaf) {
  return leaf == static_cast<int>(Leaf::Find) ? 0 : leaf == static_cast<int>(Leaf::Transport) ? 2 : 1;
}

/// Replays a trace: at each task-started, the starting robot must have had a
/// `notified` event for every leaf of the site's current allocation (the
/// `awarded` leaves since the site's last auction-opened) of an earlier
/// stage, since that allocation began. Returns the number of predecessors so
/// checked.
int check_started_after_notifications(const Trace& trace, const std::string& rerun) {
  std::map<int, std::set<int>> allocation;              // site → awarded leaves of its current round
  std::map<std::pair<int, int>, std::set<int>> told;    // (site, robot) → leaves it was told are done
  int checked = 0;
  for (const Event& e : trace.events()) {
    const int leaf = static_cast<int>(e.value);
    switch (e.kind) {
      case EventKind::AuctionOpened:
        allocation[e.site].clear();
        std::erase_if(told, [&](const auto& kv) { return kv.first.first == e.site; });
        break;
      case EventKind::Awarded: allocation[e.site].insert(leaf); break;
      case EventKind::Notified: told[{e.site, e.robot}].insert(leaf); break;
      case EventKind::TaskStarted:
        for (const int p : allocation[e.site]) {
          if (stage_of(p) >= stage_of(leaf)) continue;
          EXPECT_TRUE(told[std::make_pair(e.site, e.robot)].contains(p))
              << rerun << ": robot " << e.robot << " started leaf " << leaf << " of site " << e.site << " at step " << e.step
              << " untold of leaf " << p;
          ++checked;
        }
        break;
      default: break;
    }
  }
  return checked;
}

TEST(Accountability, AWaitingTaskStartsOnlyAfterItsRobotIsToldOfEachPredecessor) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    for (const double mu2 : {80.0, 120.0}) {
      SimConfig c = busy_config(mu2);
      c.approach = approach;
      int checked = 0;
      for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
        const RunResult r = run_simulation(c, {.seed = seed, .steps = 3000, .trace = true});
        checked += check_started_after_notifications(r.trace, fmt::format("seed {} approach {} mu2 {}", seed, to_string(approach), mu2));
      }
      EXPECT_GT(checked, 0) << to_string(approach) << " " << mu2;
    }
  }
}

TEST(Accountability, PerfectCommunicationDeliversEveryReportOnItsFirstTry) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    const Checked r = run_checked(busy_config(1e6), approach, 4, 3000);  // one sub-network, no loss
    EXPECT_EQ(r.stats.messages.lost, 0);
    EXPECT_GT(r.stats.reports.sent, 0) << to_string(approach);
    EXPECT_EQ(r.stats.reports.delivered, r.stats.reports.sent) << to_string(approach);
    EXPECT_EQ(r.stats.reports.retries, 0) << to_string(approach);
    EXPECT_GT(r.stats.notifications.sent, 0) << to_string(approach);
    EXPECT_EQ(r.stats.notifications.retries, 0) << to_string(approach);
    EXPECT_GT(r.world.nct, 0);
  }
}

TEST(Accountability, PoorCommunicationRetriesReportsAndStillCompletesSites) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    const Checked r = run_checked(busy_config(80.0), approach, 5, 3000);
    EXPECT_GT(r.stats.reports.retries, 0) << to_string(approach);
    EXPECT_GT(r.stats.reports.delivered, 0) << to_string(approach);
    EXPECT_LE(r.stats.reports.delivered, r.stats.reports.sent);
    EXPECT_LE(r.stats.notifications.delivered, r.stats.notifications.sent);
    EXPECT_GT(r.world.nct, 0) << to_string(approach);
  }
}

// The award checks of run_checked apply to subcontract awards with the relay
// as auctioneer (its sub-network, or its acquaintance for an indirect one).
TEST(Subcontracting, ARejectedIndirectAwardIsAuctionedAgainByItsRelay) {
  std::int64_t subcontracts = 0, allocated = 0;
  for (const std::uint64_t seed : {1ULL, 2ULL}) {
    const Checked r = run_checked(busy_config(80.0), Approach::Coba, seed, 4000);
    EXPECT_EQ(r.stats.subcontracts, r.stats.relays_rejected) << "seed " << seed;
    EXPECT_EQ(r.subcontract_awards, r.stats.subcontracts_allocated) << "seed " << seed;
    subcontracts += r.stats.subcontracts;
    allocated += r.stats.subcontracts_allocated;
  }
  EXPECT_GT(subcontracts, 0);
  EXPECT_GT(allocated, 0);
}

TEST(Subcontracting, RunsWithSubcontractsAndRetriesAreDeterministic) {
  SimConfig c = busy_config(80.0);
  const RunOptions opt{.seed = 1, .steps = 4000, .trace = true};
  const RunResult a = run_simulation(c, opt), b = run_simulation(c, opt);
  EXPECT_EQ(a.trace.events(), b.trace.events());
  EXPECT_EQ(stat_items(a), stat_items(b));
  EXPECT_GT(a.coordination.subcontracts, 0);
  EXPECT_GT(a.coordination.reports.retries, 0);
}

/// busy_config() with busy robots bidding and relaying (readings A4–A6:
/// the defaults, spelt out so the tests keep them).
SimConfig busy_bidding_config(double mu2) {
  SimConfig c = busy_config(mu2);
  c.coordination.busy_bidders = true;
  c.coordination.busy_relays = true;
  return c;
}

TEST(BusyRobots, InvariantsHoldWithBusyBiddersAndRelaysAndWithSections) {
  for (const Approach approach : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    for (const double mu2 : {80.0, 120.0}) {
      SimConfig c = busy_bidding_config(mu2);
      const Checked busy = run_checked(c, approach, 5, 3000);
      EXPECT_GT(busy.world.nct, 0) << to_string(approach) << " " << mu2;
      EXPECT_GT(busy.stats.busy_bids, 0) << to_string(approach) << " " << mu2;
      if (approach != Approach::Coba) {
        EXPECT_EQ(busy.stats.indirect_awards, 0);
      }
      c.comm.sections = {2, 2};
      const Checked sectioned = run_checked(c, approach, 5, 3000);
      EXPECT_GT(sectioned.world.nct, 0) << to_string(approach) << " " << mu2 << " sections 2x2";
    }
  }
}

/// Steps `world` and `coordinator` until `found()` holds after a step's
/// coordination; false if it never does within `steps`.
template <typename Found>
bool step_until(World& world, Coordinator& coordinator, int steps, Found found) {
  Trace trace(false);
  for (int t = 0; t < steps; ++t) {
    world.begin_step(trace);
    coordinator.step(world, trace);
    if (found()) return true;
    world.end_step(trace);
  }
  return false;
}

/// A robot whose queue `fits` and another robot of its sub-network: true
/// and both set, or false.
template <typename Fits>
bool busy_with_mate(const World& world, const Coordinator& coordinator, Fits fits, int& busy, int& mate) {
  for (int r = 0; r < static_cast<int>(world.robots().size()); ++r) {
    if (!fits(coordinator.queue(r))) continue;
    for (const int m : world.topology().members_of(r)) {
      if (m == r) continue;
      busy = r;
      mate = m;
      return true;
    }
  }
  return false;
}

TEST(BusyRobots, ABusyRobotBidsOnInsertingTheLeafAfterItsCommitments) {
  const SimConfig c = busy_bidding_config(120.0);
  int checked_bids = 0, later_than_idle = 0;
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    World world(c, seed);
    Coordinator coordinator(c, Approach::Coba, seed, c.robot_count());
    const std::string rerun = fmt::format("seed {}", seed);
    // A robot with exactly one commitment, a leaf it travels to, with a
    // sub-network mate to auction to it.
    int busy = -1, auctioneer = -1;
    const auto one_leaf_to_reach = [&](const std::deque<int>& q) {
      return q.size() == 1 && coordinator.task(q.front()).phase == TaskPhase::Travelling && coordinator.task(q.front()).relay < 0;
    };
    const bool found =
        step_until(world, coordinator, 6000, [&] { return busy_with_mate(world, coordinator, one_leaf_to_reach, busy, auctioneer); });
    ASSERT_TRUE(found) << rerun;
    const Task& task = coordinator.task(coordinator.queue(busy).front());
    const Site& own_site = world.sites()[static_cast<std::size_t>(task.site)];
    const model::Point2 here = world.positions()[static_cast<std::size_t>(busy)];
    const model::Point2 there = own_site.location[static_cast<std::size_t>(task.leaf)];
    const double speed = world.speed(busy);
    const double now = static_cast<double>(world.now());
    // By hand: travel there, wait for the planned start, work.
    const double ready = std::max(now + model::distance(here, there) / speed, task.planned_start) + task.work_left - now;
    const Coordinator::Commitments plan = coordinator.commitments_of(world, busy);
    EXPECT_NEAR(plan.ready, ready, 1e-9) << rerun;
    EXPECT_TRUE(plan.end.x == there.x && plan.end.y == there.y) << rerun;

    // An auction of the busy robot's own site's tree (any site would do).
    const Coordinator::AuctionInstance auction =
        coordinator.auction_instance(world, auctioneer, {auctioneer, busy}, site_task_tree(own_site, now), "probe");
    const int type = world.robots()[static_cast<std::size_t>(busy)].type;
    for (const model::Bid& bid : auction.instance.bids) {
      if (bid.robot != "r" + std::to_string(busy) || bid.indirect()) continue;
      Leaf leaf{};
      bool is_leaf = false;
      for (int l = 0; l < kLeafCount; ++l) {
        if (bid.node == to_string(static_cast<Leaf>(l))) {
          leaf = static_cast<Leaf>(l);
          is_leaf = true;
        }
      }
      ASSERT_TRUE(is_leaf) << bid.node;
      const model::Point2 loc = own_site.location[static_cast<std::size_t>(leaf)];
      const double travel = model::distance(there, loc) / speed;
      const double work = own_site.duration[static_cast<std::size_t>(leaf)] * c.types[static_cast<std::size_t>(type)].work_factor;
      EXPECT_NEAR(bid.earliest_start, ready + travel, 1e-6) << rerun << " " << bid.node;
      EXPECT_NEAR(bid.cost, travel + work, 1e-6) << rerun << " " << bid.node;
      // Priced as if idle, it could start as soon as it got there from here.
      if (bid.earliest_start > model::distance(here, loc) / speed + 1e-6) ++later_than_idle;
      ++checked_bids;
    }
    EXPECT_GE(auction.busy_bids, 1) << rerun;
  }
  EXPECT_GT(checked_bids, 0);
  EXPECT_EQ(later_than_idle, checked_bids);
}

TEST(BusyRobots, WithoutTheSwitchesABusyRobotNeitherBidsNorRelays) {
  const SimConfig c = before_readings(busy_config(120.0));
  World world(c, 2);
  Coordinator coordinator(c, Approach::Coba, 2, c.robot_count());
  int busy = -1, auctioneer = -1;
  const auto holds_work = [](const std::deque<int>& q) { return !q.empty(); };
  ASSERT_TRUE(step_until(world, coordinator, 6000, [&] { return busy_with_mate(world, coordinator, holds_work, busy, auctioneer); }));
  EXPECT_FALSE(coordinator.may_take_part(busy));
  const Site& site = world.sites()[static_cast<std::size_t>(coordinator.task(coordinator.queue(busy).front()).site)];
  const Coordinator::AuctionInstance auction =
      coordinator.auction_instance(world, auctioneer, {auctioneer, busy}, site_task_tree(site, static_cast<double>(world.now())), "probe");
  for (const model::Bid& bid : auction.instance.bids) EXPECT_NE(bid.robot, "r" + std::to_string(busy)) << bid.node;
  EXPECT_EQ(auction.busy_bids, 0);
}

TEST(AuctioneerRelays, TheAuctioneerCanWinThroughAnAcquaintance) {
  SimConfig c = busy_bidding_config(80.0);  // a fragmented network
  c.coordination.auctioneer_relays = true;
  std::int64_t by_auctioneer = 0;
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    World world(c, seed);
    Coordinator coordinator(c, Approach::Coba, seed, c.robot_count());
    (void)step_until(world, coordinator, 4000, [&] {
      for (const AwardRecord& a : coordinator.awards_now()) {
        if (a.kind != model::WinnerKind::Indirect || a.robot != a.auctioneer) continue;
        ++by_auctioneer;
        EXPECT_FALSE(world.topology().same_subnetwork(a.auctioneer, a.executor)) << "seed " << seed;
        EXPECT_GT(a.degree, 0.0) << "seed " << seed;
      }
      return false;
    });
    // Without the switch it never relays, on the same seeds.
    SimConfig off = c;
    off.coordination.auctioneer_relays = false;
    World world_off(off, seed);
    Coordinator coordinator_off(off, Approach::Coba, seed, off.robot_count());
    (void)step_until(world_off, coordinator_off, 4000, [&] {
      for (const AwardRecord& a : coordinator_off.awards_now()) {
        EXPECT_FALSE(a.kind == model::WinnerKind::Indirect && a.robot == a.auctioneer) << "seed " << seed;
      }
      return false;
    });
  }
  EXPECT_GT(by_auctioneer, 0);
  // The invariants of every run hold with it (indirect awards reach their
  // executors through the relay, here the auctioneer itself).
  const Checked checked = run_checked(c, Approach::Coba, 2, 3000);
  EXPECT_GT(checked.world.nct, 0);
}

/// Awards of a whole `sweep` (garbage and obstacles) to one robot that is
/// not the auctioneer, made at the same step: only an inner-node bid (eq. 1's
/// c^val) can win both, since a bidder wins at most one award a round.
/// Checks that the two are planned one after the other.
int serial_sweeps(const SimConfig& c, Approach approach, std::uint64_t seed, int steps) {
  World world(c, seed);
  Coordinator coordinator(c, approach, seed, c.robot_count());
  int found = 0;
  (void)step_until(world, coordinator, steps, [&] {
    for (int r = 0; r < c.robot_count(); ++r) {
      const Task* garbage = nullptr;
      const Task* obstacles = nullptr;
      for (const int id : coordinator.queue(r)) {
        const Task& t = coordinator.task(id);
        if (t.assigned_at != world.now() || t.executor != r || world.sites()[static_cast<std::size_t>(t.site)].finder == r) continue;
        if (t.leaf == Leaf::Garbage) garbage = &t;
        if (t.leaf == Leaf::Obstacles) obstacles = &t;
      }
      if (garbage == nullptr || obstacles == nullptr || garbage->site != obstacles->site) continue;
      ++found;
      const Task& first = garbage->planned_start <= obstacles->planned_start ? *garbage : *obstacles;
      const Task& second = &first == garbage ? *obstacles : *garbage;
      EXPECT_GE(second.planned_start, first.planned_start + first.duration - 1e-9) << "seed " << seed << " step " << world.now();
    }
    return false;
  });
  return found;
}

TEST(InnerBids, CobaWinsAWholeSubtreeAndDoesItsLeavesOneAfterAnother) {
  SimConfig c = busy_bidding_config(120.0);
  c.site.push = {900.0, 1000.0};  // pushing costs more than sweeping: sweep bids win
  int with = 0;
  for (const std::uint64_t seed : {1ULL, 2ULL}) with += serial_sweeps(c, Approach::Coba, seed, 4000);
  EXPECT_GT(with, 0);
  SimConfig leaves_only = c;
  leaves_only.coordination.inner_bids = false;
  EXPECT_EQ(serial_sweeps(leaves_only, Approach::Coba, 1, 4000), 0);
  EXPECT_EQ(serial_sweeps(c, Approach::TraderBots, 1, 4000), 0);  // the baselines trade leaves
  const Checked checked = run_checked(c, Approach::Coba, 3, 3000);
  EXPECT_GT(checked.world.nct, 0);
}

TEST(BusyRobots, ABaselineNeverUsesAnAcquaintance) {
  for (const Approach approach : {Approach::TraderBots, Approach::Cobos}) {
    const SimConfig c = busy_bidding_config(80.0);
    World world(c, 4);
    Coordinator coordinator(c, approach, 4, c.robot_count());
    ASSERT_TRUE(step_until(world, coordinator, 3000, [&] { return coordinator.stats().awards > 0; }));
    // Every robot of the team in one auction: the whole acquaintance
    // network is known, yet a baseline sees none of it.
    std::vector<int> everyone;
    for (int r = 0; r < c.robot_count(); ++r) everyone.push_back(r);
    const Site& site = world.sites().front();
    const Coordinator::AuctionInstance auction =
        coordinator.auction_instance(world, 0, everyone, site_task_tree(site, static_cast<double>(world.now())), "probe");
    const auto n = static_cast<Eigen::Index>(everyone.size());
    EXPECT_TRUE(auction.instance.acquaintance.isApprox(Eigen::MatrixXd::Identity(n, n))) << to_string(approach);
    for (const model::Bid& bid : auction.instance.bids) EXPECT_FALSE(bid.indirect()) << to_string(approach);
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
