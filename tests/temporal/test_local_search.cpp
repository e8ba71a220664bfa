// Local search: whatever it returns as found satisfies the network; it finds
// realisations of planted networks, with intervals and points.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "coba/temporal/generate.hpp"
#include "coba/temporal/local_search.hpp"
#include "coba/temporal/random.hpp"
#include "coba/temporal/solve.hpp"

namespace coba::temporal {
namespace {

// Random endpoints for intervals and points; each constrained pair gets its
// true relation plus others with probability `extra`.
Network planted_mixed(int n, double density, double extra, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Sort> sorts(static_cast<std::size_t>(n));
  std::vector<Endpoints> truth(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) {
    const bool point = rng.chance(0.3);
    sorts[static_cast<std::size_t>(v)] = point ? Sort::Point : Sort::Interval;
    const auto a = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(n)));
    truth[static_cast<std::size_t>(v)] = point ? Endpoints{a, a} : Endpoints{a, a + 1 + static_cast<std::int64_t>(rng.below(8))};
  }
  Network net = make_network(sorts, "planted-mixed");
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!rng.chance(density)) continue;
      Relation r = Relation::basic(basic_between(net.pair(i, j), truth[static_cast<std::size_t>(i)], truth[static_cast<std::size_t>(j)]));
      for (int b = 0; b < basic_count(net.pair(i, j)); ++b) {
        if (rng.chance(extra)) r |= Relation::basic(b);
      }
      assign(net, i, j, r);
    }
  }
  return net;
}

TEST(LocalSearch, RealisesPlantedIntervalNetworks) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Network net = planted_network({120, 15.0, 6.5, seed}, "planted");
    LocalSearch search(net, seed);
    ASSERT_TRUE(search.run(2'000'000)) << "seed " << seed;
    EXPECT_TRUE(satisfies(net, search.solution())) << "seed " << seed;
    EXPECT_GT(search.moves(), 0U);
  }
}

TEST(LocalSearch, RealisesPlantedMixedNetworks) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Network net = planted_mixed(60, 0.3, 0.4, seed);
    LocalSearch search(net, seed);
    ASSERT_TRUE(search.run(2'000'000)) << "seed " << seed;
    EXPECT_TRUE(satisfies(net, search.solution())) << "seed " << seed;
  }
}

TEST(LocalSearch, NeverClaimsAnInconsistentNetwork) {
  Network cycle = make_interval_network(4, "cycle");
  for (int i = 0; i < 4; ++i) assign(cycle, i, (i + 1) % 4, Relation::basic(allen::kBefore) | Relation::basic(allen::kMeets));
  LocalSearch search(cycle);
  EXPECT_FALSE(search.run(20000));
  EXPECT_EQ(search.moves(), 20000U);
}

TEST(LocalSearch, TimeBudgetStopsIt) {
  Network cycle = make_interval_network(6, "cycle");
  for (int i = 0; i < 6; ++i) assign(cycle, i, (i + 1) % 6, Relation::basic(allen::kBefore));
  LocalSearch search(cycle);
  EXPECT_FALSE(search.run(~std::uint64_t{0}, 0.05));
}

RC_GTEST_PROP(LocalSearchProperty, FoundMeansSatisfied, ()) {
  const int n = *rc::gen::inRange(2, 12);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  // Random labels (often inconsistent): whatever it finds must hold.
  Rng rng(seed);
  std::vector<Sort> sorts(static_cast<std::size_t>(n));
  for (auto& s : sorts) s = rng.chance(0.3) ? Sort::Point : Sort::Interval;
  Network net = make_network(sorts, "random");
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!rng.chance(0.6)) continue;
      Relation r{};
      for (int b = 0; b < basic_count(net.pair(i, j)); ++b) {
        if (rng.chance(0.4)) r |= Relation::basic(b);
      }
      if (!r.empty()) assign(net, i, j, r);
    }
  }
  LocalSearch search(net, seed);
  if (search.run(5000)) RC_ASSERT(satisfies(net, search.solution()));
}

TEST(Solve, LocalSearchOnAndOffGiveTheSameAnswers) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Network net = seed % 2 == 0 ? planted_network({60, 9.5, 6.5, seed}, "p") : random_network({40, 9.5, 6.5, seed}, "a");
    SolveOptions off;
    off.local_search = false;
    const SolveResult with = solve(net), without = solve(net, off);
    ASSERT_EQ(with.status, without.status) << "seed " << seed;
    if (with.status == SolveStatus::Consistent) {
      ASSERT_TRUE(satisfies(net, with.endpoints));
    }
  }
}

}  // namespace
}  // namespace coba::temporal
