// solver/branch_and_bound: optimal allocations that the independent checker
// accepts, limits that keep a valid lower bound, and why an instance is
// unallocatable.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <limits>

#include "coba/model/generate.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/schedule.hpp"
#include "coba/solver/branch_and_bound.hpp"
#include "coba/verify/check.hpp"
#include "brute_force.hpp"

namespace coba::solver {
namespace {

model::LoadResult example(const std::string& name) {
  return model::load_instance(std::string(COBA_SOURCE_DIR) + "/data/examples/" + name + "/instance.json");
}

/// Writes a failing instance where a person can rerun it.
std::string keep_instance(const model::Instance& inst, const std::string& tag) {
  const std::string path = std::string(COBA_BINARY_DIR) + "/failing-" + tag + ".json";
  std::ofstream out(path);
  model::write_instance(out, inst);
  return path;
}

TEST(BranchAndBound, BundledExamples) {
  {
    const auto loaded = example("fig3");
    ASSERT_TRUE(loaded.ok());
    const auto r = solve_branch_and_bound(model::index_instance(loaded.instance), {});
    ASSERT_EQ(r.status, ClearingStatus::Optimal);
    EXPECT_DOUBLE_EQ(r.cost, 240.0);
    const verify::Report report = verify::check_allocation(loaded.instance, r.allocation, {});
    EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations[0].describe());
  }
  {
    const auto loaded = example("impossible");
    const auto r = solve_branch_and_bound(model::index_instance(loaded.instance), {});
    ASSERT_EQ(r.status, ClearingStatus::Unallocatable);
    EXPECT_EQ(r.reason, UnallocatableReason::Temporal);
    EXPECT_NE(r.explanation.find("t3 before t5, t5 before t7 and t7 before or meets t3"), std::string::npos);
  }
}

// A limit of 9.2e9 s or more overflowed now + limit on the steady clock and
// stopped the search at once; NaN did too. A huge (or infinite) limit is no
// limit (temporal/deadline.hpp), and so, documented, are NaN and negatives.
TEST(BranchAndBound, HugeTimeLimitsMeanNoLimit) {
  const auto loaded = example("fig3");
  ASSERT_TRUE(loaded.ok());
  const model::IndexedInstance ix = model::index_instance(loaded.instance);
  for (const double limit : {1e10, 9.3e9, 1e300, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(), -1.0}) {
    ClearingOptions o;
    o.time_limit_s = limit;
    const auto r = solve_branch_and_bound(ix, o);
    EXPECT_EQ(r.status, ClearingStatus::Optimal) << limit << ": " << r.explanation;
    EXPECT_DOUBLE_EQ(r.cost, 240.0) << limit;
  }
  // The unallocatable example's explanation runs under the same (absent) deadline.
  const auto impossible = example("impossible");
  ClearingOptions o;
  o.time_limit_s = 1e10;
  const auto r = solve_branch_and_bound(model::index_instance(impossible.instance), o);
  ASSERT_EQ(r.status, ClearingStatus::Unallocatable);
  EXPECT_EQ(r.reason, UnallocatableReason::Temporal);
  EXPECT_NE(r.explanation.find("t3 before t5, t5 before t7 and t7 before or meets t3"), std::string::npos) << r.explanation;
}

// Every phase counts against the limit. Here (coba gen --seed 5 --robots 2
// --types 1 --reserve 1 --absent 0 --windows 0.5 --window-slack 0.02
// --max-nodes 30 --depth 3 --bid-density 0.3) the search proves "temporal"
// in a fraction of a second, but explaining the first covering (one schedule
// search per constraint, dozens of reserve orders) took minutes with no
// deadline. Under a 2 s limit the answer stays proven and the explanation
// says it was cut short; the bound of 60 s only catches a run that ignores
// the deadline (it took over 300 s), it is not a timing test.
TEST(BranchAndBound, TheExplanationRespectsTheTimeLimit) {
  const model::LoadResult loaded =
      model::load_instance(std::string(COBA_SOURCE_DIR) + "/tests/data/solver/slow-explanation.json");
  ASSERT_TRUE(loaded.ok());
  ClearingOptions o;
  o.time_limit_s = 2.0;
  const auto begin = std::chrono::steady_clock::now();
  const auto r = solve_branch_and_bound(model::index_instance(loaded.instance), o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_LT(seconds, 60.0);
  if (r.status == ClearingStatus::Limit) {
    // A slow machine may not even finish the search in 2 s: a limit, honestly.
    EXPECT_FALSE(r.has_allocation);
    return;
  }
  ASSERT_EQ(r.status, ClearingStatus::Unallocatable) << r.explanation;
  EXPECT_EQ(r.reason, UnallocatableReason::Temporal);
  EXPECT_TRUE(r.explanation.find("not completed within the limit") != std::string::npos ||
              r.explanation.find("not explained within the time limit") != std::string::npos)
      << r.explanation;
}

TEST(BranchAndBound, CandidateAbsentNamesTheLeaves) {
  auto loaded = example("fig3");
  model::Instance inst = loaded.instance;
  // Nobody can do T2 any more: no bid, no reserve.
  std::erase_if(inst.bids, [](const model::Bid& b) { return b.node == "T2"; });
  std::erase_if(inst.auction.reserves, [](const model::Reserve& r) { return r.node == "T2"; });
  ASSERT_TRUE(model::validate(inst).empty());
  const auto r = solve_branch_and_bound(model::index_instance(inst), {});
  ASSERT_EQ(r.status, ClearingStatus::Unallocatable);
  EXPECT_EQ(r.reason, UnallocatableReason::CandidateAbsent);
  EXPECT_EQ(r.absent_leaves, std::vector<std::string>{"T2"});
}

TEST(BranchAndBound, RobotConflict) {
  auto loaded = example("fig3");
  model::Instance inst = loaded.instance;
  // Only r2 bids, on everything; the tree needs at least two awards.
  inst.bids.clear();
  inst.auction.reserves.clear();
  for (const char* n : {"T1", "T2", "T3"}) inst.bids.push_back({"r2", n, 10.0, 5.0, 0.0, {}});
  ASSERT_TRUE(model::validate(inst).empty());
  const auto r = solve_branch_and_bound(model::index_instance(inst), {});
  ASSERT_EQ(r.status, ClearingStatus::Unallocatable);
  EXPECT_EQ(r.reason, UnallocatableReason::RobotConflict);
}

TEST(BranchAndBound, AReserveTheAuctioneerCannotExecuteIsNoOption) {
  auto loaded = example("fig3");
  model::Instance inst = loaded.instance;
  // a0 is GROUND; t11 lists AERIAL only. A cheap reserve there is a claim the
  // checker rejects (wrong-type), so the optimum must not use it.
  inst.auction.reserves.push_back({"t11", 1.0, 10.0, 0.0});
  ASSERT_TRUE(model::validate(inst).empty());
  const model::IndexedInstance ix = model::index_instance(inst);
  EXPECT_EQ(ix.nodes[static_cast<std::size_t>(ix.ids.node.at("t11"))].reserve, -1);
  const auto r = solve_branch_and_bound(ix, {});
  ASSERT_EQ(r.status, ClearingStatus::Optimal);
  EXPECT_DOUBLE_EQ(r.cost, 240.0);
  const verify::Report report = verify::check_allocation(inst, r.allocation, {});
  EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations[0].describe());
}

RC_GTEST_PROP(BranchAndBoundProperty, OptimaPassTheCheckerAndLimitsKeepValidBounds, ()) {
  model::GenerateOptions g;
  g.seed = *rc::gen::arbitrary<std::uint64_t>();
  g.robots = *rc::gen::inRange(2, 7);
  g.subnetworks = *rc::gen::inRange(1, 3);
  g.depth = *rc::gen::inRange(1, 4);
  g.max_nodes = *rc::gen::inRange(3, 16);
  g.or_share = *rc::gen::inRange(0, 6) / 10.0;
  g.window_share = *rc::gen::inRange(0, 5) / 10.0;
  const model::Instance inst = model::generate_instance(g);
  const model::IndexedInstance ix = model::index_instance(inst);
  const ClearingResult r = solve_branch_and_bound(ix, {});
  RC_ASSERT(r.status != ClearingStatus::Limit);
  if (r.status == ClearingStatus::Optimal) {
    const verify::Report report = verify::check_allocation(inst, r.allocation, {});
    if (!report.valid()) {
      RC_FAIL(report.violations[0].describe() + " — instance kept at " + keep_instance(inst, "bb"));
    }
    RC_ASSERT(std::abs(*r.allocation.total_cost - r.cost) < 1e-9);
    // A node limit stops early with a lower bound that does not exceed the optimum.
    ClearingOptions limited;
    limited.node_limit = 3;
    const ClearingResult l = solve_branch_and_bound(ix, limited);
    if (l.status == ClearingStatus::Limit) {
      RC_ASSERT(l.lower_bound <= r.cost + 1e-9);
      if (l.has_allocation) RC_ASSERT(l.cost >= r.cost - 1e-9);
    } else {
      RC_ASSERT(l.status == ClearingStatus::Optimal);
      RC_ASSERT(std::abs(l.cost - r.cost) < 1e-9);
    }
  } else {
    RC_ASSERT(r.reason != UnallocatableReason::None);
    RC_ASSERT(!r.explanation.empty());
  }
}

/// The awards of an allocation as bid indices (-1: reserve).
std::vector<model::ScheduledAward> scheduled_awards(const model::IndexedInstance& ix, const model::Allocation& a) {
  std::vector<model::ScheduledAward> out;
  for (const model::Award& w : a.awards) {
    const int v = ix.ids.node.at(w.node);
    int bid = -1;
    for (const int b : ix.nodes[static_cast<std::size_t>(v)].bids) {
      const model::IndexedBid& x = ix.bids[static_cast<std::size_t>(b)];
      const bool same_robot = w.winner != model::WinnerKind::Reserve && x.robot == ix.ids.robot.at(w.robot);
      const bool same_executor = w.winner == model::WinnerKind::Indirect ? x.executor >= 0 && x.executor == ix.ids.robot.at(w.executor)
                                                                         : x.executor < 0;
      if (same_robot && same_executor) bid = b;
    }
    out.push_back({v, bid});
  }
  return out;
}

// Soundness of the relaxation that prunes partial allocations: an optimum's
// awards, with those below some ancestors folded back into open nodes, are a
// partial allocation with a schedulable completion, so never Impossible —
// even when each open node's window is shrunk to exactly the interval the
// optimum gives it, so that any over-claimed duration or start would show.
RC_GTEST_PROP(BranchAndBoundProperty, PartialScheduleNeverRefutesASchedulableCompletion, ()) {
  model::GenerateOptions g;
  g.seed = *rc::gen::arbitrary<std::uint64_t>();
  g.robots = *rc::gen::inRange(2, 7);
  g.depth = *rc::gen::inRange(1, 4);
  g.max_nodes = *rc::gen::inRange(3, 20);
  g.or_share = *rc::gen::inRange(0, 6) / 10.0;
  // Tight windows, where a relaxation that claimed too much would bite.
  g.window_share = *rc::gen::inRange(4, 11) / 10.0;
  g.tightness = *rc::gen::inRange(0, 11) / 10.0;
  g.window_slack = *rc::gen::inRange(0, 3) / 10.0;
  const model::Instance inst = model::generate_instance(g);
  const model::IndexedInstance ix = model::index_instance(inst);
  const ClearingResult r = solve_branch_and_bound(ix, {});
  RC_PRE(r.status == ClearingStatus::Optimal);
  const std::vector<model::ScheduledAward> awards = scheduled_awards(ix, r.allocation);
  // Fold: pick nodes on or above the cut, top-most wins; awards below them go.
  std::vector<char> on_or_above(ix.nodes.size(), 0);
  for (const model::ScheduledAward& a : awards) {
    for (int v = a.node; v >= 0; v = ix.nodes[static_cast<std::size_t>(v)].parent) on_or_above[static_cast<std::size_t>(v)] = 1;
  }
  std::vector<int> candidates;
  for (const int v : ix.preorder) {
    if (on_or_above[static_cast<std::size_t>(v)] != 0) candidates.push_back(v);
  }
  const auto picks = *rc::gen::container<std::vector<std::size_t>>(
      *rc::gen::inRange<std::size_t>(1, 7), rc::gen::inRange<std::size_t>(0, candidates.size()));
  std::vector<char> folded(ix.nodes.size(), 0);
  for (const std::size_t p : picks) folded[static_cast<std::size_t>(candidates[p])] = 1;
  auto folded_above = [&](int v) {
    for (int u = ix.nodes[static_cast<std::size_t>(v)].parent; u >= 0; u = ix.nodes[static_cast<std::size_t>(u)].parent) {
      if (folded[static_cast<std::size_t>(u)] != 0) return true;
    }
    return false;
  };
  std::vector<int> open;
  for (const int v : candidates) {
    if (folded[static_cast<std::size_t>(v)] != 0 && !folded_above(v)) open.push_back(v);
  }
  std::vector<model::ScheduledAward> kept;
  model::Instance tight = inst;
  for (const int v : open) {
    double lo = model::kInfinity, hi = -model::kInfinity;
    for (std::size_t k = 0; k < awards.size(); ++k) {
      bool below = false;
      for (int u = awards[k].node; u >= 0 && !below; u = ix.nodes[static_cast<std::size_t>(u)].parent) below = u == v;
      if (!below) continue;
      const double start = r.allocation.awards[k].start;
      const double length = awards[k].bid >= 0
                                ? ix.bids[static_cast<std::size_t>(awards[k].bid)].duration
                                : inst.auction.reserves[static_cast<std::size_t>(ix.nodes[static_cast<std::size_t>(awards[k].node)].reserve)].duration;
      lo = std::min(lo, start);
      hi = std::max(hi, start + length);
    }
    tight.tree.nodes[static_cast<std::size_t>(v)].window = {lo, hi};
  }
  for (const model::ScheduledAward& a : awards) {
    if (folded[static_cast<std::size_t>(a.node)] == 0 && !folded_above(a.node)) kept.push_back(a);
  }
  RC_ASSERT(model::validate(tight).empty());
  const model::IndexedInstance tight_ix = model::index_instance(tight);
  const model::PartialScheduleResult p = model::check_partial_schedule(tight_ix, kept, open);
  RC_ASSERT(p.status != model::PartialScheduleResult::Status::InvalidCut);
  if (p.status == model::PartialScheduleResult::Status::Impossible) {
    RC_FAIL("a partial allocation with a schedulable completion was refuted — instance kept at " +
            keep_instance(tight, "partial-schedule"));
  }
}

/// The generator options of the brute-force comparisons: tiny instances.
model::GenerateOptions tiny_instance_options() {
  model::GenerateOptions g;
  g.seed = *rc::gen::arbitrary<std::uint64_t>();
  g.robots = *rc::gen::inRange(2, 5);
  g.subnetworks = *rc::gen::inRange(1, 3);
  g.depth = *rc::gen::inRange(1, 3);
  g.max_nodes = *rc::gen::inRange(3, 13);
  g.or_share = *rc::gen::inRange(0, 6) / 10.0;
  g.window_share = *rc::gen::inRange(0, 6) / 10.0;
  g.tightness = *rc::gen::inRange(0, 11) / 10.0;
  g.window_slack = *rc::gen::inRange(0, 6) / 10.0;
  g.reserve_share = *rc::gen::inRange(0, 11) / 10.0;
  return g;
}

/// Branch-and-bound's answer against brute force's: the same status, cost
/// and reason; an optimum the checker accepts.
void check_against_brute_force(const model::Instance& inst, const std::string& tag) {
  const testonly::BruteForceResult truth = testonly::brute_force(inst);
  RC_PRE(truth.status != testonly::BruteForceResult::Status::TooBig);
  const model::IndexedInstance ix = model::index_instance(inst);
  const ClearingResult r = solve_branch_and_bound(ix, {});
  const bool agree_status = (truth.status == testonly::BruteForceResult::Status::Optimal) == (r.status == ClearingStatus::Optimal);
  if (!agree_status || (r.status == ClearingStatus::Optimal && std::abs(r.cost - truth.cost) > 1e-6)) {
    RC_FAIL(fmt::format("bb {} {} vs brute force {} — instance kept at {} (rerun: coba solve FILE)", to_string(r.status), r.cost,
                        truth.cost, keep_instance(inst, tag)));
  }
  if (r.status == ClearingStatus::Unallocatable) RC_ASSERT(r.reason == truth.reason);
  if (r.status == ClearingStatus::Optimal) {
    const verify::Report report = verify::check_allocation(inst, r.allocation, {});
    if (!report.valid()) RC_FAIL(fmt::format("the checker rejects bb's optimum — instance kept at {}", keep_instance(inst, tag)));
  }
}

RC_GTEST_PROP(BranchAndBoundProperty, AgreesWithBruteForceOnTinyInstances, ()) {
  check_against_brute_force(model::generate_instance(tiny_instance_options()), "bb-vs-brute");
}

/// Readings A7 (docs/sim.md): the auctioneer relays through its own
/// acquaintances on the leaves it keeps no reserve on. As a relay it is used
/// once, like any robot, besides any number of reserve leaves.
RC_GTEST_PROP(BranchAndBoundProperty, AgreesWithBruteForceWhenTheAuctioneerRelays, ()) {
  model::GenerateOptions g = tiny_instance_options();
  g.types = *rc::gen::inRange(2, 4);  // leaves the auctioneer cannot do
  g.subnetworks = *rc::gen::inRange(2, 4);  // someone elsewhere to relay to
  g.subnetworks = std::min(g.subnetworks, g.robots);
  g.acquaintance_density = 0.8;
  g.auctioneer_relay_share = 1.0;
  const model::Instance inst = model::generate_instance(g);
  RC_PRE(std::any_of(inst.bids.begin(), inst.bids.end(), [&](const model::Bid& b) { return b.robot == inst.auction.auctioneer; }));
  check_against_brute_force(inst, "bb-vs-brute-auctioneer-relays");
}

}  // namespace
}  // namespace coba::solver
