// Local search: whatever it returns as found satisfies the network; it finds
// realisations of planted networks, with intervals and points.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "coba/temporal/generate.hpp"
#include "coba/temporal/local_search.hpp"
#include "coba/temporal/path_consistency.hpp"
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

// What solve() hands the local search: every pair the chordal closure
// constrains, with its closed label.
Network closed_guide(const Network& input) {
  Network closed = input;
  PathConsistency pc(closed, nullptr, PcScope::Chordal);
  if (!pc.close().consistent) return {};
  Network guide = make_network(input.sorts, input.name);
  for (int i = 0; i < input.size(); ++i) {
    for (int j = i + 1; j < input.size(); ++j) {
      if (closed.at(i, j) != Relation::universal(closed.pair(i, j))) assign(guide, i, j, closed.at(i, j));
    }
  }
  return guide;
}

TEST(LocalSearch, BreakoutWeightsRealiseTightNetworksPlainMinConflictsDoesNot) {
  // A(120, 9.5, 6.5) at the phase transition; seeds 2 and 4 are consistent.
  // With breakout weights both are realised within the budget (about 77k and
  // 14k moves with seed 1); plain min-conflicts circles in local minima.
  constexpr std::uint64_t kBudget = 100'000;
  int found_with = 0, found_without = 0;
  for (const std::uint64_t seed : {2U, 4U}) {
    const Network input = random_network({120, 9.5, 6.5, seed}, "tight");
    const Network guide = closed_guide(input);
    ASSERT_EQ(guide.size(), input.size()) << "seed " << seed << ": the closure refuted it";
    LocalSearch with(guide, 1, 0.05, true), without(guide, 1, 0.05, false);
    if (with.run(kBudget)) {
      ++found_with;
      EXPECT_TRUE(satisfies(input, with.solution())) << "seed " << seed;
    }
    if (without.run(kBudget)) {
      ++found_without;
      EXPECT_TRUE(satisfies(input, without.solution())) << "seed " << seed;
    }
  }
  EXPECT_EQ(found_with, 2);
  EXPECT_LT(found_without, found_with);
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
  // By default the local search joins at the first restart or after 20 ms,
  // so networks this small are mostly the tree search's; without restarts it
  // starts with the one descent, and planted networks are then its (its
  // first budget).
  int by_local_search = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Network net = seed % 2 == 0 ? planted_network({60, 9.5, 6.5, seed}, "p") : random_network({40, 9.5, 6.5, seed}, "a");
    SolveOptions off, from_the_start;
    off.local_search = false;
    from_the_start.restarts = false;
    const SolveResult with = solve(net), without = solve(net, off), early = solve(net, from_the_start);
    ASSERT_EQ(with.status, without.status) << "seed " << seed;
    ASSERT_EQ(early.status, without.status) << "seed " << seed;
    ASSERT_FALSE(without.stats.found_by_local_search) << "seed " << seed;
    for (const SolveResult* result : {&with, &early}) {
      if (result->stats.found_by_local_search) {
        ASSERT_EQ(result->status, SolveStatus::Consistent) << "seed " << seed;
      }
      if (result->status == SolveStatus::Consistent) {
        ASSERT_TRUE(satisfies(net, result->endpoints)) << "seed " << seed;
      }
    }
    if (early.stats.found_by_local_search) ++by_local_search;
  }
  EXPECT_GT(by_local_search, 0);
}

TEST(Solve, LocalSearchJoiningAtTheFirstRestartGivesTheSameAnswers) {
  // A restart after every backtrack: the local search joins (in this thread,
  // or in its own) at the first one, from the root closure.
  int joined = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Network net = random_network({50, 9.5, 6.5, seed}, "a");
    SolveOptions off;
    off.local_search = false;
    const SolveResult reference = solve(net, off);
    for (const int threads : {1, 2}) {
      SolveOptions eager;
      eager.restart_unit = 1;
      eager.threads = threads;
      const SolveResult result = solve(net, eager);
      ASSERT_EQ(result.status, reference.status) << "seed " << seed << ", threads " << threads;
      if (result.status == SolveStatus::Consistent) {
        ASSERT_TRUE(satisfies(net, result.endpoints)) << "seed " << seed << ", threads " << threads;
      }
      if (result.stats.restarts > 0 && result.stats.local_search_moves > 0) ++joined;
    }
  }
  EXPECT_GT(joined, 0);
}

TEST(Solve, PortfolioThreadGivesTheSameAnswers) {
  // threads = 2 runs the local search beside the tree search; whoever
  // finishes first answers, so the path differs but the answer may not.
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Network net = seed % 2 == 0 ? planted_network({80, 9.5, 6.5, seed}, "p") : random_network({60, 9.5, 6.5, seed}, "a");
    SolveOptions portfolio;
    portfolio.threads = 2;
    const SolveResult one = solve(net), two = solve(net, portfolio);
    ASSERT_EQ(one.status, two.status) << "seed " << seed;
    if (two.status == SolveStatus::Consistent) {
      ASSERT_TRUE(satisfies(net, two.endpoints)) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace coba::temporal
