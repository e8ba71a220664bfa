// sim/: urgent sites (docs/sim.md, readings A1, A2, M2; issue 19). An
// urgent site whose allocation round is candidate absent (Def. 3) fails at
// allocation once its wait is spent; the defaults keep today's model
// exactly, which the recorded digests below pin down.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "coba/sim/simulation.hpp"

namespace coba::sim {
namespace {

/// The statistics `coba sim` printed before urgency existed, in their order.
const std::vector<std::string> kOldItems = {
    "steps", "sites_issued", "sites_discovered", "nct", "nft", "sites_open", "subnetwork_changes", "mean_subnetworks",
    "auctions", "auctions_allocated", "auctions_candidate_absent", "auctions_failed_other", "bidders", "awards",
    "indirect_awards", "awards_lost", "relays_delivered", "relays_rejected", "reauctions", "tasks_done", "tasks_abandoned",
    "meetings", "subcontracts", "subcontracts_allocated", "reports_sent", "reports_delivered", "reports_retries",
    "notifications_sent", "notifications_delivered", "notifications_retries", "reassignments_sent",
    "reassignments_delivered", "reassignments_retries", "messages_obsolete", "messages_sent", "messages_lost"};

/// FNV-1a over "name=value;" of the old items, every double with the digits
/// that read back to it; and the text itself, for the failure message.
std::pair<std::string, std::string> digest(const RunResult& r) {
  std::string text;
  const auto items = stat_items(r);
  for (const std::string& name : kOldItems) {
    const auto it = std::find_if(items.begin(), items.end(), [&](const auto& p) { return p.first == name; });
    text += it == items.end() ? name + "=missing;" : fmt::format("{}={};", name, it->second);
  }
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return {fmt::format("{:016x}", h), text};
}

struct Recorded {
  double mu2;
  Approach approach;
  std::uint64_t seed;
  const char* digest;
};

/// Recorded from the code before urgency existed (commit ad6dbb4), 12,000
/// steps, a site per ≈ 250 steps (period 2000), Table 1 otherwise.
const std::vector<Recorded> kBefore = {
    {120, Approach::Coba, 1, "6dffc069dd1a741c"},  // nct 37 nft 1
    {120, Approach::Coba, 2, "83355712a73f2289"},  // nct 45 nft 1
    {120, Approach::Coba, 3, "eca0de920e564ed8"},  // nct 42 nft 0
    {120, Approach::TraderBots, 1, "8c70ac7856271fb8"},  // nct 37 nft 1
    {120, Approach::TraderBots, 2, "9bc2ff73d4f6e114"},  // nct 45 nft 1
    {120, Approach::TraderBots, 3, "91ca2621fade18a3"},  // nct 41 nft 0
    {120, Approach::Cobos, 1, "a384973114de84db"},  // nct 39 nft 1
    {120, Approach::Cobos, 2, "14561882d72786e3"},  // nct 44 nft 1
    {120, Approach::Cobos, 3, "caec10ca3a341855"},  // nct 42 nft 0
    {80, Approach::Coba, 1, "a40efd9a2861b748"},  // nct 38 nft 1
    {80, Approach::Coba, 2, "955ea4259d89ba6a"},  // nct 41 nft 1
    {80, Approach::Coba, 3, "f70d33681369a502"},  // nct 39 nft 2
    {80, Approach::TraderBots, 1, "7d3df854d41b0839"},  // nct 35 nft 2
    {80, Approach::TraderBots, 2, "59d985d2db1a00ef"},  // nct 43 nft 1
    {80, Approach::TraderBots, 3, "0ec3399c9b5edf6b"},  // nct 41 nft 1
    {80, Approach::Cobos, 1, "768a26635afd6f34"},  // nct 34 nft 3
    {80, Approach::Cobos, 2, "8563bf24140229de"},  // nct 40 nft 4
    {80, Approach::Cobos, 3, "0807baffc3091cc3"},  // nct 41 nft 0
};

SimConfig recorded_config(double mu2, Approach a) {
  SimConfig c = before_readings(SimConfig{});
  c.comm.mu2 = mu2;
  c.arrivals.period = 2000.0;
  c.approach = a;
  return c;
}

TEST(Urgency, BeforeReadingsGivesTheStatisticsOfTheModelBefore) {
  for (const Recorded& k : kBefore) {
    const RunResult r = run_simulation(recorded_config(k.mu2, k.approach), {.seed = k.seed, .steps = 12000, .trace = false});
    const auto [h, text] = digest(r);
    EXPECT_EQ(h, k.digest) << "mu2 " << k.mu2 << " " << to_string(k.approach) << " seed " << k.seed << ": " << text;
    EXPECT_EQ(r.stats.sites_urgent, 0);
    EXPECT_EQ(r.stats.nft_allocation, 0);
  }
}

/// Robots hear nobody (μ₂ = 1): every site's round lacks two of the three
/// types in the auctioneer's sub-network while the team has them idle
/// elsewhere — candidate absent as Def. 3 defines it. TraderBots: no
/// indirect bids could rescue the round.
SimConfig isolated(double urgent_fraction, std::int64_t urgent_wait) {
  SimConfig c;
  c.comm.mu2 = 1.0;
  c.comm.sigma2_squared = 0.01;
  c.arrivals.period = 1000.0;
  c.approach = Approach::TraderBots;
  c.site.urgent_fraction = urgent_fraction;
  c.site.urgent_wait = urgent_wait;
  return c;
}

struct Observed {
  WorldStats world;
  CoordinationStats coordination;
  std::vector<Site> sites;
  std::vector<Event> events;
  std::int64_t open = 0;  ///< sites neither Completed nor Failed at the end
};

/// Steps world and coordinator by hand, checking after every step that no
/// robot holds a task of a closed site.
Observed observe(const SimConfig& c, std::uint64_t seed, int steps) {
  World world(c, seed);
  Coordinator coordinator(c, c.approach, seed, c.robot_count());
  Trace trace(true);
  for (int t = 0; t < steps; ++t) {
    world.begin_step(trace);
    coordinator.step(world, trace);
    for (int r = 0; r < c.robot_count(); ++r) {
      for (const int id : coordinator.queue(r)) {
        const SiteStatus status = world.sites()[static_cast<std::size_t>(coordinator.task(id).site)].status;
        EXPECT_EQ(status, SiteStatus::Discovered) << "robot " << r << " holds a task of a closed site at step " << world.now();
      }
    }
    world.end_step(trace);
  }
  Observed o{world.stats(), coordinator.stats(), world.sites(), trace.events(), 0};
  for (const Site& s : o.sites) o.open += s.status == SiteStatus::Completed || s.status == SiteStatus::Failed ? 0 : 1;
  return o;
}

std::vector<const Event*> events_of(const Observed& o, int site, EventKind kind) {
  std::vector<const Event*> out;
  for (const Event& e : o.events) {
    if (e.site == site && e.kind == kind) out.push_back(&e);
  }
  return out;
}

TEST(Urgency, AnUrgentSiteWithACandidateAbsentFailsItsRound) {
  const Observed o = observe(isolated(1.0, 0), 5, 6000);
  ASSERT_GT(o.world.sites_discovered, 3);
  EXPECT_EQ(o.world.sites_urgent, o.world.sites_issued);
  EXPECT_GT(o.coordination.absent_def3, 0);
  EXPECT_EQ(o.coordination.auctions_allocated, 0);
  // Every discovered site failed at its first round, at its discovery step.
  EXPECT_EQ(o.world.nft_allocation, o.world.sites_discovered);
  EXPECT_EQ(o.coordination.auctions, o.world.sites_discovered);
  for (const Site& s : o.sites) {
    if (s.discovered_at < 0) continue;
    EXPECT_EQ(s.status, SiteStatus::Failed);
    EXPECT_EQ(s.closed_at, s.discovered_at) << "site " << s.id;
    const auto failed = events_of(o, s.id, EventKind::SiteFailed);
    ASSERT_EQ(failed.size(), 1U);
    EXPECT_EQ(failed[0]->value, 1.0);  // at allocation
    EXPECT_EQ(events_of(o, s.id, EventKind::AuctionOpened).size(), 1U);  // never auctioned again
    EXPECT_TRUE(events_of(o, s.id, EventKind::Awarded).empty());
  }
  EXPECT_EQ(o.world.nft, o.world.nft_allocation + o.world.nft_deadline + o.world.nft_undiscovered);

  // Without the rule (nothing urgent) the same sites wait and are auctioned
  // again until their deadline: none fails at allocation.
  const Observed before = observe(isolated(0.0, 0), 5, 6000);
  EXPECT_EQ(before.world.nft_allocation, 0);
  EXPECT_GT(before.coordination.auctions, before.world.sites_discovered);
  EXPECT_EQ(before.coordination.absent_def3, before.coordination.auctions_candidate_absent);
}

TEST(Urgency, AnUrgentSiteWaitsItsWaitBeforeItFails) {
  const std::int64_t interval = SimConfig{}.coordination.reauction_interval;  // 50
  for (const std::int64_t wait : {std::int64_t{100}, std::int64_t{120}}) {
    const Observed o = observe(isolated(1.0, wait), 5, 6000);
    // Its rounds at d, d + 50, ... are retried; the first at or after d + wait fails it.
    const std::int64_t waited = (wait + interval - 1) / interval * interval;
    std::int64_t checked = 0;
    for (const Site& s : o.sites) {
      if (s.discovered_at < 0 || s.status != SiteStatus::Failed || s.closed_at >= static_cast<std::int64_t>(s.deadline)) continue;
      EXPECT_EQ(s.closed_at - s.discovered_at, waited) << "wait " << wait << " site " << s.id;
      EXPECT_EQ(events_of(o, s.id, EventKind::AuctionFailed).size(), static_cast<std::size_t>(waited / interval + 1));
      ++checked;
    }
    EXPECT_GT(checked, 3) << wait;
    EXPECT_EQ(checked, o.world.nft_allocation);
  }
}

TEST(Urgency, NoCapableRobotInTheWholeTeamIsNotCandidateAbsent) {
  // No TYPE3 at all: nobody can transport, so no round is candidate absent
  // by Def. 3 and no urgent site fails at allocation; they fail by deadline.
  SimConfig c = isolated(1.0, 0);
  c.types[2].count = 0;
  const Observed o = observe(c, 5, 8000);
  EXPECT_GT(o.coordination.no_capable_robot, 0);
  EXPECT_EQ(o.coordination.absent_def3, 0);
  EXPECT_EQ(o.coordination.no_capable_robot, o.coordination.auctions_candidate_absent);
  EXPECT_EQ(o.world.nft_allocation, 0);
  EXPECT_GT(o.world.nft_deadline, 0);
}

TEST(Urgency, CountsAddUpWithUrgencyOnForEveryApproach) {
  for (const Approach a : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    SimConfig c = recorded_config(80.0, a);
    c.site.urgent_fraction = 1.0;
    for (const std::uint64_t seed : {1ULL, 2ULL}) {
      const Observed o = observe(c, seed, 12000);
      const WorldStats& s = o.world;
      EXPECT_EQ(s.nct + s.nft + o.open, s.sites_issued) << to_string(a) << " seed " << seed;
      EXPECT_EQ(s.nft, s.nft_allocation + s.nft_deadline + s.nft_undiscovered);
      EXPECT_EQ(o.coordination.absent_def3 + o.coordination.no_capable_robot, o.coordination.auctions_candidate_absent);
      std::int64_t at_allocation = 0, failed = 0;
      for (const Event& e : o.events) {
        failed += e.kind == EventKind::SiteFailed ? 1 : 0;
        at_allocation += e.kind == EventKind::SiteFailed && e.value == 1.0 ? 1 : 0;
      }
      EXPECT_EQ(failed, s.nft);
      EXPECT_EQ(at_allocation, s.nft_allocation);
      EXPECT_LE(s.nft_allocation, o.coordination.absent_def3);
    }
  }
}

TEST(Urgency, RunsWithUrgencyAreDeterministicPerSeed) {
  for (const Approach a : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    SimConfig c = recorded_config(80.0, a);
    c.site.urgent_fraction = 0.5;
    c.site.urgent_wait = 60;
    const RunOptions opt{.seed = 11, .steps = 8000, .trace = true};
    const RunResult x = run_simulation(c, opt);
    const RunResult y = run_simulation(c, opt);
    ASSERT_FALSE(x.trace.events().empty());
    EXPECT_EQ(x.trace.events(), y.trace.events()) << to_string(a);
    EXPECT_EQ(stat_items(x), stat_items(y)) << to_string(a);
  }
}

bool same(model::Point2 a, model::Point2 b) { return a.x == b.x && a.y == b.y; }

TEST(Urgency, TheSitesDrawnAreTheSameWithAndWithoutUrgency) {
  // The world alone (no coordination moves robots): the same sites arrive at
  // the same steps, places, leaves and durations; only the flag differs.
  for (const double fraction : {0.5, 1.0}) {
    SimConfig plain = recorded_config(120.0, Approach::Coba);
    SimConfig urgent = plain;
    urgent.site.urgent_fraction = fraction;
    urgent.site.urgent_wait = 30;
    World p(plain, 9), u(urgent, 9);
    Trace tp(false), tu(false);
    for (int t = 0; t < 20000; ++t) {
      p.begin_step(tp);
      u.begin_step(tu);
      p.end_step(tp);
      u.end_step(tu);
    }
    ASSERT_EQ(p.sites().size(), u.sites().size());
    ASSERT_GT(p.sites().size(), 40U);
    std::size_t flagged = 0;
    for (std::size_t k = 0; k < p.sites().size(); ++k) {
      const Site& a = p.sites()[k];
      const Site& b = u.sites()[k];
      EXPECT_EQ(a.arrival, b.arrival);
      EXPECT_EQ(a.deadline, b.deadline);
      EXPECT_TRUE(same(a.centre, b.centre)) << "site " << k;
      for (std::size_t l = 0; l < kLeafCount; ++l) EXPECT_TRUE(same(a.location[l], b.location[l])) << "site " << k << " leaf " << l;
      EXPECT_EQ(a.duration, b.duration);
      EXPECT_EQ(a.discovered_at, b.discovered_at);
      EXPECT_FALSE(a.urgent);
      flagged += b.urgent ? 1 : 0;
    }
    if (fraction == 1.0) {
      EXPECT_EQ(flagged, u.sites().size());
    } else {
      EXPECT_GT(flagged, u.sites().size() / 4);
      EXPECT_LT(flagged, u.sites().size() * 3 / 4);
    }
    EXPECT_EQ(static_cast<std::int64_t>(flagged), u.stats().sites_urgent);
  }
  // And in full runs the arrivals are the same events.
  SimConfig plain = recorded_config(80.0, Approach::TraderBots);
  SimConfig urgent = plain;
  urgent.site.urgent_fraction = 1.0;
  const auto arrivals = [](const RunResult& r) {
    std::vector<Event> out;
    for (const Event& e : r.trace.events()) {
      if (e.kind == EventKind::SiteArrived) out.push_back(e);
    }
    return out;
  };
  const RunResult x = run_simulation(plain, {.seed = 4, .steps = 12000, .trace = true});
  const RunResult y = run_simulation(urgent, {.seed = 4, .steps = 12000, .trace = true});
  EXPECT_EQ(arrivals(x), arrivals(y));
  EXPECT_EQ(x.stats.sites_issued, y.stats.sites_issued);
}

}  // namespace
}  // namespace coba::sim
