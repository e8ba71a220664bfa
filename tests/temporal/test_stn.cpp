// Simple temporal networks: earliest schedules, negative cycles and strict
// constraints, by hand and against random networks.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "coba/temporal/stn.hpp"

namespace coba::temporal {
namespace {

// t_to - t_from <= bound (< when strict).
DifferenceConstraint le(int to, int from, double bound) { return {from, to, bound, false}; }
DifferenceConstraint lt(int to, int from, double bound) { return {from, to, bound, true}; }
// t_to - t_from >= bound (> when strict).
DifferenceConstraint ge(int to, int from, double bound) { return {to, from, -bound, false}; }
DifferenceConstraint gt(int to, int from, double bound) { return {to, from, -bound, true}; }

// The given constraints followed by the implicit t_0 - t_v <= 0, v = 1..n-1.
std::vector<DifferenceConstraint> with_implicit(const Stn& stn) {
  std::vector<DifferenceConstraint> all = stn.constraints;
  for (int v = 1; v < stn.nodes; ++v) all.push_back({v, 0, 0.0, false});
  return all;
}

// Empty when every constraint holds on `times` (strict ones strictly) and
// times are >= 0 with times[0] == 0; else what is wrong.
std::string schedule_violation(const Stn& stn, const StnResult& r) {
  if (r.times.size() != static_cast<std::size_t>(stn.nodes)) return "wrong number of times";
  if (r.times[0] != 0.0) return "origin not at 0";
  for (int v = 0; v < stn.nodes; ++v) {
    if (!(r.times[static_cast<std::size_t>(v)] >= 0.0)) return "node " + std::to_string(v) + " before the origin";
  }
  for (std::size_t k = 0; k < stn.constraints.size(); ++k) {
    const DifferenceConstraint& c = stn.constraints[k];
    const double diff = r.times[static_cast<std::size_t>(c.to)] - r.times[static_cast<std::size_t>(c.from)];
    const bool ok = c.strict ? diff < c.bound : diff <= c.bound;
    if (!ok) {
      return "constraint " + std::to_string(k) + ": t" + std::to_string(c.to) + " - t" + std::to_string(c.from) +
             " = " + std::to_string(diff) + (c.strict ? " not < " : " not <= ") + std::to_string(c.bound);
    }
    if (c.strict && !(diff <= c.bound - r.gap + 1e-9)) return "strict constraint " + std::to_string(k) + " within gap";
  }
  return {};
}

// Empty when r.negative_cycle is a closed walk over the constraints (in
// either direction) whose bounds sum below zero, or to zero through a strict
// constraint.
std::string cycle_violation(const Stn& stn, const StnResult& r) {
  const auto all = with_implicit(stn);
  const auto& cyc = r.negative_cycle;
  if (cyc.empty()) return "no cycle reported";
  double sum = 0.0;
  bool strict = false;
  for (const std::size_t k : cyc) {
    if (k >= all.size()) return "constraint index " + std::to_string(k) + " out of range";
    sum += all[k].bound;
    strict = strict || all[k].strict;
  }
  bool forward = true, backward = true;
  for (std::size_t p = 0; p < cyc.size(); ++p) {
    const auto& a = all[cyc[p]];
    const auto& b = all[cyc[(p + 1) % cyc.size()]];
    forward = forward && a.to == b.from;
    backward = backward && a.from == b.to;
  }
  if (!forward && !backward) return "the reported constraints do not form a closed walk";
  if (!(sum < 0.0 || (sum == 0.0 && strict))) return "cycle bound sum " + std::to_string(sum) + " is not negative";
  return {};
}

TEST(Stn, NoConstraintsEverythingAtOrigin) {
  const Stn stn{4, {}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.times, (std::vector<double>{0, 0, 0, 0}));
}

TEST(Stn, ChainEarliestSchedule) {
  // t1 >= t0 + 2, t2 >= t1 + 3, t3 >= t2 + 1, t3 <= t0 + 10.
  const Stn stn{4, {ge(1, 0, 2), ge(2, 1, 3), ge(3, 2, 1), le(3, 0, 10)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.times, (std::vector<double>{0, 2, 5, 6}));
  EXPECT_EQ(schedule_violation(stn, r), "");
}

TEST(Stn, ChainGivenOutOfOrder) {
  // The same chain listed backwards: Bellman-Ford needs several rounds.
  const Stn stn{5, {ge(4, 3, 4), ge(3, 2, 3), ge(2, 1, 2), ge(1, 0, 1)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.times, (std::vector<double>{0, 1, 3, 6, 10}));
}

TEST(Stn, WindowAndLongestPath) {
  // t1 in [3, 7]; t2 - t1 in [2, 4]; t3 >= 9 and t3 - t2 <= 1, so t2 >= 8,
  // which in turn pushes t1 to t2 - 4 = 4.
  const Stn stn{4, {le(1, 0, 7), ge(1, 0, 3), ge(2, 1, 2), le(2, 1, 4), ge(3, 0, 9), le(3, 2, 1)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.times, (std::vector<double>{0, 4, 8, 9}));
  EXPECT_EQ(schedule_violation(stn, r), "");
}

TEST(Stn, ZeroCycleWithoutStrictIsConsistent) {
  // t1 - t0 == 2 exactly.
  const Stn stn{2, {le(1, 0, 2), ge(1, 0, 2)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.times, (std::vector<double>{0, 2}));
}

TEST(Stn, InconsistentWindow) {
  // t1 <= 3 and t1 >= 5.
  const Stn stn{2, {le(1, 0, 3), ge(1, 0, 5)}};
  const StnResult r = solve_stn(stn);
  ASSERT_FALSE(r.consistent);
  EXPECT_EQ(cycle_violation(stn, r), "");
  std::vector<std::size_t> sorted = r.negative_cycle;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::size_t>{0, 1}));
}

TEST(Stn, InconsistentLongCycle) {
  // t1 >= t0 + 1, t2 >= t1 + 1, t3 >= t2 + 1, t3 <= t1 + 1 (cycle 1-2-3 of sum -1),
  // plus irrelevant constraints.
  const Stn stn{5, {le(4, 0, 100), ge(1, 0, 1), ge(2, 1, 1), ge(3, 2, 1), le(3, 1, 1), ge(4, 3, 0)}};
  const StnResult r = solve_stn(stn);
  ASSERT_FALSE(r.consistent);
  EXPECT_EQ(cycle_violation(stn, r), "");
  std::vector<std::size_t> sorted = r.negative_cycle;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::size_t>{2, 3, 4}));
}

TEST(Stn, InconsistentThroughImplicitOriginConstraint) {
  // t1 - t0 <= -1: t1 would be before the origin.
  const Stn stn{3, {le(1, 0, -1)}};
  const StnResult r = solve_stn(stn);
  ASSERT_FALSE(r.consistent);
  EXPECT_EQ(cycle_violation(stn, r), "");
  // The cycle uses the implicit "t1 >= t0", numbered constraints.size() + 0.
  EXPECT_NE(std::find(r.negative_cycle.begin(), r.negative_cycle.end(), std::size_t{1}), r.negative_cycle.end());
}

TEST(Stn, StrictZeroCycleIsInconsistent) {
  // t1 - t2 < 0 and t2 - t1 <= 0.
  const Stn stn{3, {lt(1, 2, 0), le(2, 1, 0)}};
  const StnResult r = solve_stn(stn);
  ASSERT_FALSE(r.consistent);
  EXPECT_EQ(cycle_violation(stn, r), "");
}

TEST(Stn, StrictBeforeOriginIsInconsistent) {
  // t1 - t0 < 0 contradicts t1 >= t0.
  const Stn stn{2, {lt(1, 0, 0)}};
  const StnResult r = solve_stn(stn);
  ASSERT_FALSE(r.consistent);
  EXPECT_EQ(cycle_violation(stn, r), "");
}

TEST(Stn, StrictGapIsPositiveAndHolds) {
  // t0 - t1 < 0, i.e. t1 > t0; t2 > t1.
  const Stn stn{3, {lt(0, 1, 0), gt(2, 1, 0)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_GT(r.gap, 0.0);
  EXPECT_LE(r.gap, 1.0);
  EXPECT_GT(r.times[1], 0.0);
  EXPECT_GT(r.times[2], r.times[1]);
  EXPECT_EQ(r.times, (std::vector<double>{0, r.gap, 2 * r.gap}));
  EXPECT_EQ(schedule_violation(stn, r), "");
}

TEST(Stn, StrictOpenWindow) {
  // 0 < t1 < 1: the gap is the largest keeping both: 1/2.
  const Stn stn{2, {gt(1, 0, 0), lt(1, 0, 1)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.gap, 0.5);
  EXPECT_EQ(r.times, (std::vector<double>{0, 0.5}));
  EXPECT_EQ(schedule_violation(stn, r), "");
}

TEST(Stn, StrictGapRespectsMaxGap) {
  const Stn stn{3, {gt(1, 0, 0), gt(2, 1, 0), le(2, 0, 10)}};
  const StnResult r = solve_stn(stn, 0.25);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.gap, 0.25);
  EXPECT_EQ(r.times, (std::vector<double>{0, 0.25, 0.5}));
}

TEST(Stn, StrictChainSqueezedIntoWindow) {
  // 0 < t1 < t2 < t3 <= 1: three strict steps within 1.
  const Stn stn{4, {gt(1, 0, 0), gt(2, 1, 0), gt(3, 2, 0), le(3, 0, 1)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_GT(r.gap, 0.0);
  EXPECT_EQ(schedule_violation(stn, r), "");
}

TEST(Stn, TightConstraintsHoldExactlyWithAFractionalGap) {
  // Found by a random search: the gap limit is 1/3 here, and with gap 1/3
  // t4 - t2 came out as -0.9999999999999999 by rounding, violating
  // t2 - t4 <= -1. Every constraint must hold exactly on the returned doubles.
  const Stn stn{6,
                {le(1, 5, -5), le(2, 4, -1), lt(2, 3, 1), le(0, 4, 3), lt(0, 5, -6), lt(5, 2, 6), le(4, 2, 1),
                 lt(0, 0, 3)}};
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  EXPECT_GT(r.gap, 0.0);
  EXPECT_LE(r.gap, 1.0 / 3.0);
  EXPECT_EQ(schedule_violation(stn, r), "");
}

// ------------------------------------------------------------ random STNs

Stn random_stn() {
  Stn stn;
  stn.nodes = *rc::gen::inRange(1, 7);
  const int count = *rc::gen::inRange(0, 13);
  for (int k = 0; k < count; ++k) {
    DifferenceConstraint c;
    c.from = *rc::gen::inRange(0, stn.nodes);
    c.to = *rc::gen::inRange(0, stn.nodes);
    c.bound = *rc::gen::inRange(-10, 11);
    c.strict = *rc::gen::inRange(0, 4) == 0;
    stn.constraints.push_back(c);
  }
  return stn;
}

RC_GTEST_PROP(StnProperty, ScheduleHoldsOrCycleIsReal, ()) {
  const Stn stn = random_stn();
  const StnResult r = solve_stn(stn);
  if (r.consistent) {
    const std::string why = schedule_violation(stn, r);
    RC_LOG() << why;
    RC_ASSERT(why.empty());
    const bool any_strict =
        std::any_of(stn.constraints.begin(), stn.constraints.end(), [](const auto& c) { return c.strict; });
    if (any_strict) RC_ASSERT(r.gap > 0.0);
  } else {
    const std::string why = cycle_violation(stn, r);
    RC_LOG() << why;
    RC_ASSERT(why.empty());
  }
}

// Without strict constraints the earliest schedule is t_v = -dist(v, origin)
// over edges from -> to of weight bound (plus v -> origin of weight 0), and it
// exists exactly when no cycle is negative: checked by Floyd-Warshall.
RC_GTEST_PROP(StnProperty, NonStrictMatchesFloydWarshall, ()) {
  Stn stn = random_stn();
  for (auto& c : stn.constraints) c.strict = false;
  const auto n = static_cast<std::size_t>(stn.nodes);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> dist(n, std::vector<double>(n, kInf));
  for (std::size_t v = 0; v < n; ++v) dist[v][v] = 0.0;
  for (const auto& c : with_implicit(stn)) {
    auto& d = dist[static_cast<std::size_t>(c.from)][static_cast<std::size_t>(c.to)];
    d = std::min(d, c.bound);
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (dist[i][k] + dist[k][j] < dist[i][j]) dist[i][j] = dist[i][k] + dist[k][j];
      }
    }
  }
  bool negative = false;
  for (std::size_t v = 0; v < n; ++v) negative = negative || dist[v][v] < 0.0;
  const StnResult r = solve_stn(stn);
  RC_ASSERT(r.consistent == !negative);
  if (r.consistent) {
    for (std::size_t v = 0; v < n; ++v) RC_ASSERT(r.times[v] == -dist[v][0] + 0.0);
  }
}

}  // namespace
}  // namespace coba::temporal
