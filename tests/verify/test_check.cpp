// Every rule of docs/allocation-format.md "What coba verify checks": produced
// by a broken allocation (rule name and numbers in the message) and absent
// from the valid one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coba/verify/check.hpp"
#include "fixtures.hpp"

namespace coba::verify {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;
using namespace coba::verify::testing;

class Relay : public ::testing::Test {
 protected:
  model::Instance instance = relay_instance();
  model::Allocation alloc = relay_valid();

  Report check(const CheckOptions& options = {}) const { return check_allocation(instance, alloc, options); }

  /// The only violation is of `rule`; returns it.
  Violation only(std::string_view rule) const {
    const Report r = check();
    EXPECT_EQ(r.violations.size(), 1U) << all_text(r);
    EXPECT_FALSE(r.valid());
    if (r.violations.empty()) return {};
    EXPECT_EQ(r.violations.front().rule, rule) << all_text(r);
    return r.violations.front();
  }
};

TEST_F(Relay, ValidAllocationHasNoViolationOfAnyRule) {
  const Report r = check();
  EXPECT_TRUE(r.valid()) << all_text(r);
  ASSERT_TRUE(r.computed_total_cost.has_value());
  EXPECT_DOUBLE_EQ(*r.computed_total_cost, 50.0);
  // Intervals: the awards, the AND root as the hull, the OR as its chosen child.
  const NodeInterval* t = r.interval_of("T");
  ASSERT_NE(t, nullptr);
  EXPECT_FALSE(t->awarded);
  EXPECT_FALSE(t->partial);
  EXPECT_DOUBLE_EQ(t->start, 0.0);
  EXPECT_DOUBLE_EQ(t->end, 35.0);
  const NodeInterval* o = r.interval_of("O");
  ASSERT_NE(o, nullptr);
  EXPECT_DOUBLE_EQ(o->start, 30.0);
  EXPECT_DOUBLE_EQ(o->end, 35.0);
  const NodeInterval* c = r.interval_of("C");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->awarded);
  EXPECT_EQ(c->award, 2);
  EXPECT_DOUBLE_EQ(c->end, 28.0);
  EXPECT_EQ(r.interval_of("E"), nullptr);  // the branch O did not take
  // The free milestone was found (A ends at 10, C starts at 20: any time in [10, 20]).
  bool found = false;
  for (const MilestoneTime& m : r.milestones) {
    if (m.milestone == "handover") {
      found = true;
      EXPECT_EQ(m.source, MilestoneSource::Found);
      EXPECT_GE(m.time, 10.0);
      EXPECT_LE(m.time, 20.0);
    }
    if (m.milestone == "check") {
      EXPECT_EQ(m.source, MilestoneSource::Fixed);
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(Relay, ReportedNumbersThatMatchPass) {
  award(alloc, "A").cost = 10;
  award(alloc, "A").end = 10;
  award(alloc, "B").cost = 15;
  award(alloc, "C").end = 28;
  alloc.total_cost = 50;
  alloc.milestones["handover"] = 12;
  alloc.milestones["check"] = 30;
  const Report r = check();
  EXPECT_TRUE(r.valid()) << all_text(r);
}

TEST_F(Relay, UnknownNode) {
  alloc.awards.push_back(reserve("Z", 50));
  const Violation v = only(rule::kUnknownNode);
  EXPECT_THAT(v.message, HasSubstr("\"Z\""));
  EXPECT_THAT(v.nodes, ElementsAre("Z"));
}

TEST_F(Relay, UnknownRobotAndExecutor) {
  award(alloc, "A").robot = "r9";
  EXPECT_THAT(only(rule::kUnknownRobot).message, HasSubstr("\"r9\""));
  alloc = relay_valid();
  award(alloc, "C").executor = "r99";
  const Violation v = only(rule::kUnknownRobot);
  EXPECT_THAT(v.message, HasSubstr("executor \"r99\""));
  EXPECT_THAT(v.robots, ElementsAre("r99"));
}

TEST_F(Relay, MalformedAwards) {
  award(alloc, "A").executor = "r3";  // a direct award with an executor
  award(alloc, "B").robot = "r1";     // a reserve award with a robot
  award(alloc, "D").start = std::numeric_limits<double>::quiet_NaN();
  const Report r = check();
  const std::vector<Violation> bad = of_rule(r, rule::kMalformedAward);
  ASSERT_EQ(bad.size(), 3U) << all_text(r);
  EXPECT_THAT(bad[0].message, HasSubstr("names an executor"));
  EXPECT_THAT(bad[1].message, HasSubstr("reserve award names no robot"));
  EXPECT_THAT(bad[2].message, HasSubstr("not finite"));
}

TEST_F(Relay, DuplicateAward) {
  alloc.awards.push_back(reserve("B", 30));
  const Violation v = only(rule::kDuplicateAward);
  EXPECT_THAT(v.message, HasSubstr("B has 2 awards"));
  EXPECT_THAT(v.nodes, ElementsAre("B"));
  EXPECT_THAT(v.awards, ElementsAre(1, 4));
}

TEST_F(Relay, CutTwoAwardsOnPath) {
  // O takes the branch E (r4's inner bid), and E1 is awarded under it too.
  remove_award(alloc, "D");
  alloc.awards.push_back(direct("E", "r4", 30));
  EXPECT_TRUE(check().valid()) << all_text(check());
  alloc.awards.push_back(reserve("E1", 35));
  const Violation v = only(rule::kCutTwoAwardsOnPath);
  EXPECT_THAT(v.nodes, ElementsAre("E", "E1"));
  EXPECT_THAT(v.message, HasSubstr("E is awarded and so is E1 below it"));
}

TEST_F(Relay, CutOrTwoBranches) {
  alloc.awards.push_back(reserve("E1", 40));
  alloc.awards.push_back(reserve("E2", 55));
  const Violation v = only(rule::kCutOrTwoBranches);
  EXPECT_THAT(v.nodes, ElementsAre("O", "D", "E"));
  EXPECT_THAT(v.message, HasSubstr("OR node O has awards under 2 of its children: D, E"));
}

TEST_F(Relay, CutUncoveredLeaf) {
  remove_award(alloc, "B");
  const Violation v = only(rule::kCutUncovered);
  EXPECT_THAT(v.message, HasSubstr("leaf B is not awarded"));
  EXPECT_TRUE(v.awards.empty());
  // The root's hull misses B: it is partial, and its relations are not judged on it.
  const Report r = check();
  ASSERT_NE(r.interval_of("T"), nullptr);
  EXPECT_TRUE(r.interval_of("T")->partial);
}

TEST_F(Relay, CutUncoveredOr) {
  remove_award(alloc, "D");
  const Violation v = only(rule::kCutUncovered);
  EXPECT_THAT(v.message, HasSubstr("OR node O has no award under any of its children (D, E)"));
}

TEST_F(Relay, EmptyAllocationIsUncovered) {
  alloc.awards.clear();
  const Report r = check();
  EXPECT_FALSE(r.valid());
  for (const Violation& v : r.violations) EXPECT_EQ(v.rule, rule::kCutUncovered) << v.describe();
  EXPECT_EQ(r.violations.size(), 4U) << all_text(r);  // A, B, C and the OR node O
  ASSERT_TRUE(r.computed_total_cost.has_value());
  EXPECT_EQ(*r.computed_total_cost, 0.0);
}

TEST_F(Relay, NoSuchBid) {
  award(alloc, "A").robot = "r4";  // r4 bids on E only
  const Violation v = only(rule::kNoSuchBid);
  EXPECT_THAT(v.message, HasSubstr("r4 has no direct bid on A"));
  EXPECT_THAT(v.hint, HasSubstr("r1 (direct)"));
  EXPECT_FALSE(check().computed_total_cost.has_value());
}

TEST_F(Relay, NoSuchIndirectBidOrReserve) {
  award(alloc, "C").executor = "r8";
  EXPECT_THAT(only(rule::kNoSuchBid).message, HasSubstr("r2 has no indirect bid on C for executor r8"));
  alloc = relay_valid();
  award(alloc, "A") = reserve("A", 0);
  EXPECT_THAT(only(rule::kNoSuchBid).message, HasSubstr("the auctioneer has no reserve for A"));
  alloc = relay_valid();
  award(alloc, "A").robot = "r0";
  const Violation v = only(rule::kNoSuchBid);
  EXPECT_THAT(v.hint, HasSubstr("the auctioneer does not bid"));
}

TEST_F(Relay, InvalidIndirectBid) {
  award(alloc, "C").executor = "r6";  // r6 is in N1, the auction's, and bid directly on C
  const Violation v = only(rule::kInvalidIndirectBid);
  EXPECT_THAT(v.message, HasSubstr("r6 is in the auction's sub-network N1 and bid directly on C (cost 25)"));
  EXPECT_THAT(v.robots, ElementsAre("r2", "r6"));
}

TEST_F(Relay, AcquaintanceZero) {
  award(alloc, "C").executor = "r5";
  const Violation v = only(rule::kAcquaintanceZero);
  EXPECT_THAT(v.message, HasSubstr("relay r2 has acquaintance degree 0 for executor r5"));
}

TEST_F(Relay, RobotUsedTwice) {
  // r3 wins A (its bid starts at 2) and D.
  award(alloc, "A") = direct("A", "r3", 2);
  award(alloc, "B").start = 12;
  const Violation v = only(rule::kRobotUsedTwice);
  EXPECT_THAT(v.message, HasSubstr("r3 is used by 2 awards: direct winner of A, direct winner of D"));
  EXPECT_THAT(v.robots, ElementsAre("r3"));
  EXPECT_THAT(v.nodes, ElementsAre("A", "D"));
  EXPECT_THAT(v.awards, ElementsAre(0, 3));
}

TEST_F(Relay, RobotUsedTwiceAsRelayAndAsWinner) {
  award(alloc, "A").robot = "r2";  // r2 relays C for r7 already (and has no bid on A)
  const Report r = check();
  EXPECT_THAT(rules(r), UnorderedElementsAre("no-such-bid", "robot-used-twice")) << all_text(r);
  const std::vector<Violation> twice = of_rule(r, rule::kRobotUsedTwice);
  ASSERT_EQ(twice.size(), 1U);
  EXPECT_EQ(twice[0].message, "r2 is used by 2 awards: direct winner of A, relay of C (executor r7)");
}

TEST_F(Relay, ExecutorUsedTwice) {
  award(alloc, "D").robot = "r7";  // r7 executes C for r2
  const std::vector<Violation> twice = of_rule(check(), rule::kRobotUsedTwice);
  ASSERT_EQ(twice.size(), 1U);
  EXPECT_EQ(twice[0].message, "r7 is used by 2 awards: executor of C (relay r2), direct winner of D");
}

TEST_F(Relay, WrongType) {
  award(alloc, "A").robot = "r8";  // TYPE2 on a TYPE1 leaf
  const Violation v = only(rule::kWrongType);
  EXPECT_THAT(v.message, HasSubstr("leaf A is executed by r8 of type TYPE2, which A does not list (capable: TYPE1)"));
}

TEST_F(Relay, WrongTypeOfTheAuctioneer) {
  award(alloc, "C") = reserve("C", 20);  // the auctioneer r0 is TYPE1, C needs TYPE2
  const Report r = check();
  const std::vector<Violation> wrong = of_rule(r, rule::kWrongType);
  ASSERT_EQ(wrong.size(), 1U) << all_text(r);
  EXPECT_THAT(wrong[0].message, HasSubstr("executed by r0 of type TYPE1"));
}

TEST_F(Relay, EarlyStart) {
  award(alloc, "D").start = 24;  // r3's bid on D starts at 25 at the earliest
  const Report r = check();
  // D [24, 29] also ends T (and O) before the fixed milestone check at 30.
  EXPECT_THAT(rules(r), ElementsAre("early-start", "milestone", "interval-point")) << all_text(r);
  EXPECT_THAT(r.violations[0].message, HasSubstr("D (won by r3) starts at 24, before its bid's earliest start 25"));
  EXPECT_THAT(r.violations[1].message, HasSubstr("milestone check (30, fixed) lies outside T [0, 29]"));
}

TEST_F(Relay, EarlyStartOfAReserve) {
  instance.auction.reserves[0].earliest_start = 11;  // B's reserve
  const Violation v = only(rule::kEarlyStart);
  EXPECT_THAT(v.message, HasSubstr("B (reserve) starts at 10, before its reserve's earliest start 11"));
}

TEST_F(Relay, WindowOfAnAward) {
  award(alloc, "B").start = 36;  // B's window is [5, 40]
  Violation v = only(rule::kWindow);
  EXPECT_THAT(v.message, HasSubstr("B [36, 41] ends after its deadline 40"));
  EXPECT_THAT(v.hint, HasSubstr("start B by 35"));
  EXPECT_THAT(v.points, ElementsAre(40.0));
}

TEST_F(Relay, ReleaseOfAnAward) {
  award(alloc, "A").start = -6;  // A before B still holds; B before its release 5
  award(alloc, "B").start = 4;
  const Report r = check();
  EXPECT_THAT(rules(r), UnorderedElementsAre("early-start", "window", "window")) << all_text(r);
  bool release = false;
  for (const Violation& v : of_rule(r, rule::kWindow))
    release = release || v.message.find("B [4, 9] starts before its release 5") != std::string::npos;
  EXPECT_TRUE(release) << all_text(r);
}

TEST_F(Relay, Allen) {
  award(alloc, "B").start = 8;
  const Violation v = only(rule::kAllen);
  EXPECT_EQ(v.message, "A [0, 10] and B [8, 13]: required {< m}, actual o");
  EXPECT_THAT(v.nodes, ElementsAre("A", "B"));
  EXPECT_THAT(v.robots, ElementsAre("r1", "r0"));
  EXPECT_THAT(v.awards, ElementsAre(0, 1));
  EXPECT_THAT(v.hint, HasSubstr("start B at or after A's end 10"));
}

TEST_F(Relay, AllenBelowTheCutIsNotChecked) {
  // E1 {<} E2 is inside E; once E is awarded whole (r4), E's children are its own business.
  remove_award(alloc, "D");
  alloc.awards.push_back(direct("E", "r4", 30));
  EXPECT_TRUE(check().valid()) << all_text(check());
  // But with E above the cut, E1 and E2 must keep it.
  remove_award(alloc, "E");
  alloc.awards.push_back(reserve("E1", 30));
  alloc.awards.push_back(reserve("E2", 32));
  const Report r = check();
  const std::vector<Violation> allen = of_rule(r, rule::kAllen);
  ASSERT_EQ(allen.size(), 1U) << all_text(r);
  EXPECT_EQ(allen[0].message, "E1 [30, 34] and E2 [32, 36]: required {<}, actual o");
}

TEST_F(Relay, IntervalPointWithAnAbsoluteTime) {
  award(alloc, "C").start = 55;
  const Violation v = only(rule::kIntervalPoint);
  EXPECT_EQ(v.message, "C [55, 63] and time 60: required {<}, actual di");
  EXPECT_THAT(v.hint, HasSubstr("C must end before time 60"));
  EXPECT_THAT(v.points, ElementsAre(60.0));
}

TEST_F(Relay, IntervalPointWithAFixedMilestone) {
  award(alloc, "D").start = 31;  // O = D [31, 36] starts after check (30)
  const Violation v = only(rule::kIntervalPoint);
  EXPECT_EQ(v.message, "O [31, 36] and milestone check (30): required {si di}, actual >");
}

TEST_F(Relay, IntervalPointWithAGivenMilestone) {
  alloc.milestones["handover"] = 25;  // after C's start 20, but C {> si} handover
  const Report r = check();
  EXPECT_THAT(rules(r), ElementsAre("interval-point")) << all_text(r);
  EXPECT_EQ(r.violations[0].message, "C [20, 28] and milestone handover (25): required {> si}, actual di");
}

TEST_F(Relay, FreeMilestoneWithNoFittingTime) {
  // handover must be >= A's end (10) and <= C's start: C at 5 leaves no time.
  award(alloc, "C").start = 5;
  const Violation v = only(rule::kIntervalPoint);
  EXPECT_THAT(v.message,
              HasSubstr("free milestone handover of T: no time satisfies A [0, 10] {fi <} and C [5, 13] {> si} "
                        "within T [0, 35]"));
  EXPECT_THAT(v.nodes, ElementsAre("A", "C", "T"));
}

TEST_F(Relay, FreeMilestoneAtTheOnlyFittingTime) {
  award(alloc, "C").start = 10;  // handover = 10 exactly: A fi, C si
  const Report r = check();
  EXPECT_TRUE(r.valid()) << all_text(r);
  for (const MilestoneTime& m : r.milestones) {
    if (m.milestone == "handover") {
      EXPECT_DOUBLE_EQ(m.time, 10.0);
    }
  }
}

TEST_F(Relay, MilestoneFixedGivenOtherwise) {
  alloc.milestones["check"] = 31;
  const Violation v = only(rule::kMilestone);
  EXPECT_EQ(v.message, "milestone check of T is fixed at 30, the allocation gives 31");
}

TEST_F(Relay, MilestoneOutsideItsNode) {
  // T spans [0, 35]; a given handover at 40 lies outside (and after C's start).
  alloc.milestones["handover"] = 40;
  const Report r = check();
  const std::vector<Violation> ms = of_rule(r, rule::kMilestone);
  ASSERT_EQ(ms.size(), 1U) << all_text(r);
  EXPECT_EQ(ms[0].message, "milestone handover (40, given) lies outside T [0, 35]");
}

TEST_F(Relay, UnknownMilestone) {
  alloc.milestones["nope"] = 3;
  const Violation v = only(rule::kUnknownMilestone);
  EXPECT_THAT(v.message, HasSubstr("\"nope\""));
}

class RelayReserves : public Relay {
 protected:
  // O takes E at reserve: B [10, 15], E1 [26, 30], E2 [40, 44]. The auctioneer
  // (speed 1) needs 10 from B (0, 10) to E1 (0, 20) and 10 from E1 to E2 (0, 30).
  void SetUp() override {
    remove_award(alloc, "D");
    alloc.awards.push_back(reserve("E1", 26));
    alloc.awards.push_back(reserve("E2", 40));
  }
};

TEST_F(RelayReserves, SequentialWithTravelPasses) { EXPECT_TRUE(check().valid()) << all_text(check()); }

TEST_F(RelayReserves, ReserveOverlap) {
  award(alloc, "E2").start = 39;
  const Violation v = only(rule::kReserveOverlap);
  EXPECT_THAT(v.message,
              HasSubstr("E1 [26, 30] and E2 [39, 43], which are 9 apart; travelling from E1 to E2 takes 10"));
  EXPECT_THAT(v.hint, HasSubstr("start E2 at 40 or later"));
  EXPECT_THAT(v.robots, ElementsAre("r0"));
  EXPECT_THAT(v.awards, ElementsAre(3, 4));  // E1 and E2, after A, B, C
}

TEST_F(RelayReserves, ReserveOverlapInTime) {
  award(alloc, "E1").start = 12;
  const Report r = check();
  const std::vector<Violation> v = of_rule(r, rule::kReserveOverlap);
  ASSERT_EQ(v.size(), 1U) << all_text(r);
  EXPECT_THAT(v[0].message, HasSubstr("B [10, 15] and E1 [12, 16], which overlap by 3"));
}

TEST_F(RelayReserves, EpsilonOnTheTravelGap) {
  award(alloc, "E2").start = 40 - 0.5e-6;
  EXPECT_TRUE(check().valid()) << all_text(check());
  award(alloc, "E2").start = 40 - 2e-6;
  EXPECT_THAT(rules(check()), ElementsAre("reserve-overlap"));
}

TEST_F(Relay, AwardCost) {
  award(alloc, "A").cost = 11;
  const Violation v = only(rule::kCost);
  EXPECT_THAT(v.message, HasSubstr("reports cost 11, its winning bid costs 10"));
}

TEST_F(Relay, TotalCost) {
  alloc.total_cost = 51;
  const Violation v = only(rule::kCost);
  EXPECT_EQ(v.message, "total_cost 51 differs from the winners' costs, which sum to 50");
}

TEST_F(Relay, End) {
  award(alloc, "C").end = 30;
  const Violation v = only(rule::kEnd);
  EXPECT_THAT(v.message, HasSubstr("reports end 30, but start 20 + duration 8 = 28"));
}

TEST_F(Relay, EveryViolationIsReported) {
  award(alloc, "A").cost = 11;              // cost
  award(alloc, "B").start = 8;              // allen A-B
  award(alloc, "C").start = 55;             // interval-point with time 60
  award(alloc, "D").robot = "r1";           // no-such-bid, and r1 twice
  alloc.awards.push_back(reserve("Q", 0));  // unknown-node
  alloc.milestones["check"] = 29;           // milestone
  alloc.total_cost = 1;                     // total cost not checked: D has no winner
  const Report r = check();
  EXPECT_THAT(rules(r), UnorderedElementsAre("unknown-node", "no-such-bid", "cost", "robot-used-twice", "allen",
                                             "milestone", "interval-point"))
      << all_text(r);
  EXPECT_FALSE(r.computed_total_cost.has_value());
}

TEST_F(Relay, EpsilonBoundary) {
  // A [0, 10] meets B when B starts within epsilon of 10.
  award(alloc, "B").start = 10 - 0.5e-6;
  EXPECT_TRUE(check().valid()) << all_text(check());
  award(alloc, "B").start = 10 - 2e-6;
  EXPECT_THAT(rules(check()), ElementsAre("allen"));
  // A larger tolerance accepts it again.
  EXPECT_TRUE(check({1e-5}).valid());
  // Early start and windows use the same tolerance.
  award(alloc, "B").start = 10;
  award(alloc, "D").start = 25 - 0.5e-6;
  EXPECT_THAT(rules(check()), ElementsAre("interval-point"));  // O [25, 30] vs check 30: fi, but early start holds
  award(alloc, "D").start = 25 - 2e-6;                         // now T [0, 30 - 2e-6] also misses check (30)
  EXPECT_THAT(rules(check()), UnorderedElementsAre("early-start", "milestone", "interval-point"));
  // Reported costs.
  award(alloc, "D").start = 30;
  award(alloc, "A").cost = 10 + 0.5e-6;
  EXPECT_TRUE(check().valid());
  award(alloc, "A").cost = 10 + 2e-6;
  EXPECT_THAT(rules(check()), ElementsAre("cost"));
}

TEST_F(Relay, BelowTheCutAwardsAreUncheckedIntervals) {
  remove_award(alloc, "D");
  alloc.awards.push_back(direct("E", "r4", 30));
  alloc.awards.push_back(reserve("E1", 35));
  const Report r = check();
  bool saw = false;
  for (const NodeInterval& i : r.intervals) {
    if (i.node == "E1") {
      saw = true;
      EXPECT_FALSE(i.checked);
    }
  }
  EXPECT_TRUE(saw);
  EXPECT_EQ(r.interval_of("E1"), nullptr);
}

// A second, small tree for hulls, partial hulls and the exact milestone search.
//   P AND [X, Y], window [0, 50], milestone m (free): X {di} m, Y {di} m.
model::Instance pair_instance() {
  InstanceBuilder b;
  b.in.name = "pair";
  b.type("T1").robot("ra", "T1").robot("rx", "T1").robot("ry", "T1");
  b.inner("P", model::NodeKind::And, {"X", "Y"}).leaf("X", 10, {"T1"}).leaf("Y", 10, {"T1"});
  b.window("P", 0, 50).milestone("P", "m");
  b.point_milestone("P", "X", "m", {"di"}).point_milestone("P", "Y", "m", {"di"});
  b.bid("rx", "X", 1, 10).bid("ry", "Y", 1, 10);
  b.auctioneer("ra");
  return b.build();
}

TEST(Pair, FreeMilestoneNeedsAnOpenPieceBetweenEndpoints) {
  const model::Instance in = pair_instance();
  model::Allocation a;
  a.awards = {direct("X", "rx", 0), direct("Y", "ry", 5)};
  Report r = check_allocation(in, a);
  EXPECT_TRUE(r.valid()) << all_text(r);
  ASSERT_EQ(r.milestones.size(), 1U);
  EXPECT_GT(r.milestones[0].time, 5.0);  // strictly inside both X [0, 10] and Y [5, 15]
  EXPECT_LT(r.milestones[0].time, 10.0);
  // Y [10, 20]: no point is strictly inside both.
  a.awards[1].start = 10;
  r = check_allocation(in, a);
  EXPECT_THAT(rules(r), ElementsAre("interval-point")) << all_text(r);
  // With tolerance eps, "inside" means more than eps from both ends: Y starting
  // 1.5e-6 before X's end leaves nothing, 3e-6 before leaves an open piece of width 1e-6.
  a.awards[1].start = 10 - 1.5e-6;
  EXPECT_FALSE(check_allocation(in, a).valid());
  a.awards[1].start = 10 - 3e-6;
  r = check_allocation(in, a);
  EXPECT_TRUE(r.valid()) << all_text(r);
}

TEST(Pair, HullOfTheChildrenAndItsWindow) {
  const model::Instance in = pair_instance();
  model::Allocation a;
  a.awards = {direct("X", "rx", 3), direct("Y", "ry", 8)};
  Report r = check_allocation(in, a);
  ASSERT_TRUE(r.valid()) << all_text(r);
  ASSERT_NE(r.interval_of("P"), nullptr);
  EXPECT_DOUBLE_EQ(r.interval_of("P")->start, 3.0);
  EXPECT_DOUBLE_EQ(r.interval_of("P")->end, 18.0);
  a.awards[1].start = 45;  // P [3, 55] ends after 50 (and m fits nowhere: X, Y apart)
  r = check_allocation(in, a);
  const std::vector<Violation> w = of_rule(r, rule::kWindow);
  ASSERT_EQ(w.size(), 1U) << all_text(r);
  EXPECT_EQ(w[0].message, "P [3, 55] ends after its deadline 50");
  EXPECT_THAT(w[0].nodes, ElementsAre("P"));
}

TEST(Pair, PartialHullStillBreaksItsWindow) {
  const model::Instance in = pair_instance();
  model::Allocation a;
  a.awards = {direct("X", "rx", 45)};  // Y uncovered; P is at least [45, 55]
  const Report r = check_allocation(in, a);
  EXPECT_THAT(rules(r), UnorderedElementsAre("cut-uncovered", "window")) << all_text(r);
  const std::vector<Violation> w = of_rule(r, rule::kWindow);
  ASSERT_EQ(w.size(), 1U);
  EXPECT_THAT(w[0].message,
              HasSubstr("P [45, 55] (at least: a child's interval is unknown) ends after its deadline 50"));
}

TEST(Pair, ViolationDescribe) {
  const Violation v{"allen", {"a", "b"}, {}, {}, {}, "a [0, 1] and b [0, 1]: required {<}, actual =", "move b"};
  EXPECT_EQ(v.describe(), "allen: a [0, 1] and b [0, 1]: required {<}, actual = (hint: move b)");
}

}  // namespace
}  // namespace coba::verify
