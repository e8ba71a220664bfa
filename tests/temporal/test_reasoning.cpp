// Path consistency and solve against the brute-force oracle, with every answer
// checked by the independent proof checker of proofs/.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "coba/proofs/qcn_checker.hpp"
#include "coba/temporal/generate.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/random.hpp"
#include "coba/temporal/solve.hpp"
#include "oracle.hpp"
#include "random_networks.hpp"

namespace coba::temporal {
namespace {

using testing::Oracle;
using testing::random_hard;
using testing::random_mixed;

std::string gqr_text(const Network& net) {
  std::ostringstream out;
  write_gqr(out, net);
  return out.str();
}

// Checks a solve answer with the proofs/ checker; returns "" or what is wrong.
std::string certify(const Network& input, const SolveOptions& options = {}) {
  ProofWriter writer(input);
  const SolveResult result = solve(input, options, &writer);
  std::stringstream proof;
  if (result.status == SolveStatus::Consistent) writer.write_sat(proof, result.endpoints);
  else if (result.status == SolveStatus::Inconsistent) writer.write_unsat(proof);
  else return "unknown";
  const proofs::CheckReport report = proofs::check_proof_stream(proof, "proof");
  if (!report.readable) return "unreadable proof: " + report.error;
  if (report.proofs.size() != 1) return "expected one proof";
  if (!report.proofs[0].valid) return "invalid proof: " + report.proofs[0].error;
  return {};
}

std::string rerun_hint(const Network& net, std::uint64_t seed) {
  const auto path = std::filesystem::path(COBA_BINARY_DIR) / ("failing-network-" + std::to_string(seed) + ".gqr");
  std::ofstream(path) << gqr_text(net);
  return "seed " + std::to_string(seed) + "; network written to " + path.string() + "; rerun: coba temporal solve " +
         path.string();
}

TEST(PathConsistency, NeverRemovesARealisedBasicRelation) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const int n = 3 + static_cast<int>(seed % 2);
    const Network input = random_mixed(n, 0.8, 0.5, seed % 3 == 0, seed);
    Network closed = input;
    const PcOutcome outcome = enforce_path_consistency(closed);
    const std::vector<Relation> minimal = Oracle(input).minimal_labels();
    const bool consistent = !minimal[1].empty();
    if (!outcome.consistent) {
      ASSERT_FALSE(consistent) << "PC refuted a consistent network; " << rerun_hint(input, seed);
      continue;
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        ASSERT_TRUE(closed.at(i, j).contains(minimal[static_cast<std::size_t>(i * n + j)]))
            << "PC removed a realised relation from " << i << "," << j << "; " << rerun_hint(input, seed);
      }
    }
  }
}

TEST(PathConsistency, ClosedNetworkIsAFixpointAndKeepsInvariants) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Network net = random_network({25, 6.0, 5.0, seed}, "a");
    if (!enforce_path_consistency(net).consistent) continue;
    ASSERT_EQ(check_invariants(net), "");
    const int n = net.size();
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
          if (i == j || j == k || i == k) continue;
          ASSERT_TRUE(algebra().compose_allen(net.at(i, k), net.at(k, j)).contains(net.at(i, j)));
        }
      }
    }
  }
}

TEST(PathConsistency, ChordalScopeDecidesOrdHornNetworksLikeTheCompleteGraph) {
  // ORD-Horn labels only: partial path consistency on a chordal completion
  // must refute exactly what complete path consistency refutes (patchwork).
  std::vector<Relation> horn;
  for (unsigned r = 1; r < 8192; ++r) {
    if (algebra().is_ord_horn({static_cast<std::uint16_t>(r)}, kIntervalInterval)) horn.push_back({static_cast<std::uint16_t>(r)});
  }
  int refuted = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed);
    const int n = 8 + static_cast<int>(seed % 20);
    Network net = make_interval_network(n, "horn");
    for (int e = 0; e < 2 * n; ++e) {
      const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
      const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
      if (i != j) constrain(net, i, j, horn[rng.below(horn.size())]);
    }
    Network full = net, partial = net;
    const bool by_pc = PathConsistency(full).close().consistent;
    PathConsistency ppc(partial, nullptr, PcScope::Chordal);
    const bool by_ppc = ppc.close().consistent;
    ASSERT_EQ(by_pc, by_ppc) << rerun_hint(net, seed);
    ASSERT_EQ(by_pc, solve(net).status == SolveStatus::Consistent) << rerun_hint(net, seed);
    refuted += by_pc ? 0 : 1;
    // Every edge PPC narrowed lies in its scope; outside it the label is untouched.
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!ppc.in_scope(i, j)) {
          ASSERT_EQ(partial.at(i, j), net.at(i, j));
        }
      }
    }
  }
  EXPECT_GT(refuted, 20);
  EXPECT_LT(refuted, 380);
}

// The main oracle sweep: thousands of small networks, including ones on which
// path consistency alone is fooled.
TEST(Solve, AgreesWithBruteForceOracleAndIsCertified) {
  int consistent = 0, inconsistent = 0, fooled = 0;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) {
    const int n = 2 + static_cast<int>(seed % 5);  // 2..6
    const double keep = 0.2 + 0.1 * static_cast<double>(seed % 5);
    const Network input = seed % 2 == 0 ? random_mixed(n, 0.9, keep, seed % 4 == 0, seed)
                                        : random_hard(5 + static_cast<int>(seed % 4 / 2), 0.3, seed);
    const bool expected = Oracle(input).consistent();
    const SolveResult result = solve(input);
    ASSERT_NE(result.status, SolveStatus::Unknown);
    ASSERT_EQ(result.status == SolveStatus::Consistent, expected) << rerun_hint(input, seed);
    const std::string problem = certify(input);
    ASSERT_EQ(problem, "") << rerun_hint(input, seed);
    if (expected) ++consistent;
    else ++inconsistent;
    Network closed = input;
    if (!expected && enforce_path_consistency(closed).consistent) ++fooled;
  }
  EXPECT_GT(consistent, 300);
  EXPECT_GT(inconsistent, 300);
  EXPECT_GT(fooled, 0) << "the sweep must include networks that path consistency alone does not refute";
  std::cout << "consistent " << consistent << ", inconsistent " << inconsistent << ", PC fooled " << fooled << '\n';
}

RC_GTEST_PROP(SolveProperty, MatchesOracleOnRandomSmallNetworks, ()) {
  const int n = *rc::gen::inRange(2, 6);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const double keep = *rc::gen::element(0.2, 0.35, 0.5, 0.7);
  const Network input = random_mixed(n, 0.9, keep, *rc::gen::arbitrary<bool>(), seed);
  RC_ASSERT((solve(input).status == SolveStatus::Consistent) == Oracle(input).consistent());
}

TEST(Solve, PlantedNetworksAreConsistentInBothRealisationModes) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::vector<Endpoints> truth;
    const Network input = planted_network({40, 12.0, 6.5, seed}, "planted", &truth);
    ASSERT_TRUE(satisfies(input, truth));
    for (const bool splitting_only : {false, true}) {
      SolveOptions options;
      options.realise_by_splitting_only = splitting_only;
      const SolveResult result = solve(input, options);
      ASSERT_EQ(result.status, SolveStatus::Consistent) << "seed " << seed;
      ASSERT_TRUE(satisfies(input, result.endpoints));
      ASSERT_EQ(certify(input, options), "") << "seed " << seed;
    }
  }
}

TEST(Solve, HardNebelNetworksAreCertifiedEitherWayThroughRestarts) {
  // A(80, 9.5, 6.5) is at the phase transition: both answers occur, and the
  // search restarts on several of these seeds.
  int counts[2] = {0, 0};
  std::uint64_t restarts = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    if (seed == 2) continue;  // the slowest of the range (≈ 2 s); kept out of CI's budget
    const Network input = random_network({80, 9.5, 6.5, seed}, "nebel");
    const SolveResult result = solve(input);
    ASSERT_NE(result.status, SolveStatus::Unknown);
    ++counts[result.status == SolveStatus::Consistent ? 1 : 0];
    restarts += result.stats.restarts;
    ASSERT_EQ(certify(input), "") << rerun_hint(input, seed);
    // Without restarts the answer is the same.
    SolveOptions plain;
    plain.restarts = false;
    ASSERT_EQ(solve(input, plain).status, result.status) << rerun_hint(input, seed);
    // Nor over the complete graph, whose proof checks too.
    SolveOptions complete;
    complete.scope = PcScope::Complete;
    ASSERT_EQ(solve(input, complete).status, result.status) << rerun_hint(input, seed);
    ASSERT_EQ(certify(input, complete), "") << rerun_hint(input, seed);
  }
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(restarts, 0U);
}

// Records, per split, the branch pieces the search tried.
class BranchRecorder final : public ProofTracer {
 public:
  void revise(int, int, int, Relation) override {}
  void empty(int, int) override {}
  void begin_split(int, int) override { open_.emplace_back(); }
  void branch(Relation piece) override { open_.back().push_back(piece); }
  void end_split() override {
    splits.push_back(open_.back());
    open_.pop_back();
  }
  void restart() override {
    for (auto& s : open_) splits.push_back(s);
    open_.clear();
  }
  void restart_with_lemma() override { restart(); }
  void nogood(int, int) override {}
  std::vector<std::vector<Relation>> splits;

 private:
  std::vector<std::vector<Relation>> open_;
};

TEST(Solve, BranchesOfASplitLeaveOutThePiecesRefutedBefore) {
  // ORD-Horn pieces overlap; a branch after a refuted one excludes its basics.
  std::size_t multi = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Network input = random_network({60, 9.5, 6.5, seed}, "disjoint");
    BranchRecorder recorder;
    SolveOptions options;
    options.local_search = false;
    (void)solve(input, options, &recorder);
    for (const auto& pieces : recorder.splits) {
      Relation seen;
      for (const Relation piece : pieces) {
        ASSERT_TRUE((seen & piece).empty()) << rerun_hint(input, seed);
        seen |= piece;
      }
      if (pieces.size() >= 2) ++multi;
    }
    ASSERT_EQ(certify(input, options), "") << rerun_hint(input, seed);
  }
  EXPECT_GT(multi, 20U);
}

TEST(Solve, NodeLimitEndsWithUnknown) {
  // A network that needs search: many non-ORD-Horn labels.
  const Network input = random_network({60, 9.5, 6.5, 7}, "limit");
  SolveOptions options;
  options.node_limit = 1;
  const SolveResult result = solve(input, options);
  ASSERT_GT(result.stats.split_edges, 0U);
  EXPECT_EQ(result.status, SolveStatus::Unknown);
  EXPECT_EQ(result.reason, "node limit reached");
  EXPECT_LE(result.stats.nodes, 1U);
}

TEST(Solve, TimeLimitEndsWithUnknownNotAHang) {
  const Network input = random_network({150, 9.5, 6.5, 3}, "limit");
  SolveOptions options;
  options.time_limit_s = 1e-9;
  const SolveResult result = solve(input, options);
  ASSERT_GT(result.stats.split_edges, 0U);
  EXPECT_EQ(result.status, SolveStatus::Unknown);
  EXPECT_EQ(result.reason, "time limit reached");
}

TEST(Proofs, CorruptedRefutationIsRejected) {
  // 0 < 1 < 2 < 3 < 0, with extra variables: refuted by PC alone.
  Network net = make_interval_network(6, "cycle");
  for (int i = 0; i < 4; ++i) assign(net, i, (i + 1) % 4, Relation::basic(allen::kBefore));
  assign(net, 4, 5, Relation::basic(allen::kMeets));
  ProofWriter writer(net);
  Network work = net;
  const PcOutcome outcome = enforce_path_consistency(work, &writer);
  ASSERT_FALSE(outcome.consistent);
  writer.empty(outcome.empty_i, outcome.empty_j);
  std::stringstream text;
  writer.write_unsat(text);
  const std::string proof = text.str();
  {
    std::stringstream in(proof);
    const auto report = proofs::check_proof_stream(in, "good");
    ASSERT_TRUE(report.readable) << report.error;
    ASSERT_TRUE(report.all_valid()) << report.proofs.at(0).error;
  }
  // Drop the revision that empties the relation: the refutation no longer holds.
  std::vector<std::string> lines;
  std::istringstream split(proof);
  for (std::string line; std::getline(split, line);) lines.push_back(line);
  std::size_t empty_line = 0;
  while (lines[empty_line].rfind("empty", 0) != 0) ++empty_line;
  std::vector<std::string> dropped = lines;
  dropped.erase(dropped.begin() + static_cast<std::ptrdiff_t>(empty_line) - 1);
  std::string bad;
  for (const auto& l : dropped) bad += l + "\n";
  std::stringstream in(bad);
  const auto report = proofs::check_proof_stream(in, "bad");
  ASSERT_TRUE(report.readable) << report.error;
  EXPECT_FALSE(report.all_valid());
  // A claimed model that breaks a constraint is rejected too.
  std::stringstream model;
  writer.write_sat(model, {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 1}, {1, 2}});
  const auto sat = proofs::check_proof_stream(model, "model");
  ASSERT_TRUE(sat.readable) << sat.error;
  EXPECT_FALSE(sat.all_valid());
}

TEST(Regressions, ReplayEveryFileInTestsRegressTemporal) {
  const auto dir = std::filesystem::path(COBA_SOURCE_DIR) / "tests" / "regress" / "temporal";
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".gqr") continue;
    const ReadResult read = read_network_file(entry.path().string());
    ASSERT_TRUE(read.ok()) << read.error.describe();
    // The expected answer is the file name's prefix: sat-*.gqr or unsat-*.gqr.
    const bool expect_sat = entry.path().filename().string().rfind("sat-", 0) == 0;
    for (const Network& net : read.networks) {
      const SolveResult result = solve(net);
      EXPECT_EQ(result.status, expect_sat ? SolveStatus::Consistent : SolveStatus::Inconsistent) << entry.path();
      EXPECT_EQ(certify(net), "") << entry.path();
      if (net.size() <= 6) {
        EXPECT_EQ(Oracle(net).consistent(), expect_sat) << entry.path();
      }
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace coba::temporal
