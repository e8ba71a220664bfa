// solver/ repair: the nearest schedule for fixed winners, checked against
// hand-computed optima, against an independent enumeration (every scenario's
// nearest point by Dykstra's alternating projections), and against the
// relations recomputed from the numbers here (and by coba::verify).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/proofs/qcn_checker.hpp"
#include "coba/solver/repair.hpp"
#include "coba/temporal/relation.hpp"
#ifdef COBA_HAVE_VERIFY
#include "coba/verify/check.hpp"
#endif

namespace coba::solver {
namespace {

using model::Allocation;
using model::Award;
using model::Instance;
using model::NodeKind;
using model::TaskNode;
using model::WinnerKind;

// ---------------------------------------------------------------------------
// Building instances by hand.

temporal::Relation allen_rel(std::initializer_list<const char*> names) {
  temporal::Relation r;
  for (const char* n : names) r |= temporal::Relation::basic(*temporal::parse_basic(temporal::kIntervalInterval, n));
  return r;
}
temporal::Relation point_rel(std::initializer_list<const char*> names) {
  temporal::Relation r;
  for (const char* n : names) r |= temporal::Relation::basic(*temporal::parse_basic(temporal::kIntervalPoint, n));
  return r;
}

/// One robot type; robot "a0" is the auctioneer at (0, 0) with speed 1.
struct Builder {
  Instance inst;
  Builder() {
    inst.name = "test";
    inst.types.push_back({"T", 1.0, 1.0});
    inst.subnetworks = {"N1"};
    inst.robots.push_back({"a0", "T", {0, 0}, 1.0, "N1"});
    inst.auction.auctioneer = "a0";
  }
  TaskNode& node(const std::string& id) {
    for (TaskNode& n : inst.tree.nodes) {
      if (n.id == id) return n;
    }
    throw std::logic_error("no node " + id);
  }
  Builder& leaf(const std::string& id, double duration, model::Point2 at = {}) {
    TaskNode n;
    n.id = id;
    n.kind = NodeKind::Leaf;
    n.duration = duration;
    n.location = at;
    n.capable_types = {"T"};
    inst.tree.nodes.push_back(n);
    return *this;
  }
  Builder& inner(const std::string& id, NodeKind kind, std::vector<std::string> children) {
    TaskNode n;
    n.id = id;
    n.kind = kind;
    n.children = std::move(children);
    inst.tree.nodes.push_back(n);
    if (inst.tree.root.empty()) inst.tree.root = id;
    return *this;
  }
  Builder& constraint(const std::string& parent, const std::string& a, const std::string& b, temporal::Relation r) {
    node(parent).interval_constraints.push_back({a, b, r});
    return *this;
  }
  Builder& robot(const std::string& id) {
    inst.robots.push_back({id, "T", {0, 0}, 1.0, "N1"});
    return *this;
  }
  /// A robot of its own bidding on `node`.
  Builder& bid(const std::string& robot_id, const std::string& node_id, double duration, double earliest = 0.0) {
    robot(robot_id);
    inst.bids.push_back({robot_id, node_id, 1.0, duration, earliest, ""});
    return *this;
  }
  Builder& reserve(const std::string& node_id, double duration, double earliest = 0.0) {
    inst.auction.reserves.push_back({node_id, 1.0, duration, earliest});
    return *this;
  }
  Instance build() {
    inst.acquaintance = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(inst.robots.size()),
                                                  static_cast<Eigen::Index>(inst.robots.size()));
    return inst;
  }
};

Award direct(const std::string& node, const std::string& robot, double start) {
  Award a;
  a.node = node;
  a.robot = robot;
  a.start = start;
  return a;
}
Award reserved(const std::string& node, double start) {
  Award a;
  a.node = node;
  a.winner = WinnerKind::Reserve;
  a.start = start;
  return a;
}
Allocation allocation(std::vector<Award> awards) {
  Allocation a;
  a.awards = std::move(awards);
  return a;
}

double start_of(const RepairResult& r, const std::string& node) {
  for (const Award& a : r.allocation.awards) {
    if (a.node == node) return a.start;
  }
  ADD_FAILURE() << "no award on " << node;
  return 0.0;
}

// ---------------------------------------------------------------------------
// An independent check: node intervals and relations from the numbers.

struct Interval {
  double lo = 0.0, hi = 0.0;
};

/// '<', '=' or '>' with tolerance.
char cmp(double a, double b, double eps) { return a < b - eps ? '<' : (a > b + eps ? '>' : '='); }

/// The Allen relation of x to y, from the four endpoint comparisons.
std::string allen_between(Interval x, Interval y, double eps) {
  const std::string key{cmp(x.lo, y.lo, eps), cmp(x.lo, y.hi, eps), cmp(x.hi, y.lo, eps), cmp(x.hi, y.hi, eps)};
  static const std::map<std::string, std::string> names{
      {"=<>=", "="}, {"<<<<", "<"}, {">>>>", ">"}, {"><><", "d"}, {"<<>>", "di"}, {"<<><", "o"}, {"><>>", "oi"},
      {"<<=<", "m"}, {">=>>", "mi"}, {"=<><", "s"}, {"=<>>", "si"}, {"><>=", "f"}, {"<<>=", "fi"}};
  const auto it = names.find(key);
  return it == names.end() ? "?" : it->second;
}

/// The interval-point relation of x to the point p (names `> si di fi <`).
std::string point_between(Interval x, double p, double eps) {
  const char lo = cmp(x.lo, p, eps), hi = cmp(x.hi, p, eps);
  if (lo == '>') return ">";
  if (lo == '=') return "si";
  if (hi == '<') return "<";
  if (hi == '=') return "fi";
  return "di";
}

/// Every rule repair promises (durations aside, which follow from the
/// winners), recomputed; returns what is violated.
std::vector<std::string> independent_violations(const Instance& inst, const Allocation& alloc, double eps = 1e-6) {
  std::vector<std::string> out;
  std::map<std::string, const TaskNode*> nodes;
  for (const TaskNode& n : inst.tree.nodes) nodes[n.id] = &n;
  std::map<std::string, Interval> iv;
  std::map<std::string, std::pair<double, double>> winner;  // duration, earliest
  for (const Award& a : alloc.awards) {
    double d = 0.0, es = 0.0;
    if (a.winner == WinnerKind::Reserve) {
      for (const model::Reserve& r : inst.auction.reserves) {
        if (r.node == a.node) d = r.duration, es = r.earliest_start;
      }
    } else {
      for (const model::Bid& b : inst.bids) {
        if (b.node == a.node && b.robot == a.robot && b.executor == a.executor) d = b.duration, es = b.earliest_start;
      }
    }
    iv[a.node] = {a.start, a.start + d};
    if (a.start < es - eps) out.push_back(a.node + " starts before its earliest start");
  }
  // Intervals above the cut, bottom up.
  std::function<bool(const std::string&)> compute = [&](const std::string& id) -> bool {
    if (iv.contains(id)) return true;
    const TaskNode& n = *nodes.at(id);
    if (n.kind == NodeKind::Leaf) return false;
    std::optional<Interval> hull;
    for (const std::string& c : n.children) {
      if (!compute(c)) continue;
      hull = hull ? Interval{std::min(hull->lo, iv[c].lo), std::max(hull->hi, iv[c].hi)} : iv[c];
    }
    if (!hull) return false;
    iv[id] = *hull;
    return true;
  };
  compute(inst.tree.root);
  for (const auto& [id, interval] : iv) {
    const TaskNode& n = *nodes.at(id);
    if (n.window.release && interval.lo < *n.window.release - eps) out.push_back(id + " starts before its release");
    if (n.window.deadline && interval.hi > *n.window.deadline + eps) out.push_back(id + " ends after its deadline");
    const bool awarded = std::any_of(alloc.awards.begin(), alloc.awards.end(), [&](const Award& a) { return a.node == id; });
    if (awarded || n.kind != NodeKind::And) continue;
    for (const model::IntervalConstraint& c : n.interval_constraints) {
      const std::string actual = allen_between(iv[c.first], iv[c.second], eps);
      const auto basic = temporal::parse_basic(temporal::kIntervalInterval, actual);
      if (!basic || !c.relation.has(*basic)) out.push_back(c.first + " " + actual + " " + c.second);
    }
    for (const model::Milestone& m : n.milestones) {
      const double t = m.at ? *m.at : (alloc.milestones.contains(m.id) ? alloc.milestones.at(m.id) : NAN);
      if (std::isnan(t)) {
        out.push_back("milestone " + m.id + " has no time");
        continue;
      }
      if (t < interval.lo - eps || t > interval.hi + eps) out.push_back("milestone " + m.id + " outside " + id);
    }
    for (const model::PointConstraint& c : n.point_constraints) {
      double p = c.time.value_or(0.0);
      if (c.milestone) {
        for (const model::Milestone& m : n.milestones) {
          if (m.id == *c.milestone) p = m.at ? *m.at : alloc.milestones.count(m.id) ? alloc.milestones.at(m.id) : NAN;
        }
      }
      const std::string actual = point_between(iv[c.node], p, eps);
      const auto basic = temporal::parse_basic(temporal::kIntervalPoint, actual);
      if (std::isnan(p) || !basic || !c.relation.has(*basic)) out.push_back(c.node + " " + actual + " point");
    }
  }
  // The auctioneer's reserve awards: one after another, with travel.
  const model::Robot* auctioneer = nullptr;
  for (const model::Robot& r : inst.robots) {
    if (r.id == inst.auction.auctioneer) auctioneer = &r;
  }
  for (std::size_t i = 0; i < alloc.awards.size(); ++i) {
    for (std::size_t j = i + 1; j < alloc.awards.size(); ++j) {
      const Award &a = alloc.awards[i], &b = alloc.awards[j];
      if (a.winner != WinnerKind::Reserve || b.winner != WinnerKind::Reserve) continue;
      const double travel = std::hypot(nodes.at(a.node)->location.x - nodes.at(b.node)->location.x,
                                       nodes.at(a.node)->location.y - nodes.at(b.node)->location.y) /
                            auctioneer->speed;
      const Interval x = iv[a.node], y = iv[b.node];
      if (y.lo - x.hi < travel - eps && x.lo - y.hi < travel - eps) out.push_back(a.node + " and " + b.node + " overlap");
    }
  }
  return out;
}

/// The repaired allocation passes the checks above and, when it is built,
/// coba verify.
void expect_valid(const Instance& inst, const RepairResult& r) {
  ASSERT_TRUE(r.has_schedule) << to_string(r.status) << ": " << r.explanation;
  for (const std::string& v : independent_violations(inst, r.allocation)) ADD_FAILURE() << v;
  double sum = 0.0;
  for (const NodeShift& s : r.shifts) {
    EXPECT_DOUBLE_EQ(s.shift, s.new_start - s.old_start);
    sum += s.shift * s.shift;
  }
  EXPECT_NEAR(sum, r.squared_distance, 1e-9 * (1.0 + sum));
#ifdef COBA_HAVE_VERIFY
  const verify::Report report = verify::check_allocation(inst, r.allocation);
  for (const verify::Violation& v : report.violations) ADD_FAILURE() << "verify: " << v.describe();
#endif
}

// ---------------------------------------------------------------------------
// Hand-computed cases.

// Root AND R over leaves A (10) and B (5), bid on by rA and rB.
Builder two_leaves(temporal::Relation a_to_b) {
  Builder b;
  b.inner("R", NodeKind::And, {"A", "B"}).leaf("A", 10).leaf("B", 5).constraint("R", "A", "B", a_to_b);
  b.bid("rA", "A", 10).bid("rB", "B", 5);
  return b;
}

TEST(Repair, FeasibleScheduleIsKeptWithZeroShift) {
  const Instance inst = two_leaves(allen_rel({"<"})).build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 0), direct("B", "rB", 15)}));
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_EQ(r.squared_distance, 0.0);
  for (const NodeShift& s : r.shifts) EXPECT_EQ(s.shift, 0.0);
  EXPECT_EQ(r.stats.qps, 0U);  // checked, not solved
  expect_valid(inst, r);
}

// A misreported total or award cost is not the input's to keep: repair
// writes what the winners cost (each bid and reserve here costs 1).
TEST(Repair, DerivedCostsAreRecomputed) {
  const Instance inst = two_leaves(allen_rel({"<", "m"})).build();
  for (const bool overlap : {false, true}) {
    Allocation given = allocation({direct("A", "rA", 20), direct("B", "rB", overlap ? 26 : 40)});
    given.awards[0].cost = 7.0;
    given.total_cost = 200.0;
    const RepairResult r = repair_schedule(inst, given);
    ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
    ASSERT_TRUE(r.allocation.awards[0].cost.has_value());
    EXPECT_EQ(*r.allocation.awards[0].cost, 1.0);
    EXPECT_FALSE(r.allocation.awards[1].cost.has_value());  // not reported, not added
    ASSERT_TRUE(r.allocation.total_cost.has_value());
    EXPECT_EQ(*r.allocation.total_cost, 2.0);
    expect_valid(inst, r);
  }
}

TEST(Repair, OverlapIsSplitEvenly) {
  // A [20, 30], B [26, 31] overlap by 4; A {< m} B: each moves 2.
  const Instance inst = two_leaves(allen_rel({"<", "m"})).build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 26)}));
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "A"), 18.0, 1e-9);
  EXPECT_NEAR(start_of(r, "B"), 28.0, 1e-9);
  EXPECT_NEAR(r.squared_distance, 8.0, 1e-9);
  ASSERT_EQ(r.shifts.size(), 2U);
  EXPECT_EQ(r.shifts[0].node, "A");
  EXPECT_NEAR(r.shifts[0].shift, -2.0, 1e-9);
  EXPECT_NEAR(r.shifts[1].shift, 2.0, 1e-9);
  expect_valid(inst, r);
}

TEST(Repair, StrictBeforeKeepsTheGap) {
  // A {<} B: B must start after A ends by the gap: each moves 2 + gap/2.
  const Instance inst = two_leaves(allen_rel({"<"})).build();
  RepairOptions options;
  options.margin = 0.01;
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 26)}), options);
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_DOUBLE_EQ(r.gap, 0.01);
  EXPECT_NEAR(start_of(r, "A"), 18.0 - 0.005, 1e-9);
  EXPECT_NEAR(start_of(r, "B"), 28.0 + 0.005, 1e-9);
  expect_valid(inst, r);
}

TEST(Repair, DisjunctionPicksTheNearerSide) {
  const Instance inst = two_leaves(allen_rel({"<", "m", ">", "mi"})).build();
  // B starts 6 after A: putting B after A costs 4 of movement, before it 11.
  const RepairResult after = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 26)}));
  ASSERT_EQ(after.status, RepairStatus::Repaired) << after.explanation;
  EXPECT_NEAR(start_of(after, "A"), 18.0, 1e-9);
  EXPECT_NEAR(start_of(after, "B"), 28.0, 1e-9);
  expect_valid(inst, after);
  // B starts 1 after A: B before A needs 6 in all (3 each), after A 9.
  const RepairResult before = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 21)}));
  ASSERT_EQ(before.status, RepairStatus::Repaired) << before.explanation;
  EXPECT_NEAR(start_of(before, "A"), 23.0, 1e-9);
  EXPECT_NEAR(start_of(before, "B"), 18.0, 1e-9);
  EXPECT_NEAR(before.squared_distance, 18.0, 1e-9);
  EXPECT_GT(before.stats.pair_branches, 0U);
  expect_valid(inst, before);
}

TEST(Repair, WindowsAndEarliestStartsBind) {
  Builder b = two_leaves(allen_rel({"<", "m", ">", "mi", "o", "oi", "d", "di", "s", "si", "f", "fi", "="}));
  b.node("A").window.deadline = 14.0;  // A may start at 4 at the latest
  b.inst.bids[0].earliest_start = 3.0;
  b.node("B").window.release = 7.0;
  const Instance inst = b.build();
  const RepairResult late = repair_schedule(inst, allocation({direct("A", "rA", 5), direct("B", "rB", 0)}));
  ASSERT_EQ(late.status, RepairStatus::Repaired) << late.explanation;
  EXPECT_NEAR(start_of(late, "A"), 4.0, 1e-9);
  EXPECT_NEAR(start_of(late, "B"), 7.0, 1e-9);
  expect_valid(inst, late);
  const RepairResult early = repair_schedule(inst, allocation({direct("A", "rA", 1), direct("B", "rB", 9)}));
  ASSERT_EQ(early.status, RepairStatus::Repaired) << early.explanation;
  EXPECT_NEAR(start_of(early, "A"), 3.0, 1e-9);
  EXPECT_NEAR(start_of(early, "B"), 9.0, 1e-9);
}

// R = AND(P, Q), P = AND(a1, a2), Q = AND(b1, b2), with a constraint on P, Q.
Builder hulls(temporal::Relation p_to_q) {
  Builder b;
  b.inner("R", NodeKind::And, {"P", "Q"}).inner("P", NodeKind::And, {"a1", "a2"}).inner("Q", NodeKind::And, {"b1", "b2"});
  b.leaf("a1", 10).leaf("a2", 7).leaf("b1", 4).leaf("b2", 5).constraint("R", "P", "Q", p_to_q);
  b.bid("r1", "a1", 10).bid("r2", "a2", 7).bid("r3", "b1", 4).bid("r4", "b2", 5);
  return b;
}

TEST(Repair, HullOfAndNodesDecidesTheRelation) {
  // P = [0, 12] (a2 ends last), Q = [11, 25] (b1 starts first): P {< m} Q
  // needs a2's end and b1's start to give 1 between them: 0.5 each.
  const Instance inst = hulls(allen_rel({"<", "m"})).build();
  const Allocation given =
      allocation({direct("a1", "r1", 0), direct("a2", "r2", 5), direct("b1", "r3", 11), direct("b2", "r4", 20)});
  const RepairResult r = repair_schedule(inst, given);
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "a1"), 0.0, 1e-9);
  EXPECT_NEAR(start_of(r, "a2"), 4.5, 1e-9);
  EXPECT_NEAR(start_of(r, "b1"), 11.5, 1e-9);
  EXPECT_NEAR(start_of(r, "b2"), 20.0, 1e-9);
  EXPECT_NEAR(r.squared_distance, 0.5, 1e-9);
  expect_valid(inst, r);
}

TEST(Repair, MeetsBetweenHullsChoosesWhichChildEnds) {
  // P {m} Q: max(a ends) = min(b starts). a2 ends at 12, b1 starts at 14:
  // the nearest is a2 ending and b1 starting at 13 (a1 and b2 stay).
  const Instance inst = hulls(allen_rel({"m"})).build();
  const Allocation given =
      allocation({direct("a1", "r1", 0), direct("a2", "r2", 5), direct("b1", "r3", 14), direct("b2", "r4", 20)});
  const RepairResult r = repair_schedule(inst, given);
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "a2"), 6.0, 1e-9);
  EXPECT_NEAR(start_of(r, "b1"), 13.0, 1e-9);
  EXPECT_NEAR(start_of(r, "a1"), 0.0, 1e-9);
  EXPECT_NEAR(start_of(r, "b2"), 20.0, 1e-9);
  EXPECT_NEAR(r.squared_distance, 2.0, 1e-9);
  EXPECT_GT(r.stats.hull_branches, 0U);
  expect_valid(inst, r);
}

TEST(Repair, ReserveLeavesKeepTheirOrderWithTravel) {
  // The auctioneer (speed 2) does L1 at (0, 0) and L2 at (10, 0): 5 of travel.
  Builder b;
  b.inner("R", NodeKind::And, {"L1", "L2"}).leaf("L1", 10, {0, 0}).leaf("L2", 5, {10, 0});
  b.inst.robots[0].speed = 2.0;
  b.reserve("L1", 10).reserve("L2", 5);
  const Instance inst = b.build();
  // L1 [20, 30], L2 [32, 37]: 2 apart, 3 short: 1.5 each.
  const RepairResult r = repair_schedule(inst, allocation({reserved("L1", 20), reserved("L2", 32)}));
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "L1"), 18.5, 1e-9);
  EXPECT_NEAR(start_of(r, "L2"), 33.5, 1e-9);
  expect_valid(inst, r);
  // L2 [20, 25] with L1 [24, 34]: L2 first needs 6 in all (3 each); L1
  // first needs 19.
  const RepairResult flipped = repair_schedule(inst, allocation({reserved("L1", 24), reserved("L2", 20)}));
  ASSERT_EQ(flipped.status, RepairStatus::Repaired) << flipped.explanation;
  EXPECT_NEAR(start_of(flipped, "L1"), 27.0, 1e-9);
  EXPECT_NEAR(start_of(flipped, "L2"), 17.0, 1e-9);
  expect_valid(inst, flipped);
}

TEST(Repair, MilestonesAreFilledIn) {
  // A before the free milestone h, B after it: B.start - A.end >= 2 gaps.
  Builder b = two_leaves(allen_rel({"<", "m", ">", "mi", "o", "oi", "d", "di", "s", "si", "f", "fi", "="}));
  b.node("R").milestones.push_back({"h", std::nullopt});
  b.node("R").milestones.push_back({"fixed", 25.0});  // within R: holds as it is
  b.node("R").point_constraints.push_back({"A", std::string("h"), std::nullopt, point_rel({"<"})});
  b.node("R").point_constraints.push_back({"B", std::string("h"), std::nullopt, point_rel({">"})});
  b.node("R").point_constraints.push_back({"B", std::nullopt, 45.0, point_rel({"<", "fi"})});  // B ends by 45
  const Instance inst = b.build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 28)}));
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  const double g = r.gap;
  EXPECT_NEAR(start_of(r, "A"), 19.0 - g, 1e-9);
  EXPECT_NEAR(start_of(r, "B"), 29.0 + g, 1e-9);
  ASSERT_TRUE(r.allocation.milestones.contains("h"));
  EXPECT_GE(r.allocation.milestones.at("h"), start_of(r, "A") + 10 + g - 1e-9);
  EXPECT_LE(r.allocation.milestones.at("h"), start_of(r, "B") - g + 1e-9);
  EXPECT_EQ(r.allocation.milestones.count("fixed"), 0U);  // fixed by the instance, not given
  expect_valid(inst, r);
}

TEST(Repair, FixedMilestoneOutsideTheReachOfTheTreeIsInfeasible) {
  // R must contain the fixed milestone at 50, yet B must end before 45 and A
  // before B.
  Builder b = two_leaves(allen_rel({"<"}));
  b.node("R").milestones.push_back({"fixed", 50.0});
  b.node("R").point_constraints.push_back({"B", std::nullopt, 45.0, point_rel({"<"})});
  const Instance inst = b.build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 0), direct("B", "rB", 20)}));
  ASSERT_EQ(r.status, RepairStatus::Infeasible) << r.explanation;
  EXPECT_FALSE(r.has_schedule);
  // Only the hull shows it: R ends when A or B ends, both before 45.
  EXPECT_GT(r.stats.hull_branches, 0U);
  EXPECT_NE(r.explanation.find("50"), std::string::npos) << r.explanation;
  EXPECT_NE(r.explanation.find("R ends with"), std::string::npos) << r.explanation;
}

TEST(Repair, DeadlineBeforeEarliestEndIsExplainedWithNumbers) {
  Builder b = two_leaves(allen_rel({"<", ">"}));
  b.node("B").window.deadline = 150.0;
  b.inst.bids[1].earliest_start = 148.0;
  const Instance inst = b.build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 0), direct("B", "rB", 148)}));
  ASSERT_EQ(r.status, RepairStatus::Infeasible);
  EXPECT_TRUE(r.proof.empty());
  for (const char* needle : {"B must end by 150", "B cannot start before 148", "B lasts 5", "0 <= -3"}) {
    EXPECT_NE(r.explanation.find(needle), std::string::npos) << needle << " not in:\n" << r.explanation;
  }
}

TEST(Repair, ChoicesThatAllFailAreExplained) {
  // A {< >} B with both windows [0, 12]: neither order fits (10 + 5 > 12).
  Builder b = two_leaves(allen_rel({"<", ">"}));
  b.node("A").window = {0.0, 12.0};
  b.node("B").window = {0.0, 12.0};
  const Instance inst = b.build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 0), direct("B", "rB", 0)}));
  ASSERT_EQ(r.status, RepairStatus::Infeasible);
  EXPECT_TRUE(r.proof.empty());
  EXPECT_NE(r.explanation.find("scenarios tried"), std::string::npos) << r.explanation;
  EXPECT_NE(r.explanation.find("must end by 12"), std::string::npos) << r.explanation;
  EXPECT_GE(r.stats.stn_prunes, 2U);
}

TEST(Repair, QualitativeInconsistencyComesWithACheckableProof) {
  Builder b;
  b.inner("R", NodeKind::And, {"A", "B", "C"}).leaf("A", 1).leaf("B", 1).leaf("C", 1);
  b.constraint("R", "A", "B", allen_rel({"<"})).constraint("R", "B", "C", allen_rel({"<", "m"}));
  b.constraint("R", "C", "A", allen_rel({"<", "o"}));
  b.bid("ra", "A", 1).bid("rb", "B", 1).bid("rc", "C", 1);
  const Instance inst = b.build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "ra", 0), direct("B", "rb", 2), direct("C", "rc", 4)}));
  ASSERT_EQ(r.status, RepairStatus::Infeasible);
  ASSERT_FALSE(r.proof.empty());
  EXPECT_NE(r.proof.find("% var 1 = node A"), std::string::npos) << r.proof;
  std::istringstream in(r.proof);
  const proofs::CheckReport report = proofs::check_proof_stream(in, "repair-proof");
  ASSERT_TRUE(report.readable) << report.error;
  ASSERT_EQ(report.proofs.size(), 1U);
  EXPECT_EQ(report.proofs[0].claim, "unsat");
  EXPECT_TRUE(report.all_valid()) << report.proofs[0].error << "\n" << r.proof;
}

TEST(Repair, AnOrNodeSpansItsChosenChild) {
  // R = AND(O, C); O = OR(A, B), B chosen; O {<} C holds through B only.
  Builder b;
  b.inner("R", NodeKind::And, {"O", "C"}).inner("O", NodeKind::Or, {"A", "B"});
  b.leaf("A", 3).leaf("B", 6).leaf("C", 4).constraint("R", "O", "C", allen_rel({"<", "m"}));
  b.bid("ra", "A", 3).bid("rb", "B", 6).bid("rc", "C", 4);
  const Instance inst = b.build();
  // B [10, 16], C [12, 16]: 4 short, 2 each.
  const RepairResult r = repair_schedule(inst, allocation({direct("B", "rb", 10), direct("C", "rc", 12)}));
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "B"), 8.0, 1e-9);
  EXPECT_NEAR(start_of(r, "C"), 14.0, 1e-9);
  expect_valid(inst, r);
}

TEST(Repair, AnInnerAwardIsOneInterval) {
  // rP bids on P = AND(a1, a2) as a whole (its own decomposition).
  Builder b = hulls(allen_rel({"<", "m"}));
  b.bid("rP", "P", 20);
  const Instance inst = b.build();
  // P [0, 20] and Q = [15, ...]: 5 short: P -2.5... P cannot start before 0.
  const Allocation given = allocation({direct("P", "rP", 3), direct("b1", "r3", 18), direct("b2", "r4", 30)});
  const RepairResult r = repair_schedule(inst, given);
  ASSERT_EQ(r.status, RepairStatus::Repaired) << r.explanation;
  EXPECT_NEAR(start_of(r, "P"), 0.5, 1e-9);  // P [3, 23] vs b1 at 18: 5 short, 2.5 each
  EXPECT_NEAR(start_of(r, "b1"), 20.5, 1e-9);
  EXPECT_NEAR(start_of(r, "b2"), 30.0, 1e-9);
  expect_valid(inst, r);
}

TEST(Repair, WrongWinnersAreNotRepaired) {
  const Instance inst = two_leaves(allen_rel({"<"})).build();
  // rB has no bid on A; A's own bidder is left out; B gets two awards.
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rB", 0), direct("B", "rB", 20)}));
  EXPECT_EQ(r.status, RepairStatus::InvalidAllocation);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_NE(r.problems[0].find("no direct bid"), std::string::npos) << r.problems[0];
  const RepairResult missing = repair_schedule(inst, allocation({direct("A", "rA", 0)}));
  EXPECT_EQ(missing.status, RepairStatus::InvalidAllocation);
  ASSERT_FALSE(missing.problems.empty());
  EXPECT_NE(missing.problems[0].find("no award"), std::string::npos) << missing.problems[0];
  const RepairResult twice =
      repair_schedule(inst, allocation({direct("R", "rA", 0), direct("A", "rA", 0), direct("B", "rB", 20)}));
  EXPECT_EQ(twice.status, RepairStatus::InvalidAllocation);  // no bid on R, A below R, rA twice
  EXPECT_GE(twice.problems.size(), 3U);
}

TEST(Repair, QpLimitIsReported) {
  const Instance inst = two_leaves(allen_rel({"<", ">"})).build();
  RepairOptions options;
  options.qp_limit = 1;
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 21)}), options);
  EXPECT_EQ(r.status, RepairStatus::Limit);
  EXPECT_EQ(r.stats.qps, 1U);
  EXPECT_NE(r.explanation.find("QP limit"), std::string::npos) << r.explanation;
}

TEST(Repair, StatsArePrintedAsNameValueLines) {
  const Instance inst = two_leaves(allen_rel({"<", ">"})).build();
  const RepairResult r = repair_schedule(inst, allocation({direct("A", "rA", 20), direct("B", "rB", 21)}));
  const std::string text = format_stats(r.stats);
  EXPECT_NE(text.find("qps: " + std::to_string(r.stats.qps) + "\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seconds: "), std::string::npos);
  EXPECT_GE(r.stats.qps, 2U);
}

// ---------------------------------------------------------------------------
// Bundled examples: a wrong schedule is repaired into one the checks accept.

std::string example(const std::string& name) { return std::string(COBA_SOURCE_DIR) + "/data/examples/" + name; }

TEST(Repair, BundledInvalidSchedulesAreRepaired) {
  for (const std::string dir : {"fig3", "disaster"}) {
    const model::LoadResult loaded = model::load_instance(example(dir + "/instance.json"));
    ASSERT_TRUE(loaded.ok()) << loaded.error.describe();
    const model::AllocationRead read = model::read_allocation_file(example(dir + "/invalid-schedule.json"));
    ASSERT_TRUE(read.ok()) << read.error.describe();
    Allocation given = read.allocation;
    given.total_cost.reset();  // repair keeps a misreported cost: not a time
    const RepairResult r = repair_schedule(loaded.instance, given);
    ASSERT_EQ(r.status, RepairStatus::Repaired) << dir << ": " << r.explanation;
    EXPECT_GT(r.squared_distance, 0.0);
    expect_valid(loaded.instance, r);
  }
}

// ---------------------------------------------------------------------------
// Property: random flat instances against an independent enumeration.

/// x_j - x_i <= bound over award starts (index -1: time 0).
struct Halfspace {
  int i = -1, j = -1;
  double bound = 0.0;
};

/// Allen's basic relations as the four comparisons x- y-, x- y+, x+ y-, x+ y+.
const std::map<std::string, std::string>& allen_table() {
  static const std::map<std::string, std::string> table{
      {"=", "=<>="}, {"<", "<<<<"}, {">", ">>>>"}, {"d", "><><"}, {"di", "<<>>"}, {"o", "<<><"}, {"oi", "><>>"},
      {"m", "<<=<"}, {"mi", ">=>>"}, {"s", "=<><"}, {"si", "=<>>"}, {"f", "><>="}, {"fi", "<<>="}};
  return table;
}

/// A feasible point of the halfspaces (Bellman-Ford from time 0), if any.
bool feasible(int n, const std::vector<Halfspace>& hs) {
  std::vector<double> d(static_cast<std::size_t>(n) + 1, 0.0);  // node 0: time 0; node k+1: x_k
  for (int round = 0; round <= n + 1; ++round) {
    bool changed = false;
    for (const Halfspace& h : hs) {
      const auto from = static_cast<std::size_t>(h.i + 1), to = static_cast<std::size_t>(h.j + 1);
      if (d[from] + h.bound < d[to] - 1e-12) {
        d[to] = d[from] + h.bound;
        changed = true;
      }
    }
    if (!changed) return true;
  }
  return false;
}

/// The nearest point to `target` in the intersection, by Dykstra's
/// alternating projections (each a closed form for one halfspace).
std::vector<double> dykstra(const std::vector<double>& target, const std::vector<Halfspace>& hs) {
  std::vector<double> x = target;
  std::vector<std::vector<double>> corr(hs.size(), std::vector<double>(x.size(), 0.0));
  for (int sweep = 0; sweep < 200000; ++sweep) {
    double moved = 0.0;
    for (std::size_t k = 0; k < hs.size(); ++k) {
      const Halfspace& h = hs[k];
      std::vector<double> y = x;
      for (std::size_t c = 0; c < y.size(); ++c) y[c] += corr[k][c];
      const double value = (h.j >= 0 ? y[static_cast<std::size_t>(h.j)] : 0.0) - (h.i >= 0 ? y[static_cast<std::size_t>(h.i)] : 0.0);
      std::vector<double> p = y;
      if (value > h.bound) {
        const double norm2 = (h.i >= 0 ? 1.0 : 0.0) + (h.j >= 0 ? 1.0 : 0.0);
        const double step = (value - h.bound) / norm2;
        if (h.j >= 0) p[static_cast<std::size_t>(h.j)] -= step;
        if (h.i >= 0) p[static_cast<std::size_t>(h.i)] += step;
      }
      for (std::size_t c = 0; c < y.size(); ++c) {
        corr[k][c] = y[c] - p[c];
        moved = std::max(moved, std::abs(p[c] - x[c]));
      }
      x = p;
    }
    if (moved < 1e-12) break;
  }
  return x;
}

/// An endpoint of a node in one scenario: the start of award `leaf` plus
/// `offset` (its duration, for an end).
struct Endpoint {
  int leaf = 0;
  double offset = 0.0;
};

TEST(RepairProperty, MatchesEnumerationOfEveryScenario) {
  const bool ok = rc::check("repair's distance is the least over every scenario's nearest schedule", [] {
    // R = AND(L0, ..., and maybe P = AND(the last two leaves)).
    const int leaves = *rc::gen::inRange(2, 5);
    const bool nested = leaves >= 3 && *rc::gen::arbitrary<bool>();
    Builder b;
    std::vector<std::string> ids;
    for (int k = 0; k < leaves; ++k) ids.push_back("L" + std::to_string(k));
    auto id = [&](int k) { return ids[static_cast<std::size_t>(k)]; };
    std::vector<std::string> root_children(ids.begin(), ids.end() - (nested ? 2 : 0));
    if (nested) root_children.push_back("P");
    b.inner("R", NodeKind::And, root_children);
    if (nested) b.inner("P", NodeKind::And, {id(leaves - 2), id(leaves - 1)});
    std::vector<double> durations, earliest;
    std::vector<bool> reserve;
    for (int k = 0; k < leaves; ++k) {
      const double d = *rc::gen::inRange(1, 8);
      durations.push_back(d);
      b.leaf(id(k), d, {static_cast<double>(*rc::gen::inRange(0, 4)), 0.0});
      reserve.push_back(*rc::gen::inRange(0, 3) == 0);
      earliest.push_back(reserve.back() ? 0.0 : *rc::gen::inRange(0, 6));
      if (reserve.back()) {
        b.reserve(id(k), d);
      } else {
        b.bid("r" + std::to_string(k), id(k), d, earliest.back());
      }
      if (*rc::gen::inRange(0, 4) == 0) b.node(id(k)).window.deadline = *rc::gen::inRange(8, 30);
    }
    std::vector<std::string> names;
    for (const auto& [name, key] : allen_table()) names.push_back(name);
    struct Constraint {
      std::string first, second;
      std::vector<std::string> basics;
    };
    std::vector<Constraint> constraints;
    auto constrain_group = [&](const std::string& parent, const std::vector<std::string>& group) {
      for (std::size_t i = 0; i < group.size(); ++i) {
        for (std::size_t j = i + 1; j < group.size(); ++j) {
          if (*rc::gen::inRange(0, 3) == 0) continue;
          std::vector<std::string> chosen;
          const int size = *rc::gen::inRange(1, leaves <= 3 ? 4 : 3);
          for (int s = 0; s < size; ++s) chosen.push_back(*rc::gen::elementOf(names));
          std::sort(chosen.begin(), chosen.end());
          chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
          temporal::Relation r;
          for (const std::string& n : chosen) r |= allen_rel({n.c_str()});
          b.constraint(parent, group[i], group[j], r);
          constraints.push_back({group[i], group[j], chosen});
        }
      }
    };
    constrain_group("R", root_children);
    if (nested) constrain_group("P", {id(leaves - 2), id(leaves - 1)});
    const Instance inst = b.build();
    Allocation given;
    std::vector<double> target;
    for (int k = 0; k < leaves; ++k) {
      const double s = *rc::gen::inRange(0, 25);
      target.push_back(s);
      given.awards.push_back(reserve[static_cast<std::size_t>(k)] ? reserved(id(k), s) : direct(id(k), "r" + std::to_string(k), s));
    }
    const RepairResult r = repair_schedule(inst, given);
    RC_ASSERT(r.status != RepairStatus::Limit);
    RC_ASSERT(r.status != RepairStatus::InvalidAllocation);
    const double gap = r.gap;

    // The enumeration: a basic relation per constraint, an order per
    // reserve pair, and (nested) which leaf starts P and which ends it.
    std::vector<Halfspace> fixed;
    for (int k = 0; k < leaves; ++k) {
      fixed.push_back({k, -1, -earliest[static_cast<std::size_t>(k)]});  // 0 - x_k <= -earliest
      if (const auto& d = b.node(id(k)).window.deadline) fixed.push_back({-1, k, *d - durations[static_cast<std::size_t>(k)]});
    }
    std::vector<std::array<int, 2>> reserve_pairs;
    for (int i = 0; i < leaves; ++i) {
      for (int j = i + 1; j < leaves; ++j) {
        if (reserve[static_cast<std::size_t>(i)] && reserve[static_cast<std::size_t>(j)]) reserve_pairs.push_back({i, j});
      }
    }
    const std::size_t hull_choices = nested ? 2 : 0;
    std::vector<std::size_t> choice(constraints.size() + reserve_pairs.size() + hull_choices, 0);
    double best = INFINITY;
    for (;;) {
      std::vector<Halfspace> hs = fixed;
      const std::size_t base = constraints.size() + reserve_pairs.size();
      const int p_first = nested ? leaves - 2 + static_cast<int>(choice[base]) : -1;
      const int p_last = nested ? leaves - 2 + static_cast<int>(choice[base + 1]) : -1;
      auto endpoint = [&](const std::string& node, bool end) {
        if (node == "P") {
          const int leaf = end ? p_last : p_first;
          return Endpoint{leaf, end ? durations[static_cast<std::size_t>(leaf)] : 0.0};
        }
        const int leaf = std::stoi(node.substr(1));
        return Endpoint{leaf, end ? durations[static_cast<std::size_t>(leaf)] : 0.0};
      };
      if (nested) {
        for (const int c : {leaves - 2, leaves - 1}) {
          hs.push_back({c, p_first, 0.0});  // x_first <= x_c
          hs.push_back({p_last, c, durations[static_cast<std::size_t>(p_last)] - durations[static_cast<std::size_t>(c)]});
        }
      }
      for (std::size_t c = 0; c < constraints.size(); ++c) {
        const std::string& key = allen_table().at(constraints[c].basics[choice[c]]);
        for (int q = 0; q < 4; ++q) {
          const Endpoint a = endpoint(constraints[c].first, q >= 2);
          const Endpoint e = endpoint(constraints[c].second, q % 2 == 1);
          const char rel = key[static_cast<std::size_t>(q)];
          // x_a + oa (rel) x_e + oe.
          if (rel == '<' || rel == '=') hs.push_back({e.leaf, a.leaf, e.offset - a.offset - (rel == '<' ? gap : 0.0)});
          if (rel == '>' || rel == '=') hs.push_back({a.leaf, e.leaf, a.offset - e.offset - (rel == '>' ? gap : 0.0)});
        }
      }
      for (std::size_t p = 0; p < reserve_pairs.size(); ++p) {
        const auto [i, j] = reserve_pairs[p];
        const double travel = std::abs(b.node(id(i)).location.x - b.node(id(j)).location.x);
        const bool i_first = choice[constraints.size() + p] == 0;
        const int first = i_first ? i : j, second = i_first ? j : i;
        hs.push_back({second, first, -(durations[static_cast<std::size_t>(first)] + travel)});
      }
      if (feasible(leaves, hs)) {
        const std::vector<double> x = dykstra(target, hs);
        double dist = 0.0;
        for (std::size_t k = 0; k < x.size(); ++k) dist += (x[k] - target[k]) * (x[k] - target[k]);
        best = std::min(best, dist);
      }
      std::size_t pos = 0;
      for (; pos < choice.size(); ++pos) {
        const std::size_t options = pos < constraints.size() ? constraints[pos].basics.size() : 2;
        if (++choice[pos] < options) break;
        choice[pos] = 0;
      }
      if (pos == choice.size()) break;
    }
    RC_TAG(std::isfinite(best) ? (best > 0 ? "moved" : "kept") : "infeasible", nested ? "nested" : "flat");
    if (!std::isfinite(best)) {
      RC_ASSERT(r.status == RepairStatus::Infeasible);
      RC_ASSERT(!r.explanation.empty());
      return;
    }
    RC_ASSERT(r.status == RepairStatus::Repaired);
    RC_ASSERT(std::abs(r.squared_distance - best) <= 1e-5 * (1.0 + best));
    RC_ASSERT(independent_violations(inst, r.allocation).empty());
  });
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace coba::solver
