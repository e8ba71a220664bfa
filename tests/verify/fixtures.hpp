// Instances and allocations for the checker's tests, built as structs (not
// read from files: these tests do not depend on the reader).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/instance.hpp"
#include "coba/model/validate.hpp"
#include "coba/temporal/relation.hpp"
#include "coba/verify/check.hpp"

namespace coba::verify::testing {

inline temporal::Relation relation(temporal::SortPair pair, std::initializer_list<const char*> names) {
  temporal::Relation r;
  for (const char* n : names) {
    const std::optional<int> b = temporal::parse_basic(pair, n);
    EXPECT_TRUE(b.has_value()) << n;
    if (b) r |= temporal::Relation::basic(*b);
  }
  return r;
}

/// Builds an Instance member by member; build() fills the acquaintance matrix
/// and the sub-network list and requires the result to validate.
struct InstanceBuilder {
  model::Instance in;
  std::vector<std::tuple<std::string, std::string, double>> degrees;

  InstanceBuilder& type(const std::string& id, double speed = 1.0) {
    in.types.push_back({id, speed, 1.0});
    return *this;
  }
  InstanceBuilder& robot(const std::string& id, const std::string& type, const std::string& subnetwork = "N1",
                         model::Point2 position = {}, double speed = 1.0) {
    in.robots.push_back({id, type, position, speed, subnetwork});
    return *this;
  }
  InstanceBuilder& acquaintance(const std::string& robot, const std::string& other, double degree) {
    degrees.emplace_back(robot, other, degree);
    return *this;
  }
  model::TaskNode& add_node(const std::string& id, model::NodeKind kind) {
    model::TaskNode n;
    n.id = id;
    n.kind = kind;
    in.tree.nodes.push_back(n);
    if (in.tree.root.empty()) in.tree.root = id;
    return in.tree.nodes.back();
  }
  model::TaskNode& find(const std::string& id) {
    for (model::TaskNode& n : in.tree.nodes) {
      if (n.id == id) return n;
    }
    ADD_FAILURE() << "no node " << id;
    return in.tree.nodes.front();
  }
  InstanceBuilder& inner(const std::string& id, model::NodeKind kind, std::vector<std::string> children) {
    add_node(id, kind).children = std::move(children);
    return *this;
  }
  InstanceBuilder& leaf(const std::string& id, double duration, std::vector<std::string> capable,
                        model::Point2 location = {}) {
    model::TaskNode& n = add_node(id, model::NodeKind::Leaf);
    n.duration = duration;
    n.capable_types = std::move(capable);
    n.location = location;
    return *this;
  }
  InstanceBuilder& window(const std::string& node, std::optional<double> release, std::optional<double> deadline) {
    find(node).window = {release, deadline};
    return *this;
  }
  InstanceBuilder& milestone(const std::string& owner, const std::string& id, std::optional<double> at = std::nullopt) {
    find(owner).milestones.push_back({id, at});
    return *this;
  }
  InstanceBuilder& allen(const std::string& owner, const std::string& first, const std::string& second,
                         std::initializer_list<const char*> names) {
    find(owner).interval_constraints.push_back({first, second, relation(temporal::kIntervalInterval, names)});
    return *this;
  }
  InstanceBuilder& point_milestone(const std::string& owner, const std::string& node, const std::string& milestone,
                                   std::initializer_list<const char*> names) {
    find(owner).point_constraints.push_back({node, milestone, std::nullopt, relation(temporal::kIntervalPoint, names)});
    return *this;
  }
  InstanceBuilder& point_time(const std::string& owner, const std::string& node, double time,
                              std::initializer_list<const char*> names) {
    find(owner).point_constraints.push_back({node, std::nullopt, time, relation(temporal::kIntervalPoint, names)});
    return *this;
  }
  InstanceBuilder& bid(const std::string& robot, const std::string& node, double cost, double duration,
                       double earliest_start = 0.0, const std::string& executor = "") {
    in.bids.push_back({robot, node, cost, duration, earliest_start, executor});
    return *this;
  }
  InstanceBuilder& reserve(const std::string& node, double cost, double duration, double earliest_start = 0.0) {
    in.auction.reserves.push_back({node, cost, duration, earliest_start});
    return *this;
  }
  InstanceBuilder& auctioneer(const std::string& id) {
    in.auction.auctioneer = id;
    return *this;
  }

  model::Instance build() {
    for (const model::Robot& r : in.robots) {
      if (std::find(in.subnetworks.begin(), in.subnetworks.end(), r.subnetwork) == in.subnetworks.end()) {
        in.subnetworks.push_back(r.subnetwork);
      }
    }
    const auto n = static_cast<Eigen::Index>(in.robots.size());
    in.acquaintance = Eigen::MatrixXd::Identity(n, n);
    for (const auto& [a, b, degree] : degrees) {
      Eigen::Index i = -1, j = -1;
      for (Eigen::Index k = 0; k < n; ++k) {
        if (in.robots[static_cast<std::size_t>(k)].id == a) i = k;
        if (in.robots[static_cast<std::size_t>(k)].id == b) j = k;
      }
      EXPECT_TRUE(i >= 0 && j >= 0) << a << " " << b;
      if (i >= 0 && j >= 0) in.acquaintance(i, j) = degree;
    }
    for (const model::Problem& p : model::validate(in))
      ADD_FAILURE() << "test instance does not validate: " << p.describe();
    return in;
  }
};

/// The instance of tests/data/verify/relay.instance.json, as structs:
///   T AND [A, B, C, O], window [0, 100]; A {< m} B; A {< fi} handover (free);
///   C {> si} handover; O {si di} check (fixed at 30); C {<} time 60.
///   B window [5, 40]. O OR [D, E]; E AND [E1, E2], E1 {<} E2.
inline model::Instance relay_instance() {
  InstanceBuilder b;
  b.in.name = "relay handover";
  b.type("TYPE1", 1.0).type("TYPE2", 2.0);
  b.robot("r0", "TYPE1", "N1", {0, 0})
      .robot("r1", "TYPE1", "N1", {10, 0}, 1.0)
      .robot("r2", "TYPE2", "N1", {20, 0}, 2.0)
      .robot("r3", "TYPE1", "N1", {30, 0})
      .robot("r4", "TYPE1", "N1", {40, 0})
      .robot("r5", "TYPE2", "N2", {50, 0}, 2.0)
      .robot("r6", "TYPE2", "N1", {60, 0}, 2.0)
      .robot("r7", "TYPE2", "N2", {70, 0}, 2.0)
      .robot("r8", "TYPE2", "N1", {80, 0}, 2.0);
  b.acquaintance("r2", "r7", 0.8).acquaintance("r2", "r6", 0.5).acquaintance("r2", "r5", 0.0);
  b.inner("T", model::NodeKind::And, {"A", "B", "C", "O"})
      .leaf("A", 10, {"TYPE1"}, {10, 10})
      .leaf("B", 5, {"TYPE1"}, {0, 10})
      .leaf("C", 8, {"TYPE2"}, {40, 10})
      .inner("O", model::NodeKind::Or, {"D", "E"})
      .leaf("D", 5, {"TYPE1"}, {30, 10})
      .inner("E", model::NodeKind::And, {"E1", "E2"})
      .leaf("E1", 4, {"TYPE1"}, {0, 20})
      .leaf("E2", 4, {"TYPE1"}, {0, 30});
  b.window("T", 0, 100).window("B", 5, 40);
  b.milestone("T", "handover").milestone("T", "check", 30);
  b.allen("T", "A", "B", {"<", "m"}).allen("E", "E1", "E2", {"<"});
  b.point_milestone("T", "A", "handover", {"<", "fi"})
      .point_milestone("T", "C", "handover", {">", "si"})
      .point_milestone("T", "O", "check", {"si", "di"})
      .point_time("T", "C", 60, {"<"});
  b.bid("r1", "A", 10, 10, 0)
      .bid("r3", "A", 12, 10, 2)
      .bid("r8", "A", 9, 10, 0)
      .bid("r2", "C", 20, 8, 5, "r7")
      .bid("r2", "C", 22, 8, 5, "r6")
      .bid("r2", "C", 18, 8, 5, "r5")
      .bid("r6", "C", 25, 8, 3)
      .bid("r3", "D", 5, 5, 25)
      .bid("r4", "E", 30, 20, 0);
  b.auctioneer("r0").reserve("B", 15, 5).reserve("C", 40, 8).reserve("E1", 8, 4).reserve("E2", 8, 4);
  return b.build();
}

inline model::Award direct(const std::string& node, const std::string& robot, double start) {
  model::Award a;
  a.node = node;
  a.robot = robot;
  a.start = start;
  return a;
}
inline model::Award indirect(const std::string& node, const std::string& relay, const std::string& executor,
                             double start) {
  model::Award a = direct(node, relay, start);
  a.winner = model::WinnerKind::Indirect;
  a.executor = executor;
  return a;
}
inline model::Award reserve(const std::string& node, double start) {
  model::Award a;
  a.node = node;
  a.winner = model::WinnerKind::Reserve;
  a.start = start;
  return a;
}

/// tests/data/verify/relay.valid.json without the reported numbers:
/// A r1 [0, 10], B reserve [10, 15], C r2 for r7 [20, 28], D r3 [30, 35]; cost 50.
inline model::Allocation relay_valid() {
  model::Allocation a;
  a.awards = {direct("A", "r1", 0), reserve("B", 10), indirect("C", "r2", "r7", 20), direct("D", "r3", 30)};
  return a;
}

/// The award on `node` (the first).
inline model::Award& award(model::Allocation& a, const std::string& node) {
  for (model::Award& w : a.awards) {
    if (w.node == node) return w;
  }
  ADD_FAILURE() << "no award on " << node;
  return a.awards.front();
}

inline void remove_award(model::Allocation& a, const std::string& node) {
  std::erase_if(a.awards, [&](const model::Award& w) { return w.node == node; });
}

/// The rule names of a report, in order.
inline std::vector<std::string> rules(const Report& r) {
  std::vector<std::string> out;
  for (const Violation& v : r.violations) out.push_back(v.rule);
  return out;
}

inline std::string all_text(const Report& r) {
  std::string out;
  for (const Violation& v : r.violations) out += v.describe() + "\n";
  return out;
}

/// The violations of one rule.
inline std::vector<Violation> of_rule(const Report& r, std::string_view rule) {
  std::vector<Violation> out;
  for (const Violation& v : r.violations) {
    if (v.rule == rule) out.push_back(v);
  }
  return out;
}

}  // namespace coba::verify::testing
