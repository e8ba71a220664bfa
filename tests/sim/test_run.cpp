// sim/simulation: determinism per seed, parallel runs equal serial ones, the
// trace format, the counts' invariants.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "coba/sim/report.hpp"
#include "coba/sim/simulation.hpp"

namespace coba::sim {
namespace {

SimConfig busy_config() {
  SimConfig c;
  c.arrivals.period = 500.0;
  c.site.deadline = 600.0;
  return c;
}

std::string trace_text(const RunResult& r, const SimConfig& c) {
  std::ostringstream out;
  write_trace(out, r.trace, c);
  return out.str();
}

TEST(Run, SameSeedSameTraceOtherSeedOtherTrace) {
  const SimConfig c = busy_config();
  const RunOptions opt{.seed = 42, .steps = 5000, .trace = true};
  const RunResult a = run_simulation(c, opt);
  const RunResult b = run_simulation(c, opt);
  ASSERT_FALSE(a.trace.events().empty());
  EXPECT_EQ(a.trace.events(), b.trace.events());
  EXPECT_EQ(trace_text(a, c), trace_text(b, c));
  EXPECT_EQ(stat_items(a), stat_items(b));
  RunOptions other = opt;
  other.seed = 43;
  EXPECT_NE(run_simulation(c, other).trace.events(), a.trace.events());
}

TEST(Run, ParallelRunsEqualSerialRuns) {
  const SimConfig c = busy_config();
  const std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  const auto parallel = run_many(c, seeds, 3000, 2);
  ASSERT_EQ(parallel.size(), seeds.size());
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const RunResult serial = run_simulation(c, {.seed = seeds[k], .steps = 3000, .trace = false});
    EXPECT_EQ(stat_items(parallel[k]), stat_items(serial)) << seeds[k];
  }
}

TEST(Run, CountsAddUp) {
  const SimConfig c = busy_config();
  std::int64_t open = 0;
  for (const std::uint64_t seed : {7ULL, 8ULL, 9ULL}) {
    const RunResult r = run_simulation(c, {.seed = seed, .steps = 6000, .trace = true});
    const WorldStats& s = r.stats;
    EXPECT_EQ(s.steps, 6000);
    // Every site issued is completed, failed or still open (counted from the
    // sites' status, apart from the counters).
    EXPECT_EQ(s.nct + s.nft + r.sites_open, s.sites_issued);
    open += r.sites_open;
    EXPECT_LE(s.sites_discovered, s.sites_issued);
    const auto count = [&](EventKind k) {
      return std::count_if(r.trace.events().begin(), r.trace.events().end(), [&](const Event& e) { return e.kind == k; });
    };
    EXPECT_EQ(count(EventKind::SiteArrived), s.sites_issued);
    EXPECT_EQ(count(EventKind::SiteDiscovered), s.sites_discovered);
    EXPECT_EQ(count(EventKind::SiteCompleted), s.nct);
    EXPECT_EQ(count(EventKind::SiteFailed), s.nft);
    EXPECT_EQ(count(EventKind::SubnetworkChanged), s.subnetwork_changes);
    EXPECT_GT(r.coordination.busy_bids, 0);  // busy robots bid (readings A4–A6)
    EXPECT_EQ(run_simulation(before_readings(c), {.seed = seed, .steps = 2000, .trace = false}).coordination.busy_bids, 0);
  }
  EXPECT_GT(open, 0);  // some sites are open at the end, or the first check tests nothing
}

TEST(Run, TheHeadlineIsTheRunsStatistics) {
  const SimConfig c = busy_config();
  const RunResult r = run_simulation(c, {.seed = 7, .steps = 6000, .trace = false});
  const Headline h = headline(r);
  EXPECT_EQ(h.steps, 6000);
  EXPECT_EQ(h.nct, r.stats.nct);
  EXPECT_EQ(h.nft, r.stats.nft);
  EXPECT_EQ(h.open, r.sites_open);
  EXPECT_EQ(h.nct + h.nft + h.open, h.sites_issued);
  ASSERT_TRUE(h.success_pct.has_value());
  EXPECT_DOUBLE_EQ(*h.success_pct, 100.0 * static_cast<double>(h.nct) / static_cast<double>(h.sites_issued));
  EXPECT_EQ(h.candidate_absent, r.coordination.auctions_candidate_absent);
  EXPECT_EQ(h.indirect_awards, r.coordination.indirect_awards);
  const auto items = stat_items(r);
  const auto stat = [&](const std::string& name) {
    for (const auto& [n, v] : items) {
      if (n == name) return v;
    }
    ADD_FAILURE() << name;
    return -1.0;
  };
  EXPECT_EQ(h.mean_subnetworks, stat("mean_subnetworks"));
  EXPECT_EQ(static_cast<double>(h.open), stat("sites_open"));
  EXPECT_EQ(static_cast<double>(h.auctions), stat("auctions"));
  // The JSON object holds the same, the seed as an integer.
  const auto doc = nlohmann::json::parse(run_json(r, Approach::Coba, 2));
  EXPECT_EQ(doc.at("run"), 2);
  EXPECT_EQ(doc.at("seed").get<std::uint64_t>(), 7U);
  EXPECT_EQ(doc.at("open").get<std::int64_t>(), h.open);
  EXPECT_EQ(doc.at("stats").size(), items.size());

  // No site issued: no percentage.
  const RunResult none = run_simulation(c, {.seed = 7, .steps = 0, .trace = false});
  EXPECT_FALSE(headline(none).success_pct.has_value());
  EXPECT_TRUE(nlohmann::json::parse(run_json(none, Approach::Coba)).at("success_pct").is_null());
}

TEST(Trace, HeaderHoldsTheConfigAndEveryLineIsJson) {
  const SimConfig c = busy_config();
  const RunResult r = run_simulation(c, {.seed = 3, .steps = 2000, .trace = true});
  std::istringstream in(trace_text(r, c));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto header = nlohmann::json::parse(line);
  EXPECT_EQ(header["format"], "coba-sim-trace 1");
  EXPECT_EQ(header["config"]["arrivals"]["period"], 500.0);
  std::size_t events = 0;
  std::int64_t last_step = 0;
  while (std::getline(in, line)) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_GE(e["step"].get<std::int64_t>(), last_step);
    last_step = e["step"].get<std::int64_t>();
    ++events;
  }
  EXPECT_EQ(events, r.trace.events().size());
}

}  // namespace
}  // namespace coba::sim
