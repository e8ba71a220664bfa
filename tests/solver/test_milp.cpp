// solver/ MILP (CBC): against a brute-force enumeration on thousands of
// generated instances, every allocation through the independent checker,
// the bundled examples, the regression instances of tests/regress/solver/,
// and the LP export read back by CoinLpIO.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "CbcModel.hpp"
#include "CoinLpIO.hpp"
#include "OsiClpSolverInterface.hpp"
#include "brute_force.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/validate.hpp"
#include "coba/solver/milp.hpp"
#include "coba/verify/check.hpp"

namespace coba::solver {
namespace {

using testonly::BruteForceResult;
namespace fs = std::filesystem;

constexpr double kCostTolerance = 1e-6;

fs::path source_dir() { return fs::path(COBA_SOURCE_DIR); }

model::Instance load(const fs::path& path) {
  model::LoadResult r = model::load_instance(path.string());
  if (!r.ok()) {
    std::string why = r.error.message.empty() ? std::string() : r.error.describe();
    for (const model::Problem& p : r.problems) why += " " + p.describe();
    throw std::runtime_error("cannot load " + path.string() + ": " + why);
  }
  return std::move(r.instance);
}

MilpResult milp(const model::Instance& inst, const MilpOptions& options = {}) {
  return solve_milp(model::index_instance(inst), options);
}

/// Every violation the checker finds, one per line (empty: valid).
std::string violations(const model::Instance& inst, const model::Allocation& alloc) {
  const verify::Report report = verify::check_allocation(inst, alloc, {1e-6});
  std::string out;
  for (const verify::Violation& v : report.violations) out += v.describe() + "\n";
  if (report.valid() && (!report.computed_total_cost || !alloc.total_cost ||
                         std::abs(*report.computed_total_cost - *alloc.total_cost) > kCostTolerance)) {
    out += "the checker's total cost differs from the reported one\n";
  }
  return out;
}

/// What ClearingResult promises, and that an allocation passes the checker.
std::string invariant_problems(const model::Instance& inst, const MilpResult& m) {
  const ClearingResult& r = m.clearing;
  std::ostringstream out;
  if (!m.error.empty()) out << "error: " << m.error << "\n";
  switch (r.status) {
    case ClearingStatus::Optimal:
      if (!r.has_allocation) out << "optimal without allocation\n";
      if (std::abs(r.cost - r.lower_bound) > kCostTolerance) out << "optimal, but bound " << r.lower_bound << " != cost " << r.cost << "\n";
      break;
    case ClearingStatus::Unallocatable:
      if (r.has_allocation || r.reason == UnallocatableReason::None || r.explanation.empty()) out << "bad unallocatable result\n";
      if ((r.reason == UnallocatableReason::CandidateAbsent) == r.absent_leaves.empty()) out << "absent leaves wrong\n";
      break;
    case ClearingStatus::Limit:
      if (r.has_allocation && r.lower_bound > r.cost + kCostTolerance) out << "limit: bound above cost\n";
      break;
  }
  if (r.has_allocation) {
    if (!r.allocation.total_cost || std::abs(*r.allocation.total_cost - r.cost) > kCostTolerance) out << "total cost != cost\n";
    out << violations(inst, r.allocation);
  }
  return out.str();
}

const char* name(BruteForceResult::Status s) {
  switch (s) {
    case BruteForceResult::Status::Optimal: return "optimal";
    case BruteForceResult::Status::Unallocatable: return "unallocatable";
    case BruteForceResult::Status::TooBig: return "too-big";
  }
  return "?";
}

/// Empty when the MILP and the brute force agree (status, reason, cost) and
/// both allocations pass the checker.
std::string disagreement(const model::Instance& inst, const MilpResult& m, const BruteForceResult& bf) {
  std::ostringstream out;
  out << invariant_problems(inst, m);
  const ClearingResult& r = m.clearing;
  if (bf.status == BruteForceResult::Status::Optimal) {
    const std::string bad = violations(inst, bf.allocation);
    if (!bad.empty()) out << "the brute force's allocation fails the checker:\n" << bad;
    if (r.status != ClearingStatus::Optimal) {
      out << "brute force: optimal " << bf.cost << "; milp: " << to_string(r.status) << " " << to_string(r.reason) << " "
          << r.explanation << "\n";
    } else if (std::abs(r.cost - bf.cost) > kCostTolerance) {
      out << "brute force: optimal " << bf.cost << "; milp: optimal " << r.cost << "\n";
    }
  } else if (bf.status == BruteForceResult::Status::Unallocatable) {
    if (r.status != ClearingStatus::Unallocatable || r.reason != bf.reason) {
      out << "brute force: unallocatable " << to_string(bf.reason) << "; milp: " << to_string(r.status) << " "
          << to_string(r.reason) << " cost " << r.cost << "\n";
    }
  }
  return out.str();
}

/// Writes a failing instance into the build folder and says how to rerun it.
std::string keep_failure(const model::Instance& inst, const std::string& tag) {
  const fs::path dir = fs::path(COBA_BINARY_DIR) / "milp-failures";
  fs::create_directories(dir);
  const fs::path file = dir / (tag + ".json");
  std::ofstream out(file);
  model::write_instance(out, inst);
  return "instance written to " + file.string() + "; rerun: COBA_MILP_REPLAY=" + file.string() +
         " tests/solver/test_solver_milp --gtest_filter=MilpReplay.FromEnvironment (in " COBA_BINARY_DIR ")";
}

#if defined(__SANITIZE_ADDRESS__)
constexpr int kCaseDivisor = 4;  // the sanitizer build runs a quarter of the cases (CI time)
#else
constexpr int kCaseDivisor = 1;
#endif

/// rc::check with `count` cases (a quarter under the sanitizers) unless
/// RC_PARAMS sets max_success; failures print RapidCheck's reproduce line as
/// usual.
template <typename Testable>
void check_cases(int count, Testable&& testable) {
  using namespace rc::detail;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  TestMetadata metadata;
  metadata.id = std::string(info->test_suite_name()) + "/" + info->name();
  metadata.description = info->name();
  TestParams params = configuration().testParams;
  const char* env = std::getenv("RC_PARAMS");
  if (env == nullptr || std::string(env).find("max_success") == std::string::npos) params.maxSuccess = std::max(1, count / kCaseDivisor);
  const TestResult result = checkProperty(toProperty(std::forward<Testable>(testable)), metadata, params);
  if (!result.template is<SuccessResult>()) {
    std::ostringstream ss;
    printResultMessage(result, ss);
    FAIL() << ss.str();
  } else {
    std::ostringstream ss;
    printResultMessage(result, ss);
    std::cout << ss.str() << std::endl;
  }
}

double share(int tenths) { return tenths / 10.0; }

/// Small generated instances: <= 4 robots, <= 8 nodes. Weighted towards
/// instances that allocate (few types, some reserves, few absent leaves), so
/// that optimal costs get compared most often.
model::GenerateOptions small_options() {
  model::GenerateOptions g;
  g.seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000'000);
  g.robots = *rc::gen::weightedElement<int>({{1, 2}, {2, 3}, {3, 4}});
  g.types = *rc::gen::weightedElement<int>({{3, 1}, {2, 2}, {1, 3}});
  g.subnetworks = *rc::gen::inRange(1, std::min(g.robots, 2) + 1);
  g.depth = *rc::gen::inRange(1, 4);
  g.min_branching = *rc::gen::inRange(1, 4);
  g.max_branching = std::min(3, g.min_branching + *rc::gen::inRange(0, 2));
  g.max_nodes = *rc::gen::inRange(2, 9);
  g.or_share = share(*rc::gen::inRange(0, 11));
  g.constraint_density = share(*rc::gen::inRange(0, 11));
  g.tightness = share(*rc::gen::inRange(0, 11));
  g.point_constraint_share = share(*rc::gen::inRange(0, 11));
  g.window_share = share(*rc::gen::inRange(0, 11));
  g.window_slack = share(*rc::gen::inRange(0, 8));
  g.acquaintance_density = share(*rc::gen::inRange(0, 11));
  g.bid_density = share(*rc::gen::inRange(6, 11));
  g.absent_share = share(*rc::gen::weightedElement<int>({{4, 0}, {1, 1}, {1, 2}}));
  g.indirect_share = share(*rc::gen::inRange(0, 11));
  g.inner_bid_share = share(*rc::gen::inRange(0, 11));
  g.reserve_share = share(*rc::gen::inRange(0, 11));
  g.cost_noise = share(*rc::gen::inRange(0, 4));
  return g;
}

std::string describe(const model::GenerateOptions& g) {
  std::ostringstream s;
  s << "seed=" << g.seed << " robots=" << g.robots << " types=" << g.types << " subnetworks=" << g.subnetworks
    << " depth=" << g.depth << " branching=" << g.min_branching << ".." << g.max_branching << " max_nodes=" << g.max_nodes
    << " or=" << g.or_share << " density=" << g.constraint_density << " tightness=" << g.tightness
    << " points=" << g.point_constraint_share << " windows=" << g.window_share << " slack=" << g.window_slack
    << " acquaintance=" << g.acquaintance_density << " bids=" << g.bid_density << " absent=" << g.absent_share
    << " indirect=" << g.indirect_share << " inner=" << g.inner_bid_share << " reserve=" << g.reserve_share;
  return s.str();
}

/// One generated case: brute force against the MILP (and, optionally, the
/// MILP with exact hulls everywhere against both).
void agree_on(const model::GenerateOptions& g, bool also_exact_hulls) {
  const model::Instance inst = model::generate_instance(g);
  RC_ASSERT(model::validate(inst).empty());
  const BruteForceResult bf = testonly::brute_force(inst);
  RC_PRE(bf.status != BruteForceResult::Status::TooBig);
  const MilpResult m = milp(inst);
  std::string bad = disagreement(inst, m, bf);
  if (also_exact_hulls) {
    MilpOptions exact;
    exact.exact_hulls_everywhere = true;
    const MilpResult e = milp(inst, exact);
    const std::string more = disagreement(inst, e, bf);
    if (!more.empty()) bad += "with exact hulls everywhere:\n" + more;
  }
  RC_TAG(name(bf.status), to_string(bf.reason));
  RC_CLASSIFY(m.stats.infeasibility_overruled > 0, "the standard driver's infeasibility overruled");
  if (!bad.empty()) {
    RC_LOG() << describe(g) << "\n" << bad << keep_failure(inst, "gen-" + std::to_string(g.seed)) << "\n";
    RC_FAIL("the MILP and the brute force disagree");
  }
}

// ---------------------------------------------------------------------------
// Properties.

TEST(MilpProperty, AgreesWithBruteForceOnSmallInstances) {
  check_cases(3000, [] { agree_on(small_options(), false); });
}

/// Readings A7 (docs/sim.md): the auctioneer relays on leaves it cannot do.
TEST(MilpProperty, AgreesWithBruteForceWhenTheAuctioneerRelays) {
  check_cases(400, [] {
    model::GenerateOptions g = small_options();
    g.robots = *rc::gen::inRange(2, 5);
    g.types = *rc::gen::inRange(2, 4);
    g.subnetworks = *rc::gen::inRange(2, g.robots + 1);
    g.acquaintance_density = share(*rc::gen::inRange(6, 11));
    g.auctioneer_relay_share = 1.0;
    const model::Instance inst = model::generate_instance(g);
    RC_PRE(std::any_of(inst.bids.begin(), inst.bids.end(), [&](const model::Bid& b) { return b.robot == inst.auction.auctioneer; }));
    agree_on(g, false);
  });
}

TEST(MilpProperty, AgreesWithBruteForceUnderTightTime) {
  check_cases(1200, [] {
    model::GenerateOptions g = small_options();
    g.constraint_density = share(*rc::gen::inRange(6, 11));
    g.tightness = share(*rc::gen::inRange(6, 11));
    g.point_constraint_share = share(*rc::gen::inRange(3, 11));
    g.window_share = share(*rc::gen::inRange(4, 11));
    g.window_slack = share(*rc::gen::inRange(0, 3)) / 2.0;
    agree_on(g, false);
  });
}

TEST(MilpProperty, AgreesWithBruteForceOnReservesAndFewRobots) {
  check_cases(800, [] {
    model::GenerateOptions g = small_options();
    g.robots = *rc::gen::inRange(1, 4);
    g.types = *rc::gen::inRange(1, 3);
    g.subnetworks = *rc::gen::inRange(1, std::min(g.robots, 2) + 1);
    g.reserve_share = share(*rc::gen::inRange(6, 11));
    g.absent_share = share(*rc::gen::inRange(0, 4));
    g.window_share = share(*rc::gen::inRange(0, 6));
    g.arena = 20.0 + 10.0 * *rc::gen::inRange(0, 10);
    agree_on(g, false);
  });
}

TEST(MilpProperty, AgreesWithBruteForceWhenTimeIsShort) {
  // Travel (earliest starts) long against the horizon of the planted
  // schedule, and windows: many instances are temporally infeasible.
  check_cases(1200, [] {
    model::GenerateOptions g = small_options();
    g.horizon = 10.0 * *rc::gen::inRange(3, 15);
    g.window_share = share(*rc::gen::inRange(3, 11));
    g.window_slack = share(*rc::gen::inRange(0, 4));
    agree_on(g, false);
  });
}

TEST(MilpProperty, ExactHullsEverywhereAgree) {
  check_cases(800, [] {
    model::GenerateOptions g = small_options();
    g.constraint_density = share(*rc::gen::inRange(3, 11));
    agree_on(g, true);
  });
}

model::GenerateOptions medium_options() {
  model::GenerateOptions g;
  g.seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000'000);
  g.robots = *rc::gen::inRange(5, 9);
  g.types = *rc::gen::inRange(1, 3);
  g.subnetworks = *rc::gen::inRange(1, 3);
  g.max_nodes = *rc::gen::inRange(8, 17);
  g.depth = 3;
  g.absent_share = share(*rc::gen::inRange(0, 2));
  g.or_share = share(*rc::gen::inRange(0, 6));
  g.constraint_density = share(*rc::gen::inRange(3, 9));
  g.tightness = share(*rc::gen::inRange(2, 8));
  g.window_share = share(*rc::gen::inRange(0, 6));
  g.reserve_share = share(*rc::gen::inRange(0, 11));
  return g;
}

/// Beyond the brute force's reach: CBC's standard driver (presolve,
/// preprocessing, cuts, heuristics) against its plain branch and bound.
TEST(MilpProperty, StandardDriverAgreesWithPlainBranchAndBound) {
  check_cases(100, [] {
    const model::GenerateOptions g = medium_options();
    const model::Instance inst = model::generate_instance(g);
    const MilpResult standard = milp(inst);
    MilpOptions o;
    o.plain_branch_and_bound = true;
    const MilpResult plain = milp(inst, o);
    std::string bad = invariant_problems(inst, standard) + invariant_problems(inst, plain);
    if (standard.clearing.status != plain.clearing.status || standard.clearing.reason != plain.clearing.reason) {
      bad += std::string("standard: ") + to_string(standard.clearing.status) + " " + to_string(standard.clearing.reason) +
             "; plain: " + to_string(plain.clearing.status) + " " + to_string(plain.clearing.reason) + "\n";
    } else if (standard.clearing.has_allocation && std::abs(standard.clearing.cost - plain.clearing.cost) > kCostTolerance) {
      bad += "standard: " + std::to_string(standard.clearing.cost) + "; plain: " + std::to_string(plain.clearing.cost) + "\n";
    }
    RC_TAG(to_string(standard.clearing.status), to_string(standard.clearing.reason));
    if (!bad.empty()) {
      RC_LOG() << "seed=" << g.seed << "\n" << bad << keep_failure(inst, "driver-" + std::to_string(g.seed)) << "\n";
      RC_FAIL("CBC's two drivers disagree");
    }
  });
}

/// Limits: with a node limit of 1 or a time limit of a millisecond or less
/// on medium instances, the MILP either still proves the optimum (that of
/// an unlimited solve) or stops with a proven bound at or below it and, if
/// any, an allocation that passes the checker.
TEST(MilpProperty, LimitsKeepTheirPromises) {
  check_cases(100, [] {
    const model::GenerateOptions g = medium_options();
    const model::Instance inst = model::generate_instance(g);
    const MilpResult full = milp(inst);
    RC_PRE(full.clearing.status == ClearingStatus::Optimal);
    MilpOptions o;
    if (*rc::gen::arbitrary<bool>()) {
      o.limits.node_limit = 1;
    } else {
      o.limits.time_limit_s = 1e-4 * *rc::gen::inRange(1, 11);
    }
    o.plain_branch_and_bound = *rc::gen::arbitrary<bool>();
    const MilpResult m = milp(inst, o);
    std::string bad = invariant_problems(inst, m) + invariant_problems(inst, full);
    const double best = full.clearing.cost;
    if (m.clearing.status == ClearingStatus::Optimal && std::abs(m.clearing.cost - best) > kCostTolerance) bad += "wrong optimum\n";
    if (m.clearing.status == ClearingStatus::Limit && m.clearing.lower_bound > best + kCostTolerance) bad += "bound above the optimum\n";
    if (m.clearing.status == ClearingStatus::Unallocatable) bad += "unallocatable, but an allocation exists\n";
    RC_TAG(to_string(m.clearing.status), m.clearing.has_allocation ? "with allocation" : "without allocation",
           o.limits.node_limit > 0 ? "node limit" : "time limit");
    if (!bad.empty()) {
      RC_LOG() << "seed=" << g.seed << "\n" << bad << keep_failure(inst, "limit-" + std::to_string(g.seed)) << "\n";
      RC_FAIL("a limited MILP broke its promises");
    }
  });
}

/// Replays one instance file: `COBA_MILP_REPLAY=file test_solver_milp
/// --gtest_filter=MilpReplay.FromEnvironment` (what a failing property prints).
TEST(MilpReplay, FromEnvironment) {
  const char* file = std::getenv("COBA_MILP_REPLAY");
  if (file == nullptr) GTEST_SKIP() << "set COBA_MILP_REPLAY to an instance file";
  const model::Instance inst = load(file);
  const BruteForceResult bf = testonly::brute_force(inst);
  ASSERT_NE(bf.status, BruteForceResult::Status::TooBig);
  MilpOptions o;
  o.log_level = std::getenv("COBA_MILP_LOG") != nullptr ? 1 : 0;
  const MilpResult m = milp(inst, o);
  std::cout << format_stats(m.stats);
  EXPECT_EQ(disagreement(inst, m, bf), "");
}

// ---------------------------------------------------------------------------
// The regression instances: <name>.json with <name>.expect holding
// "optimal <cost>" or "unallocatable <reason> [absent leaves...]".

TEST(MilpRegress, ReplaysEveryInstanceWithItsKnownAnswer) {
  const fs::path dir = source_dir() / "tests" / "regress" / "solver";
  int replayed = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    fs::path expect_file = entry.path();
    expect_file.replace_extension(".expect");
    std::ifstream in(expect_file);
    ASSERT_TRUE(in) << "no " << expect_file;
    std::string status, value;
    in >> status >> value;
    std::vector<std::string> absent;
    for (std::string leaf; in >> leaf;) absent.push_back(leaf);
    const model::Instance inst = load(entry.path());
    for (const bool exact : {false, true}) {
      MilpOptions o;
      o.exact_hulls_everywhere = exact;
      const MilpResult m = milp(inst, o);
      EXPECT_EQ(invariant_problems(inst, m), "");
      if (status == "optimal") {
        EXPECT_EQ(m.clearing.status, ClearingStatus::Optimal) << m.clearing.explanation;
        EXPECT_NEAR(m.clearing.cost, std::stod(value), kCostTolerance);
      } else {
        ASSERT_EQ(status, "unallocatable");
        EXPECT_EQ(m.clearing.status, ClearingStatus::Unallocatable);
        EXPECT_STREQ(to_string(m.clearing.reason), value.c_str()) << m.clearing.explanation;
        if (!absent.empty()) {
          EXPECT_EQ(m.clearing.absent_leaves, absent);
        }
      }
    }
    // The reference agrees too.
    const BruteForceResult bf = testonly::brute_force(inst);
    if (status == "optimal") {
      EXPECT_EQ(bf.status, BruteForceResult::Status::Optimal);
      EXPECT_NEAR(bf.cost, std::stod(value), kCostTolerance);
    } else {
      EXPECT_EQ(bf.status, BruteForceResult::Status::Unallocatable);
      EXPECT_STREQ(to_string(bf.reason), value.c_str());
    }
    ++replayed;
  }
  EXPECT_GE(replayed, 8);
}

// ---------------------------------------------------------------------------
// The bundled examples.

TEST(MilpExamples, Fig3OptimumIsTheHandAllocation) {
  const model::Instance inst = load(source_dir() / "data" / "examples" / "fig3" / "instance.json");
  // The hand allocation valid.json costs 240. Cheaper is impossible: T1 costs
  // at least 50 (r1's bid on T1; t11 + t12 cost 25 + 30 but both need r1, or
  // 25 + 40), T2 at least 50, T3 at least 140 (t31: r3 140, r2 for r5 156.25;
  // t32: e1 70 + e2 130).
  const MilpResult m = milp(inst);
  ASSERT_EQ(m.clearing.status, ClearingStatus::Optimal) << m.clearing.explanation << m.error;
  EXPECT_NEAR(m.clearing.cost, 240.0, kCostTolerance);
  EXPECT_EQ(invariant_problems(inst, m), "");
  const BruteForceResult bf = testonly::brute_force(inst);
  ASSERT_EQ(bf.status, BruteForceResult::Status::Optimal);
  EXPECT_NEAR(bf.cost, 240.0, kCostTolerance);
  // The hand allocation is valid and costs that much.
  const model::AllocationRead hand = model::read_allocation_file((source_dir() / "data" / "examples" / "fig3" / "valid.json").string());
  ASSERT_TRUE(hand.ok());
  EXPECT_EQ(violations(inst, hand.allocation), "");
  // The model's size.
  std::cout << format_stats(m.stats);
  EXPECT_GT(m.stats.binaries, 0);
  EXPECT_EQ(m.stats.variables, m.stats.binaries + m.stats.continuous);
}

TEST(MilpExamples, DisasterSite) {
  const model::Instance inst = load(source_dir() / "data" / "examples" / "disaster" / "instance.json");
  const MilpResult m = milp(inst);
  ASSERT_EQ(m.clearing.status, ClearingStatus::Optimal) << m.clearing.explanation << m.error;
  EXPECT_EQ(invariant_problems(inst, m), "");
  const BruteForceResult bf = testonly::brute_force(inst);
  ASSERT_EQ(bf.status, BruteForceResult::Status::Optimal);
  EXPECT_NEAR(m.clearing.cost, bf.cost, kCostTolerance);
  // The winners of the hand allocation valid.json (find kept at reserve,
  // cleaner3 and cleaner2 sweep, cleaner1 relays transport to carrier1) are
  // the cheapest; its schedule is not what counts here.
  const model::AllocationRead hand =
      model::read_allocation_file((source_dir() / "data" / "examples" / "disaster" / "valid.json").string());
  ASSERT_TRUE(hand.ok());
  ASSERT_TRUE(hand.allocation.total_cost);
  EXPECT_NEAR(m.clearing.cost, *hand.allocation.total_cost, kCostTolerance);
  ASSERT_EQ(m.clearing.allocation.awards.size(), hand.allocation.awards.size());
  for (std::size_t k = 0; k < hand.allocation.awards.size(); ++k) {
    EXPECT_EQ(m.clearing.allocation.awards[k].node, hand.allocation.awards[k].node);
    EXPECT_EQ(m.clearing.allocation.awards[k].robot, hand.allocation.awards[k].robot);
    EXPECT_EQ(m.clearing.allocation.awards[k].executor, hand.allocation.awards[k].executor);
  }
}

TEST(MilpExamples, ImpossibleTreeIsTemporal) {
  const model::Instance inst = load(source_dir() / "data" / "examples" / "impossible" / "instance.json");
  const MilpResult m = milp(inst);
  EXPECT_EQ(invariant_problems(inst, m), "");
  const BruteForceResult bf = testonly::brute_force(inst);
  ASSERT_EQ(bf.status, BruteForceResult::Status::Unallocatable);
  EXPECT_EQ(m.clearing.status, ClearingStatus::Unallocatable);
  EXPECT_EQ(m.clearing.reason, bf.reason);
  EXPECT_EQ(m.clearing.reason, UnallocatableReason::Temporal) << m.clearing.explanation;
}

// ---------------------------------------------------------------------------
// Options, stats, the LP file.

TEST(Milp, RejectsAStrictGapTheCheckerCannotSee) {
  MilpOptions o;
  o.strict_gap = 1e-7;
  EXPECT_NE(check_options(o), "");
  const model::Instance inst = load(source_dir() / "data" / "examples" / "fig3" / "instance.json");
  const MilpResult m = milp(inst, o);
  EXPECT_NE(m.error, "");
  EXPECT_FALSE(m.clearing.has_allocation);
  EXPECT_EQ(check_options(MilpOptions{}), "");
}

// A limit too large for the clock is no limit (temporal/deadline.hpp); NaN
// and negative limits are rejected, never read as "stop now".
TEST(Milp, HugeTimeLimitsMeanNoLimitAndNanIsRejected) {
  const model::Instance inst = load(source_dir() / "data" / "examples" / "fig3" / "instance.json");
  for (const double limit : {1e10, 1e300, std::numeric_limits<double>::infinity()}) {
    MilpOptions o;
    o.limits.time_limit_s = limit;
    const MilpResult m = milp(inst, o);
    ASSERT_EQ(m.clearing.status, ClearingStatus::Optimal) << limit << ": " << m.clearing.explanation << m.error;
    EXPECT_NEAR(m.clearing.cost, 240.0, kCostTolerance);
  }
  for (const double limit : {std::numeric_limits<double>::quiet_NaN(), -1.0}) {
    MilpOptions o;
    o.limits.time_limit_s = limit;
    EXPECT_NE(check_options(o), "") << limit;
    EXPECT_NE(milp(inst, o).error, "") << limit;
  }
}

// One deadline for the whole call: once it has passed (here, while the model
// is built), CBC is not started, and neither is the confirmation or the
// classification of an infeasible model.
TEST(Milp, NoTimeLeftStartsNoCbcRun) {
  for (const char* example : {"fig3", "impossible"}) {
    const model::Instance inst = load(source_dir() / "data" / "examples" / example / "instance.json");
    MilpOptions o;
    o.limits.time_limit_s = 1e-9;
    const MilpResult m = milp(inst, o);
    EXPECT_EQ(m.error, "") << example;
    EXPECT_EQ(m.clearing.status, ClearingStatus::Limit) << example << ": " << m.clearing.explanation;
    EXPECT_EQ(m.stats.cbc_nodes, 0U) << example;
    EXPECT_EQ(m.stats.cbc_iterations, 0U) << example;
  }
}

TEST(Milp, StatsArePrintedOnePerLine) {
  MilpStats s;
  s.variables = 3;
  s.cbc_nodes = 7;
  const std::string text = format_stats(s);
  EXPECT_NE(text.find("variables: 3\n"), std::string::npos);
  EXPECT_NE(text.find("cbc_nodes: 7\n"), std::string::npos);
  for (std::istringstream lines(text); !lines.eof();) {
    std::string line;
    std::getline(lines, line);
    if (!line.empty()) {
      EXPECT_NE(line.find(": "), std::string::npos) << line;
    }
  }
}

/// The LP file reads back with the model's rows and columns, and CBC finds
/// the same optimum in it.
void lp_round_trip(const fs::path& instance_file, const std::string& tag) {
  const model::Instance inst = load(instance_file);
  const model::IndexedInstance ix = model::index_instance(inst);
  const fs::path file = fs::path(COBA_BINARY_DIR) / ("milp-" + tag + ".lp");
  {
    std::ofstream out(file);
    const LpExport e = write_lp(ix, {}, out);
    ASSERT_TRUE(e.ok) << e.error;
    ASSERT_GT(e.rows, 0);
    out.close();
    CoinLpIO io;
    io.messageHandler()->setLogLevel(0);
    io.readLp(file.string().c_str());
    EXPECT_EQ(io.getNumRows(), e.rows);
    EXPECT_EQ(io.getNumCols(), e.columns);
    // Names survive.
    bool award_named = false;
    for (int j = 0; j < io.getNumCols(); ++j) award_named = award_named || std::string(io.columnName(j)).rfind("award_", 0) == 0;
    EXPECT_TRUE(award_named);
  }
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  ASSERT_EQ(solver.readLp(file.string().c_str()), 0);
  CbcModel model(solver);
  model.setLogLevel(0);
  model.branchAndBound();
  const MilpResult m = solve_milp(ix);
  ASSERT_EQ(m.clearing.status, ClearingStatus::Optimal);
  ASSERT_TRUE(model.isProvenOptimal());
  EXPECT_NEAR(model.getObjValue(), m.clearing.cost, 1e-6);
}

TEST(Milp, WrittenLpReadsBackAndSolvesAlike) {
  lp_round_trip(source_dir() / "data" / "examples" / "fig3" / "instance.json", "fig3");
  lp_round_trip(source_dir() / "data" / "examples" / "disaster" / "instance.json", "disaster");
  lp_round_trip(source_dir() / "tests" / "regress" / "solver" / "reserve-travel.json", "reserve-travel");
}

/// An indirect bid whose relay has acquaintance 0 for its executor is
/// well-formed but the checker rejects an award on it: clearing skips it.
TEST(Milp, SkipsIndirectBidsWithoutAcquaintance) {
  const std::string text = R"({
    "types": [{"id": "T"}],
    "subnetworks": ["N1", "N2"],
    "robots": [{"id": "a0", "type": "T"}, {"id": "r1", "type": "T"}, {"id": "r2", "type": "T", "subnetwork": "N2"}],
    "tree": {"root": "A", "nodes": [{"id": "A", "kind": "LEAF", "location": [0, 0], "capable": ["T"], "duration": 5}]},
    "bids": [{"robot": "r1", "node": "A", "executor": "r2", "cost": 3, "duration": 5}],
    "auction": {"auctioneer": "a0", "reserve": [{"node": "A", "cost": 9}]}
  })";
  model::LoadResult r = model::load_instance_text(text, "inline");
  ASSERT_TRUE(r.ok());
  const MilpResult m = milp(r.instance);
  ASSERT_EQ(m.clearing.status, ClearingStatus::Optimal);
  EXPECT_NEAR(m.clearing.cost, 9.0, kCostTolerance);
  EXPECT_EQ(invariant_problems(r.instance, m), "");
  EXPECT_NEAR(testonly::brute_force(r.instance).cost, 9.0, kCostTolerance);
}

}  // namespace
}  // namespace coba::solver
