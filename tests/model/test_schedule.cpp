// model/schedule: fixed cut and winners → the earliest schedule, or why none.
#include <gtest/gtest.h>

#include <cmath>

#include "coba/model/load.hpp"
#include "coba/model/schedule.hpp"

namespace coba::model {
namespace {

struct Fig3 {
  LoadResult loaded = load_instance(std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/instance.json");
  IndexedInstance ix = index_instance(loaded.instance);

  int node(const std::string& id) const { return ix.ids.node.at(id); }
  int bid(const std::string& robot, const std::string& node_id) const {
    for (std::size_t k = 0; k < ix.bids.size(); ++k) {
      const IndexedBid& b = ix.bids[k];
      if (b.robot == ix.ids.robot.at(robot) && b.node == node(node_id) && b.executor < 0) return static_cast<int>(k);
    }
    return -2;
  }
};

TEST(Schedule, EarliestScheduleOfTheHandAllocation) {
  const Fig3 f;
  ASSERT_TRUE(f.loaded.ok());
  const std::vector<ScheduledAward> awards{
      {f.node("T1"), f.bid("r1", "T1")}, {f.node("T2"), f.bid("r2", "T2")}, {f.node("t31"), f.bid("r3", "t31")}};
  const ScheduleResult r = schedule_awards(f.ix, awards);
  ASSERT_EQ(r.status, ScheduleResult::Status::Consistent) << r.explanation;
  EXPECT_DOUBLE_EQ(r.starts[0], 15.0);
  EXPECT_DOUBLE_EQ(r.starts[1], 55.0);
  EXPECT_DOUBLE_EQ(r.starts[2], 100.0);
  // report: T3 ends before or at it, and it lies within T = [15, 140].
  ASSERT_EQ(r.milestones.count("report"), 1U);
  EXPECT_DOUBLE_EQ(r.milestones.at("report"), 140.0);
  const Allocation a = make_allocation(f.ix, awards, r, "test");
  EXPECT_DOUBLE_EQ(*a.total_cost, 240.0);
  EXPECT_EQ(a.awards[0].robot, "r1");
}

TEST(Schedule, ReserveLeavesWaitForTheAuctioneersTravel) {
  const Fig3 f;
  const std::vector<ScheduledAward> awards{{f.node("t11"), f.bid("r1", "t11")},
                                           {f.node("t12"), f.bid("r2", "t12")},
                                           {f.node("T2"), -1},
                                           {f.node("e1"), -1},
                                           {f.node("e2"), f.bid("r3", "e2")}};
  const ScheduleResult r = schedule_awards(f.ix, awards);
  ASSERT_EQ(r.status, ScheduleResult::Status::Consistent) << r.explanation;
  // T2 at reserve from 50 to 70 at (200, 120); e1 at (210, 200): travel at the
  // auctioneer's speed 2 is √6500 / 2 ≈ 40.31; e1 and e2 start together.
  const double travel = std::sqrt(6500.0) / 2.0;
  EXPECT_DOUBLE_EQ(r.starts[2], 50.0);
  EXPECT_NEAR(r.starts[3], 70.0 + travel, 1e-9);
  EXPECT_NEAR(r.starts[4], r.starts[3], 1e-9);
  EXPECT_DOUBLE_EQ(reserve_travel(f.ix, f.node("T2"), f.node("e1")), travel);
}

TEST(Schedule, InfeasibleWinnersAreExplainedByAMinimalCore) {
  Fig3 f;
  Instance inst = f.loaded.instance;
  for (TaskNode& n : inst.tree.nodes) {
    if (n.id == "T") n.window.deadline = 130.0;
  }
  const IndexedInstance ix = index_instance(inst);
  const std::vector<ScheduledAward> awards{
      {f.node("T1"), f.bid("r1", "T1")}, {f.node("T2"), f.bid("r2", "T2")}, {f.node("t31"), f.bid("r3", "t31")}};
  ScheduleOptions options;
  options.explain = true;
  const ScheduleResult r = schedule_awards(ix, awards, options);
  ASSERT_EQ(r.status, ScheduleResult::Status::Inconsistent);
  // t31 cannot start before 100 and lasts 40, but T must end by 130.
  ASSERT_EQ(r.core.size(), 2U) << r.explanation;
  EXPECT_EQ(r.core[0], "t31 cannot start before 100 (r3's bid)");
  EXPECT_EQ(r.core[1], "T ends by 130 (its deadline)");
}

TEST(Schedule, RejectsAwardsThatAreNotACut) {
  const Fig3 f;
  const ScheduleResult twice =
      schedule_awards(f.ix, {{f.node("T1"), f.bid("r1", "T1")}, {f.node("t11"), f.bid("r1", "t11")}});
  EXPECT_EQ(twice.status, ScheduleResult::Status::InvalidCut);
  EXPECT_EQ(twice.explanation, "t11 is below the awarded T1");
  const ScheduleResult uncovered = schedule_awards(f.ix, {{f.node("T1"), f.bid("r1", "T1")}});
  EXPECT_EQ(uncovered.status, ScheduleResult::Status::InvalidCut);
  EXPECT_EQ(uncovered.explanation, "T2 (a child of AND node T) is uncovered");
}

}  // namespace
}  // namespace coba::model
