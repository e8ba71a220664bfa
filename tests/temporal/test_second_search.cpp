// The portfolio's second tree search (SolveOptions::second_search_s): it
// starts from the first search's root closure and scope, and whichever
// decides first answers; the answers must not depend on which one did.
#include <gtest/gtest.h>

#include <sstream>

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

}  // namespace
}  // namespace coba::temporal
