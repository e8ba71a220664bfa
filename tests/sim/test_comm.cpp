// sim/comm and sim/team: the loss model, who hears whom, sub-networks against
// a brute-force transitive closure, message delivery, social entropy.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "coba/sim/comm.hpp"
#include "coba/sim/random.hpp"
#include "coba/sim/team.hpp"

namespace coba::sim {
namespace {

TEST(PacketLoss, IsTheGaussianCdfOfTheReliabilityFactor) {
  const CommConfig comm;  // (μ₂, σ₂²) = (120, 10)
  const double sigma = std::sqrt(10.0);
  EXPECT_DOUBLE_EQ(packet_loss(120.0, comm), 0.5);
  EXPECT_NEAR(packet_loss(120.0 + sigma, comm), 0.841344746, 1e-9);
  EXPECT_NEAR(packet_loss(120.0 - 2 * sigma, comm), 0.022750132, 1e-9);
  EXPECT_LT(packet_loss(100.0, comm), 1e-9);
  EXPECT_GT(packet_loss(140.0, comm), 1.0 - 1e-9);
  double previous = 0.0;
  for (double d = 0.0; d <= 300.0; d += 0.5) {
    const double p = packet_loss(d, comm);
    EXPECT_GE(p, previous) << d;
    previous = p;
  }
  // A better reliability factor loses less at every distance.
  const CommConfig better{180.0, 10.0};
  EXPECT_LT(packet_loss(150.0, better), packet_loss(150.0, comm));
}

TEST(Hearing, IsSymmetricAndEndsAtMu2) {
  const CommConfig comm;
  EXPECT_TRUE(hears({0, 0}, {120, 0}, comm));
  EXPECT_FALSE(hears({0, 0}, {120.001, 0}, comm));
  EXPECT_TRUE(hears({50, 60}, {122, 156}, comm));  // distance exactly 120
  EXPECT_EQ(hears({0, 0}, {80, 95}, comm), hears({80, 95}, {0, 0}, comm));
}

/// The section of a point by definition: the column c with c·w/C <= x <
/// (c+1)·w/C (the last one when x = w), the same for rows; row-major.
int naive_section(model::Point2 p, const Sections& s) {
  const auto index = [](double v, double side, int count) {
    int k = 0;
    while (k + 1 < count && v >= static_cast<double>(k + 1) * side / static_cast<double>(count)) ++k;
    return k;
  };
  return index(p.y, s.height, s.rows) * s.columns + index(p.x, s.width, s.columns);
}

/// Sub-networks by definition: the transitive closure of hearing within a
/// section (Floyd-Warshall on booleans).
std::vector<std::vector<bool>> closure(const std::vector<model::Point2>& pos, const CommConfig& comm, const Sections& sections = {}) {
  const std::size_t n = pos.size();
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const bool same_section = naive_section(pos[i], sections) == naive_section(pos[j], sections);
      reach[i][j] = i == j || (same_section && hears(pos[i], pos[j], comm));
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) reach[i][j] = reach[i][j] || (reach[i][k] && reach[k][j]);
    }
  }
  return reach;
}

RC_GTEST_PROP(Topology, ComponentsAreTheClosureOfHearing, ()) {
  const int n = *rc::gen::inRange(1, 40);
  const auto mu2 = static_cast<double>(*rc::gen::inRange(20, 200));
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  std::mt19937_64 rng = make_stream(seed, Stream::Motion);
  std::vector<model::Point2> pos;
  for (int i = 0; i < n; ++i) pos.push_back({uniform(rng, 0, 400), uniform(rng, 0, 400)});
  const CommConfig comm{mu2, 10.0};
  const Topology t = compute_topology(pos, comm);
  const auto reach = closure(pos, comm);
  int labels = 0;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (t.component[ui] == i) ++labels;
    // The label is the smallest member.
    int smallest = i;
    for (int j = 0; j < n; ++j) {
      if (reach[ui][static_cast<std::size_t>(j)]) smallest = std::min(smallest, j);
    }
    RC_ASSERT(t.component[ui] == smallest);
    for (int j = 0; j < n; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      RC_ASSERT(t.same_subnetwork(i, j) == reach[ui][uj]);
    }
  }
  RC_ASSERT(t.components == labels);
}

TEST(Sections, ARobotIsInTheSectionItsPositionLiesIn) {
  const Sections s{400.0, 300.0, 4, 3};  // cells 100 × 100
  EXPECT_EQ(s.section_of({0, 0}), 0);
  EXPECT_EQ(s.section_of({99.9, 99.9}), 0);
  EXPECT_EQ(s.section_of({100, 0}), 1);  // a border belongs to the section right of it
  EXPECT_EQ(s.section_of({399.9, 0}), 3);
  EXPECT_EQ(s.section_of({400, 300}), 11);  // the far corner is in the last section
  EXPECT_EQ(s.section_of({0, 100}), 4);
  EXPECT_EQ(s.section_of({250, 250}), 10);
  EXPECT_EQ(s.section_of({-5, 500}), 8);  // outside: the nearest section
  EXPECT_EQ(Sections{}.section_of({1e9, -1e9}), 0);  // one section holds everything
  SimConfig c;
  c.comm.sections = {3, 2};
  const Sections from = Sections::of(c);
  EXPECT_EQ(from.columns, 3);
  EXPECT_EQ(from.rows, 2);
  EXPECT_EQ(from.width, 400.0);
}

TEST(Sections, NoLinkCrossesASectionsBorder) {
  const CommConfig comm;  // μ₂ = 120
  const Sections halves{400.0, 400.0, 2, 1};
  // 0 and 1 are 2 apart across the border x = 200; 1 and 2 are in one half.
  const std::vector<model::Point2> pos = {{199, 10}, {201, 10}, {300, 10}};
  const Topology t = compute_topology(pos, comm, halves);
  EXPECT_EQ(t.components, 2);
  EXPECT_FALSE(t.same_subnetwork(0, 1));
  EXPECT_TRUE(t.same_subnetwork(1, 2));
  EXPECT_EQ(t.section, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(delivery_probability(t, pos, 0, 1, comm), 0.0);
  EXPECT_GT(delivery_probability(t, pos, 1, 2, comm), 0.99);
  // One section: the same robots are one sub-network.
  EXPECT_EQ(compute_topology(pos, comm).components, 1);
}

RC_GTEST_PROP(Topology, ComponentsAreTheClosureOfHearingWithinSections, ()) {
  const int n = *rc::gen::inRange(1, 40);
  const auto mu2 = static_cast<double>(*rc::gen::inRange(20, 300));
  const Sections sections{400.0, 400.0, *rc::gen::inRange(1, 5), *rc::gen::inRange(1, 5)};
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  std::mt19937_64 rng = make_stream(seed, Stream::Motion);
  std::vector<model::Point2> pos;
  for (int i = 0; i < n; ++i) pos.push_back({uniform(rng, 0, 400), uniform(rng, 0, 400)});
  const CommConfig comm{mu2, 10.0};
  const Topology t = compute_topology(pos, comm, sections);
  const auto reach = closure(pos, comm, sections);
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    RC_ASSERT(t.section[ui] == naive_section(pos[ui], sections));
    for (int j = 0; j < n; ++j) RC_ASSERT(t.same_subnetwork(i, j) == reach[ui][static_cast<std::size_t>(j)]);
  }
}

RC_GTEST_PROP(Delivery, MessagesTakeAShortestHopPathOfHeardLinks, ()) {
  const int n = *rc::gen::inRange(1, 30);
  const auto mu2 = static_cast<double>(*rc::gen::inRange(20, 200));
  const Sections sections{400.0, 400.0, *rc::gen::inRange(1, 3), *rc::gen::inRange(1, 3)};
  std::mt19937_64 rng = make_stream(*rc::gen::arbitrary<std::uint64_t>(), Stream::Motion);
  std::vector<model::Point2> pos;
  for (int i = 0; i < n; ++i) pos.push_back({uniform(rng, 0, 400), uniform(rng, 0, 400)});
  const CommConfig comm{mu2, 10.0};
  const Topology t = compute_topology(pos, comm, sections);
  // Hop distances by definition: Floyd-Warshall over heard links within a section.
  const auto un = static_cast<std::size_t>(n);
  constexpr int kFar = 1 << 20;
  std::vector<std::vector<int>> hops(un, std::vector<int>(un, kFar));
  const auto linked = [&](std::size_t i, std::size_t j) {
    return naive_section(pos[i], sections) == naive_section(pos[j], sections) && hears(pos[i], pos[j], comm);
  };
  for (std::size_t i = 0; i < un; ++i) {
    for (std::size_t j = 0; j < un; ++j) hops[i][j] = i == j ? 0 : linked(i, j) ? 1 : kFar;
  }
  for (std::size_t k = 0; k < un; ++k) {
    for (std::size_t i = 0; i < un; ++i) {
      for (std::size_t j = 0; j < un; ++j) hops[i][j] = std::min(hops[i][j], hops[i][k] + hops[k][j]);
    }
  }
  const int from = *rc::gen::inRange(0, n), to = *rc::gen::inRange(0, n);
  const std::vector<int> path = message_path(t, comm, from, to);
  const int truth = hops[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)];
  if (truth == kFar) {
    RC_ASSERT(path.empty());
    RC_ASSERT(delivery_probability(t, pos, from, to, comm) == 0.0);
    return;
  }
  RC_ASSERT(static_cast<int>(path.size()) == truth + 1);
  RC_ASSERT(path.front() == from && path.back() == to);
  double product = 1.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    RC_ASSERT(linked(static_cast<std::size_t>(path[k - 1]), static_cast<std::size_t>(path[k])));
    product *= 1.0 - packet_loss(model::distance(pos[static_cast<std::size_t>(path[k - 1])], pos[static_cast<std::size_t>(path[k])]), comm);
  }
  RC_ASSERT(std::abs(delivery_probability(t, pos, from, to, comm) - product) <= 1e-12);
}

TEST(Delivery, MultipliesTheHopsOfTheShortestPath) {
  const CommConfig comm;
  // A chain 0 — 1 — 2 at 118 apart (each hop lossy), 3 far away.
  const std::vector<model::Point2> pos = {{0, 0}, {118, 0}, {236, 0}, {400, 400}};
  const Topology t = compute_topology(pos, comm);
  ASSERT_EQ(t.components, 2);
  const double hop = 1.0 - packet_loss(118.0, comm);
  EXPECT_DOUBLE_EQ(delivery_probability(t, pos, 0, 1, comm), hop);
  EXPECT_DOUBLE_EQ(delivery_probability(t, pos, 0, 2, comm), hop * hop);
  EXPECT_DOUBLE_EQ(delivery_probability(t, pos, 2, 0, comm), hop * hop);
  EXPECT_EQ(delivery_probability(t, pos, 0, 3, comm), 0.0);
  EXPECT_EQ(delivery_probability(t, pos, 3, 3, comm), 1.0);
}

TEST(Delivery, LosesMessagesAtTheModelsRate) {
  const CommConfig comm;
  const std::vector<model::Point2> pos = {{0, 0}, {120, 0}};  // loss exactly 1/2
  const Topology t = compute_topology(pos, comm);
  std::mt19937_64 rng = make_stream(7, Stream::Messages, 0);
  CommStats stats;
  for (int k = 0; k < 20000; ++k) (void)deliver(t, pos, 0, 1, comm, rng, stats);
  EXPECT_EQ(stats.sent, 20000);
  EXPECT_EQ(stats.delivered + stats.lost, stats.sent);
  EXPECT_NEAR(static_cast<double>(stats.delivered) / 20000.0, 0.5, 0.02);  // 5.6σ: fixed seed, cannot flake
}

TEST(SocialEntropy, MatchesTable2) {
  // Table 2: n_TYPE1/n_TYPE2/n_TYPE3 and Het(R) to two decimals.
  struct Row {
    std::array<int, 3> counts;
    double entropy;
  };
  const std::array<Row, 8> table2 = {{{{9, 9, 2}, 1.37},
                                      {{8, 8, 4}, 1.52},
                                      {{7, 7, 6}, 1.58},
                                      {{6, 6, 8}, 1.57},
                                      {{5, 5, 10}, 1.50},
                                      {{4, 4, 12}, 1.37},
                                      {{3, 3, 14}, 1.18},
                                      {{2, 2, 16}, 0.92}}};
  for (const Row& row : table2) {
    const double het = social_entropy(row.counts);
    EXPECT_NEAR(het, row.entropy, 0.005) << row.counts[0] << "/" << row.counts[1] << "/" << row.counts[2];
    EXPECT_EQ(std::round(het * 100.0) / 100.0, row.entropy);
  }
  EXPECT_EQ(social_entropy(std::array<int, 3>{20, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(social_entropy(std::array<int, 2>{5, 5}), 1.0);
}

}  // namespace
}  // namespace coba::sim
