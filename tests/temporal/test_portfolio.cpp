// What runs on the second core: the portfolio's second tree search
// (SolveOptions::second_search_s), which starts from the first search's root
// closure and scope, whichever deciding first answering; and solve_many,
// which decides networks side by side. No answer may depend on either.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "coba/proofs/qcn_checker.hpp"
#include "coba/temporal/generate.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/solve.hpp"
#include "random_networks.hpp"

namespace coba::temporal {
namespace {

using testing::rerun_hint;

TEST(PathConsistency, ACopiedScopeClosesAsTheEngineItCameFrom) {
  // The second search revises the triangles of the first one's chordal
  // completion without triangulating again: same scope, same closure.
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Network original = random_network({40, 9.5, 6.5, seed}, "scope");
    Network copy = original;
    PathConsistency chordal(original, nullptr, PcScope::Chordal);
    PathConsistency adopted(copy, nullptr, chordal.scope_rows());
    ASSERT_EQ(adopted.scope_edges(), chordal.scope_edges()) << "seed " << seed;
    const PcOutcome a = chordal.close(), b = adopted.close();
    ASSERT_EQ(a.consistent, b.consistent) << "seed " << seed;
    if (a.consistent) {
      ASSERT_EQ(original.relations, copy.relations) << "seed " << seed;
    }
  }
  Network small = make_interval_network(3);
  EXPECT_THROW(PathConsistency(small, nullptr, std::vector<std::uint64_t>(7, 0)), std::invalid_argument);
}

// Two searches whose restart units differ; no local search, so the worker
// runs only the second search, for as long as it needs.
SolveOptions racing() {
  SolveOptions options;
  options.threads = 2;
  options.local_search = false;
  options.restart_unit = 4;
  options.second_search_s = 1000.0;
  return options;
}

TEST(SecondSearch, GivesTheAnswersOfOneSearch) {
  int by_second = 0, unsat_by_second = 0, decided = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const Network net = random_network({40 + static_cast<int>(seed % 4) * 10, 9.5, 6.5, seed}, "race");
    SolveOptions one;
    one.local_search = false;
    const SolveResult reference = solve(net, one);
    const SolveResult raced = solve(net, racing());
    ASSERT_EQ(raced.status, reference.status) << rerun_hint(net, "race-" + std::to_string(seed));
    if (raced.status == SolveStatus::Consistent) {
      ASSERT_TRUE(satisfies(net, raced.endpoints)) << "seed " << seed;
    }
    if (raced.stats.nodes > 0) ++decided;
    if (raced.stats.decided_by_second_search) {
      ++by_second;
      if (raced.status == SolveStatus::Inconsistent) ++unsat_by_second;
      EXPECT_FALSE(raced.stats.found_by_local_search);
    }
  }
  // The race is real: with these sizes the second search often answers
  // first (3 to 11 of these 60 networks in five runs, both kinds).
  EXPECT_GT(decided, 30);
  EXPECT_GT(by_second, 0);
  RecordProperty("decided_by_second_search", by_second);
  RecordProperty("unsat_decided_by_second_search", unsat_by_second);
}

TEST(SecondSearch, StopsAtItsBudgetAndHandsOverToTheLocalSearch) {
  // A budget far below the search's needs: the worker's second search gives
  // up and the local search takes over; the answers are the same.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Network net = seed % 2 == 0 ? planted_network({80, 9.5, 6.5, seed}, "p") : random_network({60, 9.5, 6.5, seed}, "a");
    SolveOptions options;
    options.threads = 2;
    options.restart_unit = 2;
    options.second_search_s = 1e-4;
    const SolveResult result = solve(net, options);
    SolveOptions one;
    one.local_search = false;
    ASSERT_EQ(result.status, solve(net, one).status) << "seed " << seed;
    if (result.status == SolveStatus::Consistent) {
      ASSERT_TRUE(satisfies(net, result.endpoints)) << "seed " << seed;
    }
  }
}

TEST(SecondSearch, IsNotRunWhenAProofIsTraced) {
  // A proof follows one search: the traced search has no second one, and its
  // proofs check.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Network net = random_network({50, 9.5, 6.5, seed}, "traced");
    ProofWriter writer(net);
    const SolveResult result = solve(net, racing(), &writer);
    ASSERT_NE(result.status, SolveStatus::Unknown);
    EXPECT_FALSE(result.stats.decided_by_second_search);
    std::stringstream proof;
    if (result.status == SolveStatus::Consistent) {
      writer.write_sat(proof, result.endpoints);
    } else {
      writer.write_unsat(proof);
    }
    const proofs::CheckReport report = proofs::check_proof_stream(proof, "traced");
    ASSERT_TRUE(report.all_valid()) << report.error << "; " << rerun_hint(net, "traced-" + std::to_string(seed));
  }
}

TEST(CorePool, GivesOutOnlyWhatIsFree) {
  CorePool pool(1);
  EXPECT_TRUE(pool.any_free());
  EXPECT_TRUE(pool.try_take());
  EXPECT_FALSE(pool.try_take());
  EXPECT_FALSE(pool.any_free());
  pool.give_back();
  EXPECT_TRUE(pool.try_take());
  CorePool none(0);
  EXPECT_FALSE(none.try_take());
  EXPECT_FALSE(none.anyone_asking());
  none.ask(3);
  EXPECT_TRUE(none.anyone_asking());
  EXPECT_FALSE(none.outranked(3));
  none.ask(1);
  EXPECT_TRUE(none.outranked(3));
  EXPECT_FALSE(none.outranked(1));
  none.withdraw(1);
  EXPECT_FALSE(none.outranked(3));
  none.withdraw(3);
  EXPECT_FALSE(none.anyone_asking());
  none.withdraw(3);  // not asking any more: nothing to end
  EXPECT_FALSE(none.anyone_asking());
}

TEST(SecondSearch, NeedsACoreFromItsPool) {
  // With an empty pool the worker never starts: no second search, the local
  // search takes turns in this thread, and the answers are the same.
  // (Without the local search nothing runs in this thread either.)
  CorePool empty(0);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Network net = random_network({50, 9.5, 6.5, seed}, "pooled");
    SolveOptions options = racing();
    options.local_search = seed % 2 == 0;
    options.cores = &empty;
    const SolveResult pooled = solve(net, options);
    SolveOptions one;
    one.local_search = false;
    ASSERT_EQ(pooled.status, solve(net, one).status) << "seed " << seed;
    EXPECT_FALSE(pooled.stats.decided_by_second_search);
    EXPECT_FALSE(empty.any_free());
  }
  // A core it took is given back when the search ends.
  CorePool one_core(1);
  SolveOptions options = racing();
  options.cores = &one_core;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    (void)solve(random_network({50, 9.5, 6.5, seed}, "pooled"), options);
    ASSERT_TRUE(one_core.try_take()) << "seed " << seed;
    one_core.give_back();
  }
}

std::vector<Network> mixed_batch(int count) {
  std::vector<Network> nets;
  for (int k = 0; k < count; ++k) {
    const auto seed = static_cast<std::uint64_t>(k + 1);
    nets.push_back(k % 3 == 0 ? planted_network({60, 9.5, 6.5, seed}, "p" + std::to_string(k))
                              : random_network({30 + 10 * (k % 4), 9.5, 6.5, seed}, "a" + std::to_string(k)));
  }
  return nets;
}

TEST(SolveMany, DeliversEveryAnswerOnceInOrder) {
  const std::vector<Network> nets = mixed_batch(17);
  for (const int threads : {1, 2, 3}) {
    for (const std::size_t count : {std::size_t{0}, std::size_t{1}, nets.size()}) {
      SolveOptions options;
      options.threads = threads;
      std::vector<std::size_t> order;
      solve_many(
          count, [&](std::size_t index, Network& out) { out = nets[index]; }, options,
          [&](std::size_t index, const Network& net, const SolveResult& result) {
            order.push_back(index);
            ASSERT_EQ(net.name, nets[index].name);
            SolveOptions one;
            one.local_search = false;
            ASSERT_EQ(result.status, solve(net, one).status) << net.name << ", threads " << threads;
            if (result.status == SolveStatus::Consistent) {
              ASSERT_TRUE(satisfies(nets[index], result.endpoints)) << net.name;
            }
          });
      ASSERT_EQ(order.size(), count) << "threads " << threads;
      for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
    }
  }
}

TEST(SolveMany, TheLastNetworkTakesTheIdleCore) {
  // One network on two threads: the second core is free from the start, so
  // its worker runs (here the second search, racing the first).
  int by_second = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const Network net = random_network({40 + static_cast<int>(seed % 4) * 10, 9.5, 6.5, seed}, "last");
    solve_many(
        1, [&](std::size_t, Network& out) { out = net; }, racing(),
        [&](std::size_t, const Network&, const SolveResult& result) {
          if (result.stats.decided_by_second_search) ++by_second;
        });
  }
  EXPECT_GT(by_second, 0);
}

TEST(SolveMany, LendsACoreToALongSearch) {
  // A(100, 9.5, 6.5) networks, some of which run past the 0.2 s after which
  // a search asks for a core: the thread that ends a network next lends it
  // its core before starting another, and of two long ones the later pauses
  // for the earlier. Answers and order are unchanged, and no thread waits
  // forever.
  std::vector<Network> nets;
  for (std::uint64_t seed = 100501; seed <= 100504; ++seed) nets.push_back(random_network({100, 9.5, 6.5, seed}, "long"));
  SolveOptions options;
  options.threads = 2;
  std::size_t delivered = 0;
  solve_many(
      nets.size(), [&](std::size_t index, Network& out) { out = nets[index]; }, options,
      [&](std::size_t index, const Network& net, const SolveResult& result) {
        ASSERT_EQ(index, delivered++);
        SolveOptions one;
        one.local_search = false;
        ASSERT_EQ(result.status, solve(net, one).status) << net.name;
        if (result.status == SolveStatus::Consistent) {
          ASSERT_TRUE(satisfies(net, result.endpoints)) << net.name;
        }
      });
  EXPECT_EQ(delivered, nets.size());
}

TEST(SolveMany, RethrowsInTheFailingNetworksTurn) {
  // A network that cannot be made: those before it are delivered, then its
  // error comes out of solve_many; nothing after it is delivered.
  const std::vector<Network> nets = mixed_batch(8);
  for (const int threads : {1, 2}) {
    SolveOptions options;
    options.threads = threads;
    std::vector<std::size_t> delivered;
    EXPECT_THROW(solve_many(
                     nets.size(),
                     [&](std::size_t index, Network& out) {
                       if (index == 5) throw std::runtime_error("network 5 is unreadable");
                       out = nets[index];
                     },
                     options, [&](std::size_t index, const Network&, const SolveResult&) { delivered.push_back(index); }),
                 std::runtime_error);
    EXPECT_EQ(delivered, (std::vector<std::size_t>{0, 1, 2, 3, 4})) << "threads " << threads;
    // An exception from `done` stops the batch too: nothing is delivered
    // after it.
    std::vector<std::size_t> handed;
    EXPECT_THROW(solve_many(
                     nets.size(), [&](std::size_t index, Network& out) { out = nets[index]; }, options,
                     [&](std::size_t index, const Network&, const SolveResult&) {
                       handed.push_back(index);
                       if (index == 1) throw std::logic_error("printing failed");
                     }),
                 std::logic_error);
    EXPECT_EQ(handed, (std::vector<std::size_t>{0, 1})) << "threads " << threads;
  }
}

}  // namespace
}  // namespace coba::temporal
