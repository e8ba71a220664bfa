// Nogoods learnt at restarts: the store's watching (against a naive
// "do all conditions hold" predicate) and solve with learning against the
// oracle and against a search that learns nothing.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coba/proofs/qcn_checker.hpp"
#include "coba/temporal/generate.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/random.hpp"
#include "coba/temporal/solve.hpp"
#include "nogood_store.hpp"
#include "oracle.hpp"
#include "random_networks.hpp"

namespace coba::temporal {
namespace {

using detail::NogoodCondition;
using detail::NogoodConsequence;
using detail::NogoodStore;
using testing::rerun_hint;

constexpr Relation kBefore = Relation::basic(allen::kBefore);
constexpr Relation kMeets = Relation::basic(allen::kMeets);
constexpr Relation kDuring = Relation::basic(allen::kDuring);

TEST(NogoodStore, FiresOnlyOnceEveryConditionHolds) {
  Network net = make_interval_network(4, "store");
  NogoodStore store(4);
  std::vector<NogoodConsequence> fired;
  const NogoodConsequence then{2, 3, kDuring};
  ASSERT_FALSE(store.add({{0, 1, kBefore | kMeets}, {1, 2, kBefore}}, then, net));
  assign(net, 0, 1, kBefore);  // first condition holds; the watched one (1, 2) does not
  store.on_change(0, 1, net, fired);
  EXPECT_TRUE(fired.empty());
  assign(net, 1, 2, kBefore | kMeets);
  store.on_change(2, 1, net, fired);  // either order names the edge
  EXPECT_TRUE(fired.empty());
  assign(net, 1, 2, kBefore);
  store.on_change(1, 2, net, fired);
  ASSERT_EQ(fired.size(), 1U);
  EXPECT_EQ(fired[0].i, 2);
  EXPECT_EQ(fired[0].j, 3);
  EXPECT_EQ(fired[0].allowed, kDuring);
}

TEST(NogoodStore, MovesItsWatchAfterABacktrack) {
  // The watched condition comes to hold while another was undone: the store
  // must watch that other one, and fire when it holds again.
  Network net = make_interval_network(4, "store");
  NogoodStore store(4);
  std::vector<NogoodConsequence> fired;
  ASSERT_FALSE(store.add({{0, 1, kBefore}, {1, 2, kBefore}}, {0, 3, kMeets}, net));
  assign(net, 1, 2, kBefore);  // watched (last) holds, (0, 1) does not: the watch moves
  store.on_change(1, 2, net, fired);
  EXPECT_TRUE(fired.empty());
  assign(net, 1, 2, allen::kUniversal);  // a backtrack: nothing to tell the store
  assign(net, 0, 1, kBefore);
  store.on_change(0, 1, net, fired);  // now watching (1, 2) again
  EXPECT_TRUE(fired.empty());
  assign(net, 1, 2, kBefore);
  store.on_change(1, 2, net, fired);
  EXPECT_EQ(fired.size(), 1U);
}

TEST(NogoodStore, ReportsConditionsThatHoldWhenAdded) {
  Network net = make_interval_network(3, "store");
  assign(net, 0, 1, kBefore);
  NogoodStore store(3);
  EXPECT_TRUE(store.add({{0, 1, kBefore | kMeets}}, {1, 2, kDuring}, net));
  EXPECT_EQ(store.size(), 1U);
  EXPECT_EQ(store.conditions(), 1U);
}

TEST(NogoodStore, ConditionsOnOneEdgeTwice) {
  // An edge split by ORD-Horn pieces, then into basics, on one path.
  Network net = make_interval_network(3, "store");
  NogoodStore store(3);
  std::vector<NogoodConsequence> fired;
  ASSERT_FALSE(store.add({{0, 1, kBefore | kMeets}, {0, 1, kMeets}}, {1, 2, kDuring}, net));
  assign(net, 0, 1, kBefore | kMeets);
  store.on_change(0, 1, net, fired);
  EXPECT_TRUE(fired.empty());
  assign(net, 0, 1, kMeets);
  store.on_change(0, 1, net, fired);
  EXPECT_EQ(fired.size(), 1U);
}

// Against a naive predicate (do all conditions hold?), over random narrowings
// grouped into search nodes and undone a node at a time: every change that
// completes a nogood makes the store fire it (it may fire completed ones
// again; a search skips consequences that already hold).
RC_GTEST_PROP(NogoodStore, NeverMissesACompletedNogood, ()) {
  constexpr int kVars = 4;
  Network net = make_interval_network(kVars, "store");
  NogoodStore store(kVars);
  const std::vector<std::pair<int, int>> edges{{0, 1}, {0, 2}, {1, 2}, {2, 3}};
  struct Stored {
    std::vector<NogoodCondition> when;
    bool fired_since_complete = false;
  };
  std::vector<Stored> stored;
  auto holds = [&](const std::vector<NogoodCondition>& when) {
    return std::all_of(when.begin(), when.end(),
                       [&](const NogoodCondition& c) { return c.within.contains(net.at(c.i, c.j)); });
  };
  // A trail of (edge, old label) undone a whole "node" at a time, as search does.
  std::vector<std::vector<std::pair<std::size_t, Relation>>> nodes(1);
  const int steps = *rc::gen::inRange(5, 60);
  std::size_t completed = 0;
  for (int step = 0; step < steps; ++step) {
    const int action = *rc::gen::inRange(0, 10);
    if (action == 0 && stored.size() < 6 && nodes.size() == 1) {  // added at the root, as search does
      const int size = *rc::gen::inRange(1, 4);
      std::vector<NogoodCondition> when;
      for (int c = 0; c < size; ++c) {
        const auto [i, j] = edges[*rc::gen::inRange<std::size_t>(0, edges.size())];
        // The universal relation less a few basics: reachable by a few narrowings.
        std::uint16_t within = allen::kUniversal.bits;
        for (int k = *rc::gen::inRange(1, 4); k > 0; --k) within &= ~Relation::basic(*rc::gen::inRange(0, allen::kCount)).bits;
        when.push_back({i, j, Relation{within}});
      }
      const bool now = store.add(when, {0, 3, kBefore}, net);
      RC_ASSERT(now == holds(when));
      stored.push_back({when, now});
      continue;
    }
    if (action <= 2 && nodes.size() > 1) {  // backtrack one node
      for (auto it = nodes.back().rbegin(); it != nodes.back().rend(); ++it) {
        assign(net, edges[it->first].first, edges[it->first].second, it->second);
      }
      nodes.pop_back();
      for (Stored& s : stored) {
        if (!holds(s.when)) s.fired_since_complete = false;
      }
      continue;
    }
    if (action == 3) nodes.emplace_back();  // a new search node
    // Narrow one edge by one basic (never to empty).
    const auto e = *rc::gen::inRange<std::size_t>(0, edges.size());
    const auto [i, j] = edges[e];
    const Relation old = net.at(i, j);
    if (old.size() <= 1) continue;
    int drop = *rc::gen::inRange(0, allen::kCount);
    if (!stored.empty() && *rc::gen::arbitrary<bool>()) {
      // Head for a stored condition on this edge: drop a basic outside it.
      const Stored& s = stored[*rc::gen::inRange<std::size_t>(0, stored.size())];
      for (const NogoodCondition& c : s.when) {
        if (c.i == i && c.j == j && !c.within.contains(old)) {
          drop = Relation{static_cast<std::uint16_t>(old.bits & ~c.within.bits)}.first();
        }
      }
    }
    if (!old.has(drop)) continue;
    nodes.back().emplace_back(e, old);
    assign(net, i, j, Relation{static_cast<std::uint16_t>(old.bits & ~Relation::basic(drop).bits)});
    std::vector<NogoodConsequence> fired;
    store.on_change(i, j, net, fired);
    // Which fired is not reported by index; count those complete now that had not fired.
    std::size_t newly_complete = 0;
    for (Stored& s : stored) {
      if (holds(s.when) && !s.fired_since_complete) {
        ++newly_complete;
        s.fired_since_complete = true;
      }
    }
    RC_ASSERT(fired.size() >= newly_complete);
    completed += newly_complete;
  }
  RC_CLASSIFY(completed > 0, "a nogood completed");
}

SolveOptions restarting_at_every_backtrack() {
  SolveOptions options;
  options.restart_unit = 1;
  options.local_search = false;  // the tree search alone must decide
  return options;
}

RC_GTEST_PROP(SolveWithNogoods, MatchesOracleRestartingAtEveryBacktrack, ()) {
  const int n = *rc::gen::inRange(6, 8);  // the oracle's reach
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const double keep = *rc::gen::element(0.15, 0.2, 0.3);
  const Network input = testing::random_hard(n, keep, seed);
  const SolveResult result = solve(input, restarting_at_every_backtrack());
  RC_ASSERT(result.status != SolveStatus::Unknown);
  RC_CLASSIFY(result.stats.nogood_prunings > 0, "nogoods pruned");
  RC_ASSERT((result.status == SolveStatus::Consistent) == testing::Oracle(input).consistent());
}

TEST(SolveWithNogoods, MatchesOracleWhereNogoodsPruned) {
  // Small networks seldom backtrack: scan seeds for those where a nogood
  // pruned, and check each of those against the oracle.
  int pruned = 0;
  for (std::uint64_t seed = 1; seed <= 6000 && pruned < 15; ++seed) {
    const Network input = testing::random_hard(7, 0.2 + 0.1 * static_cast<double>(seed % 3), seed);
    const SolveResult result = solve(input, restarting_at_every_backtrack());
    if (result.stats.nogood_prunings == 0) continue;
    ++pruned;
    ASSERT_EQ(result.status == SolveStatus::Consistent, testing::Oracle(input).consistent())
        << rerun_hint(input, "nogoods-oracle-" + std::to_string(seed));
  }
  EXPECT_GE(pruned, 8);
}

RC_GTEST_PROP(SolveWithNogoods, MatchesTheSearchWithoutRestartsOnNebelNetworks, ()) {
  // Beyond the oracle's reach: the search without restarts (checked against
  // the oracle elsewhere) is the reference.
  const int n = *rc::gen::inRange(12, 36);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const double degree = *rc::gen::element(8.0, 9.5, 11.0);
  const Network input = random_network({n, degree, 6.5, seed}, "nebel");
  const SolveResult with = solve(input, restarting_at_every_backtrack());
  SolveOptions plain;
  plain.restarts = false;
  plain.local_search = false;
  RC_ASSERT(with.status != SolveStatus::Unknown);
  RC_ASSERT(with.status == solve(input, plain).status);
  RC_CLASSIFY(with.stats.nogood_prunings > 0, "nogoods pruned");
}

TEST(SolveWithNogoods, AgreesWithTheSearchThatLearnsNothing) {
  // A(n, 9.5, 6.5) around the phase transition, restarting after every
  // backtrack so that nogoods decide most of each search.
  std::uint64_t learnt = 0, prunings = 0;
  int answers[2] = {0, 0};
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int n = 20 + static_cast<int>(seed % 4) * 10;
    const Network input = random_network({n, 9.5, 6.5, seed}, "nebel");
    const SolveResult with = solve(input, restarting_at_every_backtrack());
    SolveOptions plain;
    plain.restarts = false;
    plain.local_search = false;
    const SolveResult without = solve(input, plain);
    ASSERT_NE(with.status, SolveStatus::Unknown);
    ASSERT_EQ(with.status, without.status) << rerun_hint(input, "nogoods-" + std::to_string(seed));
    if (with.status == SolveStatus::Consistent) {
      ASSERT_TRUE(satisfies(input, with.endpoints));
    }
    ++answers[with.status == SolveStatus::Consistent ? 1 : 0];
    learnt += with.stats.nogoods;
    prunings += with.stats.nogood_prunings;
  }
  // The family exercises what it claims to.
  EXPECT_GT(answers[0], 0);
  EXPECT_GT(answers[1], 0);
  EXPECT_GT(learnt, 100U);
  EXPECT_GT(prunings, 100U);
}

TEST(SolveWithNogoods, TracedProofsCiteTheirNogoodsAndCheck) {
  // Each restart's abandoned tree becomes a lemma of the proof; the nogoods
  // the search applies are cited by (lemma, depth) and re-derived by proofs/.
  std::uint64_t cited = 0;
  int unsat = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const Network input = random_network({30 + static_cast<int>(seed % 3) * 10, 9.5, 6.5, seed}, "traced");
    ProofWriter writer(input);
    const SolveResult result = solve(input, restarting_at_every_backtrack(), &writer);
    ASSERT_NE(result.status, SolveStatus::Unknown);
    std::stringstream proof;
    if (result.status == SolveStatus::Consistent) {
      writer.write_sat(proof, result.endpoints);
    } else {
      writer.write_unsat(proof);
      ++unsat;
    }
    // Every lemma written is cited (the writer leaves out the others).
    std::size_t lemmas = 0;
    std::set<std::size_t> cited_lemmas;
    for (std::string line; std::getline(proof, line);) {
      if (line == "lemma") ++lemmas;
      if (line.rfind("nogood ", 0) == 0) cited_lemmas.insert(std::stoul(line.substr(7)));
    }
    EXPECT_EQ(cited_lemmas.size(), lemmas);
    if (!cited_lemmas.empty()) {
      EXPECT_EQ(*cited_lemmas.rbegin(), lemmas - 1);
    }
    proof.clear();
    proof.seekg(0);
    const proofs::CheckReport report = proofs::check_proof_stream(proof, "traced");
    ASSERT_TRUE(report.all_valid()) << report.error << (report.proofs.empty() ? "" : report.proofs[0].error) << "; "
                                    << rerun_hint(input, "traced-" + std::to_string(seed));
    if (result.status == SolveStatus::Inconsistent) {
      cited += report.proofs[0].nogoods;
      // The same answer as the search that learns nothing.
      SolveOptions plain;
      plain.restarts = false;
      plain.local_search = false;
      ASSERT_EQ(solve(input, plain).status, SolveStatus::Inconsistent);
    }
  }
  EXPECT_GT(unsat, 3);
  EXPECT_GT(cited, 10U);
}

TEST(SolveWithNogoods, OffGivesTheSameAnswers) {
  for (std::uint64_t seed = 41; seed <= 60; ++seed) {
    const Network input = random_network({40, 9.5, 6.5, seed}, "nebel");
    SolveOptions off = restarting_at_every_backtrack();
    off.nogoods = false;
    const SolveResult with = solve(input, restarting_at_every_backtrack()), without = solve(input, off);
    ASSERT_EQ(with.status, without.status) << rerun_hint(input, "nogoods-off-" + std::to_string(seed));
    EXPECT_EQ(without.stats.nogoods, 0U);
  }
}

}  // namespace
}  // namespace coba::temporal
