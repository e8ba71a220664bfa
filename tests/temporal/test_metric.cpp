// The metric layer: qualitative relations with durations and windows, by
// hand and against brute-force enumeration of integer schedules.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "coba/temporal/metric.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::temporal {
namespace {

constexpr Sort kI = Sort::Interval, kP = Sort::Point;

Relation basic_rel(SortPair pair, const char* name) {
  const auto b = parse_basic(pair, name);
  EXPECT_TRUE(b.has_value()) << name;
  return Relation::basic(b.value_or(0));
}

Relation rel_of(SortPair pair, std::initializer_list<const char*> names) {
  Relation out{};
  for (const char* name : names) out |= basic_rel(pair, name);
  return out;
}

TimeBounds fixed(double duration, std::optional<double> release = {}, std::optional<double> deadline = {}) {
  return TimeBounds{duration, duration, release, deadline};
}

TimeBounds point(std::optional<double> release = {}, std::optional<double> deadline = {}) {
  return TimeBounds{0.0, 0.0, release, deadline};
}

// The basic relations realised by the returned (double) times, computed
// exactly: only the order of the endpoint values matters, so each value is
// replaced by its rank among all of them.
std::vector<Endpoints> ranked(const MetricResult& r) {
  std::vector<double> values = r.start;
  values.insert(values.end(), r.end.begin(), r.end.end());
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  const auto rank = [&](double x) {
    return static_cast<std::int64_t>(std::lower_bound(values.begin(), values.end(), x) - values.begin());
  };
  std::vector<Endpoints> out;
  for (std::size_t v = 0; v < r.start.size(); ++v) out.push_back({rank(r.start[v]), rank(r.end[v])});
  return out;
}

int realised(const MetricNetwork& net, const MetricResult& r, int i, int j) {
  const auto e = ranked(r);
  return basic_between(net.qualitative.pair(i, j), e[static_cast<std::size_t>(i)], e[static_cast<std::size_t>(j)]);
}

// Empty when the result meets every relation, duration and window of `net`.
std::string schedule_violation(const MetricNetwork& net, const MetricResult& r) {
  const Network& q = net.qualitative;
  const auto n = static_cast<std::size_t>(q.size());
  if (r.start.size() != n || r.end.size() != n) return "wrong number of times";
  for (std::size_t v = 0; v < n; ++v) {
    const TimeBounds& b = net.bounds[v];
    const double s = r.start[v], e = r.end[v];
    const std::string who = "variable " + std::to_string(v) + " [" + std::to_string(s) + ", " + std::to_string(e) + "]";
    if (!(s >= 0.0)) return who + " starts before the origin";
    if (q.sorts[v] == kP) {
      if (s != e) return who + ": a point with start != end";
    } else {
      if (!(e > s)) return who + ": an interval with end <= start";
      if (!(e - s >= b.min_duration && e - s <= b.max_duration)) return who + ": duration out of bounds";
    }
    if (b.release && !(s >= *b.release)) return who + " starts before its release";
    if (b.deadline && !(e <= *b.deadline)) return who + " ends after its deadline";
  }
  const auto e = ranked(r);
  for (int i = 0; i < q.size(); ++i) {
    for (int j = 0; j < q.size(); ++j) {
      if (i == j) continue;
      const int b = basic_between(q.pair(i, j), e[static_cast<std::size_t>(i)], e[static_cast<std::size_t>(j)]);
      if (b < 0 || !q.at(i, j).has(b)) {
        return "pair " + std::to_string(i) + "," + std::to_string(j) + ": realised " +
               (b < 0 ? std::string("nothing") : std::string(basic_name(q.pair(i, j), b))) + ", allowed " +
               format_relation(q.at(i, j), q.pair(i, j));
      }
    }
  }
  return {};
}

MetricNetwork two_intervals(Relation r01, TimeBounds b0 = fixed(5), TimeBounds b1 = fixed(3)) {
  MetricNetwork net{make_interval_network(2), {b0, b1}};
  assign(net.qualitative, 0, 1, r01);
  return net;
}

TEST(Metric, BeforeWithDurations) {
  const MetricNetwork net = two_intervals(basic_rel(kIntervalInterval, "<"));
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(r.end[0] - r.start[0], 5.0);
  EXPECT_EQ(r.end[1] - r.start[1], 3.0);
  EXPECT_LT(r.end[0], r.start[1]);
  // The earliest schedule: interval 0 at the origin.
  EXPECT_EQ(r.start[0], 0.0);
  EXPECT_EQ(r.end[0], 5.0);
  EXPECT_EQ(realised(net, r, 0, 1), allen::kBefore);
}

TEST(Metric, MeetsWithDurations) {
  const MetricNetwork net = two_intervals(basic_rel(kIntervalInterval, "m"));
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(r.end[0], r.start[1]);
  EXPECT_EQ(r.start, (std::vector<double>{0, 5}));
  EXPECT_EQ(r.end, (std::vector<double>{5, 8}));
}

TEST(Metric, ConverseDirectionAndRelease) {
  // Interval 1 before interval 0, interval 1 released at 4.
  const MetricNetwork net = two_intervals(basic_rel(kIntervalInterval, ">"), fixed(5), fixed(3, 4.0));
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(r.start[1], 4.0);
  EXPECT_EQ(r.end[1], 7.0);
  EXPECT_GT(r.start[0], 7.0);
}

// Interval 0: duration 5 from time 0; interval 1: duration 3, done by 7.
// "<" needs start1 > 5, so end1 > 8: impossible; "m" gives end1 = 8: too;
// "o" works with start1 in (2, 4].
TimeBounds window0() { return fixed(5, 0.0, 5.0); }
TimeBounds window1() { return fixed(3, std::nullopt, 7.0); }

TEST(Metric, WindowRulesOutBeforeSoOverlapsIsPicked) {
  const MetricNetwork net = two_intervals(rel_of(kIntervalInterval, {"<", "o"}), window0(), window1());
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(realised(net, r, 0, 1), allen::kOverlaps);
  EXPECT_GT(r.start[1], 2.0);
  EXPECT_LE(r.end[1], 7.0);
}

TEST(Metric, WindowsRuleOutEveryOption) {
  const MetricNetwork net = two_intervals(rel_of(kIntervalInterval, {"<", "m"}), window0(), window1());
  const MetricResult r = solve_metric(net);
  EXPECT_EQ(r.status, SolveStatus::Inconsistent);
  EXPECT_FALSE(r.explanation.empty());
  EXPECT_TRUE(r.start.empty());
}

TEST(Metric, DurationsAndWindowsAloneImpossible) {
  // Duration 5 between release 3 and deadline 6: a negative cycle, named.
  MetricNetwork net{make_interval_network(2), {fixed(5, 3.0, 6.0), fixed(1)}};
  const MetricResult r = solve_metric(net);
  EXPECT_EQ(r.status, SolveStatus::Inconsistent);
  EXPECT_NE(r.explanation.find("durations and windows cannot be met"), std::string::npos) << r.explanation;
  ASSERT_FALSE(r.cycle.empty());
  std::string all;
  for (const auto& c : r.cycle) all += c + "; ";
  EXPECT_NE(all.find("0.start"), std::string::npos) << all;
  EXPECT_NE(all.find("0.end"), std::string::npos) << all;
}

TEST(Metric, QualitativeInconsistencyIsExplained) {
  MetricNetwork net{make_interval_network(3), {fixed(1), fixed(1), fixed(1)}};
  assign(net.qualitative, 0, 1, basic_rel(kIntervalInterval, "<"));
  assign(net.qualitative, 1, 2, basic_rel(kIntervalInterval, "<"));
  assign(net.qualitative, 2, 0, basic_rel(kIntervalInterval, "<"));
  const MetricResult r = solve_metric(net);
  EXPECT_EQ(r.status, SolveStatus::Inconsistent);
  EXPECT_NE(r.explanation.find("qualitative"), std::string::npos) << r.explanation;
}

TEST(Metric, PointDuringInterval) {
  MetricNetwork net{make_network({kI, kP}), {fixed(4, 2.0), point()}};
  assign(net.qualitative, 1, 0, basic_rel(kPointInterval, "d"));
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(r.start[1], r.end[1]);
  EXPECT_GT(r.start[1], r.start[0]);
  EXPECT_LT(r.start[1], r.end[0]);
  EXPECT_EQ(r.start[0], 2.0);
  EXPECT_EQ(realised(net, r, 1, 0), basic_rel(kPointInterval, "d").first());
}

TEST(Metric, PointWindowForcesFinishes) {
  // A point at time >= 6 that must start, be during or finish an interval of
  // duration 2 ending by 6: only "f" (point == end == 6) remains.
  MetricNetwork net{make_network({kI, kP}), {fixed(2, std::nullopt, 6.0), point(6.0)}};
  assign(net.qualitative, 1, 0, rel_of(kPointInterval, {"s", "d", "f"}));
  const MetricResult r = solve_metric(net);
  ASSERT_EQ(r.status, SolveStatus::Consistent) << r.explanation;
  EXPECT_EQ(schedule_violation(net, r), "");
  EXPECT_EQ(r.start[1], 6.0);
  EXPECT_EQ(r.end[0], 6.0);
  EXPECT_EQ(realised(net, r, 1, 0), basic_rel(kPointInterval, "f").first());
}

TEST(Metric, CompileStnLayout) {
  const MetricNetwork net = two_intervals(basic_rel(kIntervalInterval, "m"), fixed(5, 1.0), fixed(3, std::nullopt, 9.0));
  const Stn stn = compile_stn(net.qualitative, net.bounds);
  EXPECT_EQ(stn.nodes, 5);
  const StnResult r = solve_stn(stn);
  ASSERT_TRUE(r.consistent);
  // origin, 0.start, 0.end, 1.start, 1.end
  EXPECT_EQ(r.times, (std::vector<double>{0, 1, 6, 6, 9}));
}

// ------------------------------------------------ against brute force

constexpr int kHorizon = 12;

struct Instance {
  MetricNetwork net;
  std::vector<int> duration;  // 0 for points
};

Instance random_instance(bool with_points) {
  const int n = *rc::gen::inRange(2, 5);
  std::vector<Sort> sorts;
  for (int v = 0; v < n; ++v) sorts.push_back(with_points && *rc::gen::inRange(0, 3) == 0 ? kP : kI);
  Instance inst{{make_network(sorts), {}}, {}};
  for (int v = 0; v < n; ++v) {
    const bool is_point = sorts[static_cast<std::size_t>(v)] == kP;
    const int d = is_point ? 0 : *rc::gen::inRange(1, 5);
    TimeBounds b{static_cast<double>(d), static_cast<double>(d), std::nullopt, std::nullopt};
    const int window = *rc::gen::inRange(0, 4);  // 0: none, 1: release, 2: deadline, 3: both
    if (window == 1 || window == 3) b.release = *rc::gen::inRange(0, kHorizon + 1);
    if (window == 2 || window == 3) b.deadline = *rc::gen::inRange(static_cast<int>(b.release.value_or(0)), kHorizon + 1);
    inst.net.bounds.push_back(b);
    inst.duration.push_back(d);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const SortPair pair = inst.net.qualitative.pair(i, j);
      switch (*rc::gen::inRange(0, 4)) {
        case 0: break;  // unconstrained
        case 1:         // one basic relation
          assign(inst.net.qualitative, i, j, Relation::basic(*rc::gen::inRange(0, basic_count(pair))));
          break;
        default: {  // a non-empty disjunction
          const auto bits = *rc::gen::inRange(1U, 1U << basic_count(pair));
          assign(inst.net.qualitative, i, j, Relation{static_cast<std::uint16_t>(bits)});
        }
      }
    }
  }
  return inst;
}

// Integer start times in [0, kHorizon] meeting everything, if any.
bool brute_force(const Instance& inst) {
  const Network& q = inst.net.qualitative;
  const auto n = static_cast<std::size_t>(q.size());
  std::vector<Endpoints> e(n);
  // Depth-first over variables, checking pairs as soon as both are placed.
  const auto place = [&](auto&& self, std::size_t v) -> bool {
    if (v == n) return true;
    const TimeBounds& b = inst.net.bounds[v];
    for (int s = 0; s <= kHorizon; ++s) {
      const int end = s + inst.duration[v];
      if (b.release && s < *b.release) continue;
      if (b.deadline && end > *b.deadline) continue;
      e[v] = {s, end};
      bool ok = true;
      for (std::size_t u = 0; u < v && ok; ++u) {
        const int rel = basic_between(q.pair(static_cast<int>(u), static_cast<int>(v)), e[u], e[v]);
        ok = rel >= 0 && q.at(static_cast<int>(u), static_cast<int>(v)).has(rel);
      }
      if (ok && self(self, v + 1)) return true;
    }
    return false;
  };
  return place(place, 0);
}

void check_against_brute_force(bool with_points) {
  const Instance inst = random_instance(with_points);
  const MetricResult r = solve_metric(inst.net);
  RC_ASSERT(r.status != SolveStatus::Unknown);
  const bool integer_schedule = brute_force(inst);
  RC_TAG(integer_schedule ? "brute force: schedule" : "brute force: none");
  RC_TAG(r.status == SolveStatus::Consistent ? "metric: consistent" : "metric: inconsistent");
  if (integer_schedule) RC_ASSERT(r.status == SolveStatus::Consistent);
  if (r.status == SolveStatus::Consistent) {
    const std::string why = schedule_violation(inst.net, r);
    RC_LOG() << why;
    RC_ASSERT(why.empty());
    // Durations are fixed: exactly, in doubles.
    for (std::size_t v = 0; v < r.start.size(); ++v) {
      RC_ASSERT(r.end[v] - r.start[v] == static_cast<double>(inst.duration[v]));
    }
  } else {
    RC_ASSERT(!r.explanation.empty());
  }
}

RC_GTEST_PROP(MetricProperty, IntervalsAgreeWithBruteForce, ()) { check_against_brute_force(false); }

RC_GTEST_PROP(MetricProperty, IntervalsAndPointsAgreeWithBruteForce, ()) { check_against_brute_force(true); }

}  // namespace
}  // namespace coba::temporal
