// Random schedules: built to satisfy their constraints, they pass; with one
// award shifted, the checker agrees with a brute-force oracle written from the
// textbook definitions (and so catches every constraint the shift breaks).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "coba/temporal/relation.hpp"
#include "coba/verify/check.hpp"
#include "fixtures.hpp"
#include "naive.hpp"

namespace coba::verify {
namespace {

using namespace coba::verify::testing;
using temporal::kIntervalInterval;
using temporal::kIntervalPoint;
using temporal::Relation;

/// One random round: a root AND "R" over leaves L0..L(n-1), leaf k won by
/// robot rk on its bid, integer starts and durations. Every constraint's
/// relation set contains the relation the generated schedule has, plus
/// random others.
struct Scenario {
  model::Instance instance;
  model::Allocation allocation;
  std::vector<int> start, duration, earliest;
};

Relation with_random_others(int actual, int count) {
  Relation r = Relation::basic(actual);
  for (int b = 0; b < count; ++b) {
    if (*rc::gen::inRange(0, 4) == 0) r |= Relation::basic(b);
  }
  return r;
}

int bit_of(temporal::SortPair pair, const std::string& name) { return *temporal::parse_basic(pair, name); }

Scenario generate() {
  Scenario s;
  const int n = *rc::gen::inRange(2, 6);
  model::Instance& in = s.instance;
  in.name = "random";
  in.types.push_back({"T", 1.0, 1.0});
  in.robots.push_back({"ra", "T", {}, 1.0, "N1"});
  in.auction.auctioneer = "ra";
  model::TaskNode root;
  root.id = "R";
  root.kind = model::NodeKind::And;
  for (int k = 0; k < n; ++k) {
    const std::string id = "L" + std::to_string(k);
    const std::string robot = "r" + std::to_string(k);
    s.start.push_back(*rc::gen::inRange(0, 30));
    s.duration.push_back(*rc::gen::inRange(1, 10));
    s.earliest.push_back(*rc::gen::inRange(0, s.start.back() + 1));
    in.robots.push_back({robot, "T", {}, 1.0, "N1"});
    model::TaskNode leaf;
    leaf.id = id;
    leaf.duration = s.duration.back();
    leaf.capable_types = {"T"};
    const int end = s.start.back() + s.duration.back();
    if (*rc::gen::inRange(0, 2) == 0) {
      leaf.window = {s.start.back() - *rc::gen::inRange(0, 4), end + *rc::gen::inRange(0, 4)};
    }
    in.tree.nodes.push_back(leaf);
    root.children.push_back(id);
    in.bids.push_back(
        {robot, id, 1.0, static_cast<double>(s.duration.back()), static_cast<double>(s.earliest.back()), ""});
    s.allocation.awards.push_back(direct(id, robot, s.start.back()));
  }
  // Allen constraints between random pairs.
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (*rc::gen::inRange(0, 3) != 0) continue;
      const std::string actual =
          naive_allen(s.start[i], s.start[i] + s.duration[i], s.start[j], s.start[j] + s.duration[j]);
      root.interval_constraints.push_back(
          {root.children[i], root.children[j], with_random_others(bit_of(kIntervalInterval, actual), 13)});
    }
  }
  // Absolute-time constraints.
  for (int k = 0; k < n; ++k) {
    if (*rc::gen::inRange(0, 3) != 0) continue;
    const int t = *rc::gen::inRange(0, 40);
    const std::string actual = naive_interval_point(s.start[k], s.start[k] + s.duration[k], t);
    root.point_constraints.push_back({root.children[k], std::nullopt, static_cast<double>(t),
                                      with_random_others(bit_of(kIntervalPoint, actual), 5)});
  }
  // A free milestone, at some half-integer time of the root's hull.
  int lo = s.start[0], hi = s.start[0] + s.duration[0];
  for (int k = 0; k < n; ++k) {
    lo = std::min(lo, s.start[k]);
    hi = std::max(hi, s.start[k] + s.duration[k]);
  }
  if (*rc::gen::inRange(0, 2) == 0) {
    root.milestones.push_back({"m", std::nullopt});
    const double m = *rc::gen::inRange(2 * lo, 2 * hi + 1) / 2.0;
    for (int k = 0; k < n; ++k) {
      if (*rc::gen::inRange(0, 2) != 0) continue;
      const std::string actual = naive_interval_point(s.start[k], s.start[k] + s.duration[k], m);
      root.point_constraints.push_back(
          {root.children[k], std::string("m"), std::nullopt, with_random_others(bit_of(kIntervalPoint, actual), 5)});
    }
  }
  if (*rc::gen::inRange(0, 2) == 0) root.window = {lo - *rc::gen::inRange(0, 3), hi + *rc::gen::inRange(0, 3)};
  in.tree.root = "R";
  in.tree.nodes.insert(in.tree.nodes.begin(), root);
  in.subnetworks = {"N1"};
  const auto robots = static_cast<Eigen::Index>(in.robots.size());
  in.acquaintance = Eigen::MatrixXd::Identity(robots, robots);
  return s;
}

/// Whether the schedule `starts` keeps every rule the scenario can break,
/// from the definitions: integer endpoints, so the tolerance plays no part,
/// and a free milestone's pieces are integers and the open gaps between
/// them, so integers and half-integers decide it.
bool oracle_valid(const Scenario& s, const std::vector<int>& starts) {
  const model::TaskNode& root = s.instance.tree.nodes.front();
  const int n = static_cast<int>(starts.size());
  auto index = [&](const std::string& id) { return std::stoi(id.substr(1)); };
  auto end = [&](int k) { return starts[k] + s.duration[k]; };
  int lo = starts[0], hi = end(0);
  for (int k = 0; k < n; ++k) {
    if (starts[k] < s.earliest[k]) return false;
    const model::Window& w = s.instance.tree.nodes[k + 1].window;
    if (w.release && starts[k] < *w.release) return false;
    if (w.deadline && end(k) > *w.deadline) return false;
    lo = std::min(lo, starts[k]);
    hi = std::max(hi, end(k));
  }
  if (root.window.release && lo < *root.window.release) return false;
  if (root.window.deadline && hi > *root.window.deadline) return false;
  for (const model::IntervalConstraint& c : root.interval_constraints) {
    const int i = index(c.first), j = index(c.second);
    if (!c.relation.has(bit_of(kIntervalInterval, naive_allen(starts[i], end(i), starts[j], end(j))))) return false;
  }
  for (const model::PointConstraint& c : root.point_constraints) {
    const int k = index(c.node);
    if (c.time && !c.relation.has(bit_of(kIntervalPoint, naive_interval_point(starts[k], end(k), *c.time))))
      return false;
  }
  if (root.milestones.empty()) return true;
  for (int twice = 2 * lo; twice <= 2 * hi; ++twice) {
    const double p = twice / 2.0;
    bool fits = true;
    for (const model::PointConstraint& c : root.point_constraints) {
      if (!c.milestone) continue;
      const int k = index(c.node);
      fits = fits && c.relation.has(bit_of(kIntervalPoint, naive_interval_point(starts[k], end(k), p)));
    }
    if (fits) return true;
  }
  return false;
}

RC_GTEST_PROP(VerifyProperty, SchedulesBuiltToSatisfyTheConstraintsPass, ()) {
  const Scenario s = generate();
  RC_ASSERT(model::validate(s.instance).empty());
  RC_ASSERT(oracle_valid(s, s.start));
  const Report r = check_allocation(s.instance, s.allocation);
  RC_ASSERT(r.valid());
  RC_ASSERT(r.intervals.size() == s.start.size() + 1);
  RC_ASSERT(r.milestones.size() == s.instance.tree.nodes.front().milestones.size());
}

RC_GTEST_PROP(VerifyProperty, ShiftingOneAwardIsCaughtExactlyWhenItBreaksARule, ()) {
  Scenario s = generate();
  const auto k = static_cast<std::size_t>(*rc::gen::inRange<int>(0, static_cast<int>(s.start.size())));
  const int shift = *rc::gen::suchThat(rc::gen::inRange(-15, 16), [](int x) { return x != 0; });
  std::vector<int> starts = s.start;
  starts[k] += shift;
  s.allocation.awards[k].start = starts[k];
  const bool expected = oracle_valid(s, starts);
  RC_CLASSIFY(expected, "still valid");
  RC_CLASSIFY(!expected, "broken");
  const Report r = check_allocation(s.instance, s.allocation);
  RC_ASSERT(r.valid() == expected);
  // A broken schedule is reported with a rule the shift can break.
  for (const Violation& v : r.violations) {
    RC_ASSERT(v.rule == rule::kAllen || v.rule == rule::kIntervalPoint || v.rule == rule::kWindow ||
              v.rule == rule::kEarlyStart);
  }
}

}  // namespace
}  // namespace coba::verify
