// heuristic/coba on generated instances (model::generate), against the
// checker and the exact branch-and-bound: every allocation is valid and never
// cheaper than the optimum; where the exact solver proves the instance
// unallocatable CoBA fails; on one AND level without constraints, in one
// sub-network, with each robot in the bids of at most one node, CoBA is
// optimal. The regression instances of tests/regress/heuristic/ are replayed.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "coba/heuristic/coba.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/solver/branch_and_bound.hpp"
#include "coba/verify/check.hpp"

namespace coba::heuristic {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr int kCaseDivisor = 4;  // the sanitizer build runs a quarter of the cases (CI time)
#else
constexpr int kCaseDivisor = 1;
#endif

/// rc::check with `count` cases (a quarter under the sanitizers) unless
/// RC_PARAMS sets max_success; a failure prints RapidCheck's reproduce line.
template <typename Testable>
void check_cases(int count, Testable&& testable) {
  using namespace rc::detail;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  TestMetadata metadata;
  metadata.id = std::string(info->test_suite_name()) + "/" + info->name();
  metadata.description = info->name();
  TestParams params = configuration().testParams;
  const char* env = std::getenv("RC_PARAMS");
  if (env == nullptr || std::string(env).find("max_success") == std::string::npos) {
    params.maxSuccess = std::max(1, count / kCaseDivisor);
  }
  const TestResult result = checkProperty(toProperty(std::forward<Testable>(testable)), metadata, params);
  std::ostringstream ss;
  printResultMessage(result, ss);
  if (!result.template is<SuccessResult>()) FAIL() << ss.str();
  std::cout << ss.str() << std::endl;
}

/// Writes a failing instance into the build folder and says how to rerun it.
std::string keep_failure(const model::Instance& inst, const std::string& tag, std::uint64_t seed) {
  const fs::path dir = fs::path(COBA_BINARY_DIR) / "coba-failures";
  fs::create_directories(dir);
  const fs::path file = dir / fmt::format("{}-{}.json", tag, seed);
  std::ofstream out(file);
  model::write_instance(out, inst);
  return fmt::format("seed {}; instance written to {}; rerun: COBA_REPLAY={} tests/heuristic/test_heuristic_coba "
                     "--gtest_filter=CobaRegress.* (in {}), or coba solve {} for the optimum",
                     seed, file.string(), file.string(), COBA_BINARY_DIR, file.string());
}

/// Empty when CoBA's answer is consistent with the exact one; else what is wrong.
/// `tag`, when set, receives "coba-status/exact-status" for RapidCheck's tally.
std::string disagreement(const model::Instance& inst, const model::IndexedInstance& ix, bool must_be_optimal,
                         std::string* tag = nullptr) {
  const HeuristicResult h = clear_coba(ix);
  solver::ClearingOptions limits;
  limits.node_limit = 200000;
  const solver::ClearingResult exact = solver::solve_branch_and_bound(ix, limits);
  if (tag != nullptr) {
    *tag = h.status == AllocationStatus::Allocated ? "coba allocated" : std::string("coba ") + to_string(h.reason);
    *tag += std::string(" / exact ") + solver::to_string(exact.status);
    if (h.status == AllocationStatus::Allocated && exact.status == solver::ClearingStatus::Optimal) {
      *tag += h.cost <= exact.cost + 1e-6 ? " (coba optimal)" : " (coba above)";
    }
  }
  std::string out;
  if (h.status == AllocationStatus::Allocated) {
    const verify::Report report = verify::check_allocation(inst, h.allocation, {});
    for (const verify::Violation& v : report.violations) out += "checker: " + v.describe() + "\n";
    if (std::abs(*h.allocation.total_cost - h.cost) > 1e-9) out += "reported cost differs from the awards' sum\n";
    if (exact.status == solver::ClearingStatus::Unallocatable) {
      out += fmt::format("coba allocated at {} what the exact solver proves unallocatable ({})\n", h.cost, exact.explanation);
    } else if (exact.has_allocation && exact.status == solver::ClearingStatus::Optimal && h.cost < exact.cost - 1e-6) {
      out += fmt::format("coba {} is below the optimum {}\n", h.cost, exact.cost);
    }
    if (must_be_optimal && exact.status == solver::ClearingStatus::Optimal && h.cost > exact.cost + 1e-6) {
      out += fmt::format("coba {} above the optimum {}\n", h.cost, exact.cost);
    }
  } else {
    if (h.reason == FailureReason::None || h.explanation.empty()) out += "a failure without reason or explanation\n";
    if (h.reason == FailureReason::CandidateAbsent &&
        (exact.status != solver::ClearingStatus::Unallocatable || exact.reason != solver::UnallocatableReason::CandidateAbsent)) {
      out += "coba says candidate absent, the exact solver does not: " + exact.explanation + "\n";
    }
    if (must_be_optimal && exact.status == solver::ClearingStatus::Optimal) {
      out += fmt::format("coba failed ({}) where the optimum is {}\n", h.explanation, exact.cost);
    }
  }
  return out;
}

double share(int tenths) { return tenths / 10.0; }

/// Generator options of the property tests, drawn by RapidCheck.
model::GenerateOptions generated_options() {
  model::GenerateOptions g;
  g.seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000'000);
  g.robots = *rc::gen::inRange(2, 10);
  g.types = *rc::gen::inRange(1, 4);
  g.subnetworks = *rc::gen::inRange(1, 3);
  g.depth = *rc::gen::inRange(1, 5);
  g.max_nodes = *rc::gen::inRange(3, 22);
  g.absent_share = share(*rc::gen::inRange(0, 2));
  g.or_share = share(*rc::gen::inRange(0, 6));
  g.window_share = share(*rc::gen::inRange(0, 5));
  g.tightness = share(*rc::gen::inRange(0, 11));
  g.reserve_share = share(*rc::gen::inRange(0, 11));
  g.inner_bid_share = share(*rc::gen::inRange(0, 6));
  g.acquaintance_density = share(*rc::gen::inRange(0, 8));
  return g;
}

TEST(CobaProperty, AllocationsPassTheCheckerAndNeverBeatTheOptimum) {
  check_cases(2500, [] {
    const model::GenerateOptions g = generated_options();
    const model::Instance inst = model::generate_instance(g);
    const model::IndexedInstance ix = model::index_instance(inst);
    std::string tag;
    const std::string bad = disagreement(inst, ix, false, &tag);
    RC_TAG(tag);
    if (!bad.empty()) RC_FAIL(bad + keep_failure(inst, "coba", g.seed));
  });
}

/// Readings A7 (docs/sim.md): the auctioneer also relays, through its own
/// acquaintances, on the leaves it keeps no reserve on.
TEST(CobaProperty, AllocationsPassTheCheckerWhenTheAuctioneerRelays) {
  check_cases(500, [] {
    model::GenerateOptions g = generated_options();
    // Leaves the auctioneer cannot do, acquaintances elsewhere that can.
    g.types = *rc::gen::inRange(2, 4);
    g.subnetworks = std::min(g.robots, *rc::gen::inRange(2, 4));
    g.acquaintance_density = share(*rc::gen::inRange(5, 11));
    g.auctioneer_relay_share = 1.0;
    const model::Instance inst = model::generate_instance(g);
    RC_PRE(std::any_of(inst.bids.begin(), inst.bids.end(), [&](const model::Bid& b) { return b.robot == inst.auction.auctioneer; }));
    const model::IndexedInstance ix = model::index_instance(inst);
    std::string tag;
    const std::string bad = disagreement(inst, ix, false, &tag);
    RC_TAG(tag);
    if (!bad.empty()) RC_FAIL(bad + keep_failure(inst, "coba-auctioneer-relays", g.seed));
    const HeuristicResult h = clear_coba(ix);
    const bool relayed = std::any_of(h.allocation.awards.begin(), h.allocation.awards.end(), [&](const model::Award& a) {
      return a.winner == model::WinnerKind::Indirect && a.robot == inst.auction.auctioneer;
    });
    RC_TAG(relayed ? "an award relayed by the auctioneer" : "none relayed by the auctioneer");
  });
}

/// One AND level of leaves, no constraints or windows, one sub-network, no
/// indirect bids, and every robot in the bids of one node at most.
model::Instance single_level(const model::GenerateOptions& base) {
  model::GenerateOptions g = base;
  g.depth = 1;
  g.or_share = 0.0;
  g.constraint_density = 0.0;
  g.point_constraint_share = 0.0;
  g.window_share = 0.0;
  g.subnetworks = 1;
  g.indirect_share = 0.0;
  model::Instance inst = model::generate_instance(g);
  std::map<std::string, std::string> node_of;  // robot → the one node it bids on
  std::erase_if(inst.bids, [&](const model::Bid& b) {
    const auto [it, fresh] = node_of.emplace(b.robot, b.node);
    return !fresh && it->second != b.node;
  });
  return inst;
}

TEST(CobaProperty, OneAndLevelWithoutConflictsIsClearedOptimally) {
  check_cases(1000, [] {
    model::GenerateOptions g;
    g.seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000'000);
    g.robots = *rc::gen::inRange(2, 9);
    g.types = *rc::gen::inRange(1, 3);
    g.min_branching = 1;
    g.max_branching = *rc::gen::inRange(1, 7);
    g.max_nodes = 8;
    g.reserve_share = share(*rc::gen::inRange(0, 11));
    g.inner_bid_share = share(*rc::gen::inRange(0, 11));
    g.absent_share = share(*rc::gen::inRange(0, 3));
    const model::Instance inst = single_level(g);
    RC_ASSERT(model::validate(inst).empty());
    const model::IndexedInstance ix = model::index_instance(inst);
    RC_ASSERT(ix.nodes[static_cast<std::size_t>(ix.root)].kind != model::NodeKind::Or);
    for (const model::IndexedNode& n : ix.nodes) RC_ASSERT(n.depth <= 1);
    std::string tag;
    const std::string bad = disagreement(inst, ix, true, &tag);
    RC_TAG(tag);
    if (!bad.empty()) RC_FAIL(bad + keep_failure(inst, "coba-single-level", g.seed));
  });
}

/// tests/regress/heuristic/<name>.json with <name>.expect ("allocated
/// <cost>" or "failed <reason>"), plus the file COBA_REPLAY names.
TEST(CobaRegress, ReplaysEveryInstanceWithItsKnownAnswer) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(COBA_SOURCE_DIR) / "tests" / "regress" / "heuristic";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (const char* replay = std::getenv("COBA_REPLAY")) files.emplace_back(replay);
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const model::LoadResult loaded = model::load_instance(file.string());
    ASSERT_TRUE(loaded.ok()) << loaded.error.message;
    const model::IndexedInstance ix = model::index_instance(loaded.instance);
    EXPECT_EQ(disagreement(loaded.instance, ix, false), "");
    fs::path expect = file;
    expect.replace_extension(".expect");
    if (!fs::exists(expect)) continue;
    std::ifstream in(expect);
    std::string word;
    in >> word;
    const HeuristicResult r = clear_coba(ix);
    if (word == "allocated") {
      double cost = 0.0;
      in >> cost;
      ASSERT_EQ(r.status, AllocationStatus::Allocated) << r.explanation;
      EXPECT_NEAR(r.cost, cost, 1e-6);
    } else {
      std::string reason;
      in >> reason;
      ASSERT_EQ(r.status, AllocationStatus::Failed);
      EXPECT_EQ(to_string(r.reason), reason) << r.explanation;
    }
  }
}

}  // namespace
}  // namespace coba::heuristic
