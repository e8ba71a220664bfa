// sim/simulation: determinism per seed, parallel runs equal serial ones, the
// trace format, the counts' invariants.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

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
  for (const std::uint64_t seed : {7ULL, 8ULL, 9ULL}) {
    const RunResult r = run_simulation(c, {.seed = seed, .steps = 6000, .trace = true});
    const WorldStats& s = r.stats;
    EXPECT_EQ(s.steps, 6000);
    EXPECT_LE(s.nct + s.nft, s.sites_issued);
    EXPECT_LE(s.sites_discovered, s.sites_issued);
    const auto count = [&](EventKind k) {
      return std::count_if(r.trace.events().begin(), r.trace.events().end(), [&](const Event& e) { return e.kind == k; });
    };
    EXPECT_EQ(count(EventKind::SiteArrived), s.sites_issued);
    EXPECT_EQ(count(EventKind::SiteDiscovered), s.sites_discovered);
    EXPECT_EQ(count(EventKind::SiteCompleted), s.nct);
    EXPECT_EQ(count(EventKind::SiteFailed), s.nft);
    EXPECT_EQ(count(EventKind::SubnetworkChanged), s.subnetwork_changes);
  }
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
