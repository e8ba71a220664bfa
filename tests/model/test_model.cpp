// model/: the formats round-trip, the cost model follows eqs. 1-2, indices
// resolve, and the static check of a task tree agrees with brute force.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../temporal/oracle.hpp"
#include "coba/model/cost_model.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/tree_network.hpp"
#include "coba/proofs/qcn_checker.hpp"

namespace coba::model {
namespace {

std::string example(const std::string& name) { return std::string(COBA_SOURCE_DIR) + "/data/examples/" + name; }

std::string dump(const Instance& inst) {
  std::ostringstream out;
  write_instance(out, inst);
  return out.str();
}

TEST(ModelFormats, BundledExamplesLoadAndValidate) {
  for (const char* name : {"fig3/instance.json", "disaster/instance.json", "impossible/instance.json"}) {
    const LoadResult r = load_instance(example(name));
    ASSERT_TRUE(r.error.message.empty()) << r.error.describe();
    for (const Problem& p : r.problems) ADD_FAILURE() << name << ": " << p.describe();
  }
}

TEST(ModelFormats, InstanceRoundTripsExactly) {
  for (const char* name : {"fig3/instance.json", "disaster/instance.json"}) {
    const LoadResult r = load_instance(example(name));
    ASSERT_TRUE(r.ok());
    const std::string first = dump(r.instance);
    const LoadResult again = load_instance_text(first, "round-trip");
    ASSERT_TRUE(again.ok()) << again.error.describe();
    EXPECT_FALSE(again.bids_from_model);  // the written instance lists its bids
    EXPECT_EQ(dump(again.instance), first);
  }
}

TEST(ModelFormats, AllocationRoundTrips) {
  const AllocationRead a = read_allocation_file(example("disaster/valid.json"));
  ASSERT_TRUE(a.ok()) << a.error.describe();
  ASSERT_EQ(a.allocation.awards.size(), 4U);
  EXPECT_EQ(a.allocation.awards[0].winner, WinnerKind::Reserve);
  EXPECT_EQ(a.allocation.awards[3].winner, WinnerKind::Indirect);
  EXPECT_EQ(a.allocation.awards[3].executor, "carrier1");
  std::ostringstream out;
  write_allocation(out, a.allocation);
  const AllocationRead b = parse_allocation(out.str(), "round-trip");
  ASSERT_TRUE(b.ok());
  std::ostringstream out2;
  write_allocation(out2, b.allocation);
  EXPECT_EQ(out.str(), out2.str());
  EXPECT_EQ(*b.allocation.total_cost, *a.allocation.total_cost);
}

TEST(ModelFormats, ShapeErrorsAreNotMeaningProblems) {
  // A dangling child id is well-formed: a problem, not a read error.
  const std::string text = R"({"types":[{"id":"T"}],"robots":[{"id":"a","type":"T"}],
    "tree":{"root":"x","nodes":[{"id":"x","kind":"AND","children":["t9"]}]},"auction":{"auctioneer":"a"}})";
  const LoadResult dangling = load_instance_text(text, "mem");
  EXPECT_TRUE(dangling.error.message.empty());
  ASSERT_EQ(dangling.problems.size(), 1U);
  EXPECT_EQ(dangling.problems[0].describe(), "/tree/nodes/0/children/0: unknown node id \"t9\"");
  // A number where a string belongs is a read error, with its path.
  const LoadResult wrong = load_instance_text(R"({"types":[{"id":7}]})", "mem");
  EXPECT_EQ(wrong.error.describe(), "mem: at /types/0/id: expected a string, found a number");
}

TEST(CostModel, DirectBidsFollowEquationOne) {
  const LoadResult r = load_instance(example("disaster/instance.json"));
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r.bids_from_model);
  const Instance& inst = r.instance;
  // scout (TYPE1, speed 3) at (200, 260) on find (250, 250), duration 20, work factor 1.
  const double travel = std::hypot(50.0, 10.0) / 3.0;
  bool seen = false;
  for (const Bid& b : inst.bids) {
    if (b.robot == "scout" && b.node == "find") {
      seen = true;
      EXPECT_DOUBLE_EQ(b.cost, travel + 20.0);
      EXPECT_DOUBLE_EQ(b.duration, 20.0);
      EXPECT_DOUBLE_EQ(b.earliest_start, travel);
      EXPECT_FALSE(b.indirect());
    }
    // Nobody outside the auction's sub-network bids, and the auctioneer does not.
    EXPECT_NE(b.robot, "finder");
    EXPECT_NE(b.robot, "carrier1");
    EXPECT_NE(b.robot, "cleaner4");
  }
  EXPECT_TRUE(seen);
  // The auctioneer's reserve: its own direct cost, on the leaves its type can do.
  ASSERT_EQ(inst.auction.reserves.size(), 1U);
  EXPECT_EQ(inst.auction.reserves[0].node, "find");
  EXPECT_DOUBLE_EQ(inst.auction.reserves[0].cost, std::hypot(10.0, 10.0) / 3.0 + 20.0);
}

TEST(CostModel, IndirectBidsFollowEquationTwo) {
  const LoadResult r = load_instance(example("disaster/instance.json"));
  ASSERT_TRUE(r.ok());
  // cleaner1 (TYPE2, speed 2, at (260, 200)) cannot transport; its acquaintance
  // carrier1 (TYPE3, speed 1.5, work factor 1.2, at (80, 380)) can, a = 0.9.
  const double relay = std::hypot(180.0, 180.0) / 2.0;
  const double executor_travel = std::hypot(170.0, 130.0) / 1.5;
  const double execute = 50.0 * 1.2;
  bool seen = false;
  for (const Bid& b : r.instance.bids) {
    if (b.robot == "cleaner1" && b.node == "transport") {
      seen = true;
      EXPECT_EQ(b.executor, "carrier1");
      EXPECT_NEAR(b.cost, (executor_travel + execute + relay) / (0.9 * 0.9), 1e-9);
      EXPECT_DOUBLE_EQ(b.duration, execute);
      EXPECT_NEAR(b.earliest_start, relay + executor_travel, 1e-9);
    }
    // Only robots that cannot bid directly bid indirectly.
    if (b.indirect()) {
      EXPECT_TRUE(b.node == "transport" || b.node == "bulldoze") << b.robot << " " << b.node;
    }
  }
  EXPECT_TRUE(seen);
}

TEST(CostModel, InnerBidsExecuteASolutionSubtreeSerially) {
  LoadResult r = load_instance(example("disaster/instance.json"));
  ASSERT_TRUE(r.ok());
  CostModelOptions options;
  options.inner_bids = true;
  options.indirect_bids = false;
  const std::vector<Bid> bids = model_bids(r.instance, options);
  // cleaner3 (TYPE2, speed 2, at (280, 230)) can sweep alone: garbage then obstacles.
  const double to_garbage = std::hypot(25.0, 15.0) / 2.0;
  const double between = std::hypot(10.0, 10.0) / 2.0;
  bool seen = false;
  for (const Bid& b : bids) {
    if (b.robot == "cleaner3" && b.node == "sweep") {
      seen = true;
      EXPECT_NEAR(b.cost, to_garbage + 30.0 + between + 40.0, 1e-9);
      EXPECT_NEAR(b.duration, 30.0 + between + 40.0, 1e-9);
    }
    EXPECT_NE(b.node, "site");  // no TYPE2 or TYPE1 robot can do every leaf of the site
  }
  EXPECT_TRUE(seen);
}

TEST(Indexed, DropsIndirectBidsOfExecutorsWhoBidDirectly) {
  LoadResult r = load_instance(example("fig3/instance.json"));
  ASSERT_TRUE(r.ok());
  Instance inst = r.instance;
  // r5 joins the auction's sub-network and bids on t31 itself: r2's indirect
  // bid on its behalf is now invalid (SPEC §3).
  for (Robot& robot : inst.robots) {
    if (robot.id == "r5") robot.subnetwork = "N1";
  }
  inst.bids.push_back({"r5", "t31", 120.0, 40.0, 90.0, {}});
  ASSERT_TRUE(validate(inst).empty());
  const IndexedInstance ix = index_instance(inst);
  for (const IndexedBid& b : ix.bids) {
    const bool dropped = b.executor == ix.ids.robot.at("r5") && b.node == ix.ids.node.at("t31");
    EXPECT_EQ(b.valid, !dropped);
  }
  EXPECT_EQ(ix.nodes[static_cast<std::size_t>(ix.ids.node.at("t31"))].parent, ix.ids.node.at("T3"));
  EXPECT_EQ(ix.preorder.front(), ix.root);
}

TEST(TreeCheck, ConsistentTreeNamesItsChoice) {
  const LoadResult r = load_instance(example("fig3/instance.json"));
  ASSERT_TRUE(r.ok());
  const TreeCheck check = check_tree(index_instance(r.instance));
  EXPECT_EQ(check.status, temporal::SolveStatus::Consistent);
  ASSERT_EQ(check.choice.size(), 1U);
  EXPECT_EQ(check.choice[0].first, "T3");
}

TEST(TreeCheck, InconsistentTreeGivesMinimalCoreAndCheckedProof) {
  const LoadResult r = load_instance(example("impossible/instance.json"));
  ASSERT_TRUE(r.ok());
  std::stringstream proof;
  const TreeCheck check = check_tree(index_instance(r.instance), {}, &proof);
  ASSERT_EQ(check.status, temporal::SolveStatus::Inconsistent);
  ASSERT_EQ(check.refutations.size(), 1U);  // refuted before any OR choice
  EXPECT_EQ(check.refutations[0].explanation,
            "t3 before t5, t5 before t7 and t7 before or meets t3 cannot all hold");
  const proofs::CheckReport report = proofs::check_proof_stream(proof, "proof");
  ASSERT_TRUE(report.readable) << report.error;
  ASSERT_EQ(report.proofs.size(), 1U);
  EXPECT_TRUE(report.proofs[0].valid) << report.proofs[0].error;
  EXPECT_EQ(report.proofs[0].claim, "unsat");
}

Instance two_branch_tree(temporal::Relation first_branch, temporal::Relation second_branch) {
  // root AND(a, o) with o OR(x, y); a's relation to o is fixed by which branch:
  // x and y carry windows that force their order against a.
  Instance inst;
  inst.name = "branches";
  inst.types = {{"T", 1.0, 1.0}};
  inst.subnetworks = {"N1"};
  inst.robots = {{"a0", "T", {}, 1.0, "N1"}};
  inst.acquaintance = Eigen::MatrixXd::Identity(1, 1);
  inst.auction.auctioneer = "a0";
  TaskNode root{"root", NodeKind::And, {"a", "o"}, {}, {}, {}, 1.0, {}, {}, {}};
  root.interval_constraints.push_back({"a", "o", temporal::Relation::basic(temporal::allen::kBefore)});
  TaskNode a{"a", NodeKind::Leaf, {}, {}, {}, {"T"}, 1.0, {}, {}, {}};
  a.window = {10.0, 20.0};
  TaskNode o{"o", NodeKind::Or, {"x", "y"}, {}, {}, {}, 1.0, {}, {}, {}};
  TaskNode x{"x", NodeKind::Leaf, {}, {}, {}, {"T"}, 1.0, {}, {}, {}};
  TaskNode y{"y", NodeKind::Leaf, {}, {}, {}, {"T"}, 1.0, {}, {}, {}};
  // The window's release/deadline as point constraints would need an AND
  // parent; windows express the same here.
  x.window = first_branch.has(0) ? Window{std::nullopt, 5.0} : Window{30.0, std::nullopt};
  y.window = second_branch.has(0) ? Window{std::nullopt, 5.0} : Window{30.0, std::nullopt};
  inst.tree = {"root", {root, a, o, x, y}};
  return inst;
}

TEST(TreeCheck, SearchesOrBranches) {
  // Bit 0 set: that branch must end by 5, before a starts: a before o fails.
  const temporal::Relation early = temporal::Relation::basic(0), late{};
  {
    const Instance inst = two_branch_tree(early, late);
    ASSERT_TRUE(validate(inst).empty());
    const TreeCheck check = check_tree(index_instance(inst));
    ASSERT_EQ(check.status, temporal::SolveStatus::Consistent);
    ASSERT_EQ(check.choice.size(), 1U);
    EXPECT_EQ(check.choice[0], std::make_pair(std::string("o"), std::string("y")));
    EXPECT_EQ(check.stats.refuted, 1U);
  }
  {
    const Instance inst = two_branch_tree(early, early);
    std::stringstream proof;
    const TreeCheck check = check_tree(index_instance(inst), {}, &proof);
    ASSERT_EQ(check.status, temporal::SolveStatus::Inconsistent);
    ASSERT_EQ(check.refutations.size(), 2U);
    EXPECT_EQ(check.refutations[0].explanation,
              "with o -> x: a before o, a starts at or after 10 (its release), x is the chosen branch of o (implied) "
              "and x ends by 5 (its deadline) cannot all hold");
    const proofs::CheckReport report = proofs::check_proof_stream(proof, "proof");
    ASSERT_TRUE(report.readable) << report.error;
    ASSERT_EQ(report.proofs.size(), 2U);
    for (const auto& v : report.proofs) EXPECT_TRUE(v.valid) << v.error;
  }
}

// Brute force: every complete OR choice, each decided by the endpoint oracle
// on a network built here from the tree alone (nodes, sibling constraints,
// child-in-parent), sharing nothing with compile_tree.
bool brute_force_consistent(const IndexedInstance& ix) {
  std::vector<int> or_nodes;
  for (std::size_t v = 0; v < ix.nodes.size(); ++v) {
    if (ix.nodes[v].kind == NodeKind::Or) or_nodes.push_back(static_cast<int>(v));
  }
  std::vector<std::size_t> pick(or_nodes.size(), 0);
  while (true) {
    std::vector<int> var(ix.nodes.size(), -1);
    std::vector<int> stack{ix.root};
    int n = 0;
    std::vector<std::pair<int, int>> child_parent;
    std::vector<char> or_edge;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      var[static_cast<std::size_t>(v)] = n++;
      const IndexedNode& node = ix.nodes[static_cast<std::size_t>(v)];
      if (node.kind == NodeKind::And) {
        for (const int c : node.children) {
          stack.push_back(c);
          child_parent.emplace_back(c, v);
          or_edge.push_back(0);
        }
      } else if (node.kind == NodeKind::Or) {
        const auto k = static_cast<std::size_t>(std::find(or_nodes.begin(), or_nodes.end(), v) - or_nodes.begin());
        const int c = node.children[pick[k]];
        stack.push_back(c);
        child_parent.emplace_back(c, v);
        or_edge.push_back(1);
      }
    }
    temporal::Network net = temporal::make_interval_network(n);
    using namespace temporal::allen;
    for (std::size_t e = 0; e < child_parent.size(); ++e) {
      const temporal::Relation within = or_edge[e] != 0 ? temporal::Relation::basic(kEquals)
                                                        : temporal::Relation::basic(kStarts) | temporal::Relation::basic(kDuring) |
                                                              temporal::Relation::basic(kFinishes) | temporal::Relation::basic(kEquals);
      temporal::constrain(net, var[static_cast<std::size_t>(child_parent[e].first)],
                          var[static_cast<std::size_t>(child_parent[e].second)], within);
    }
    for (std::size_t v = 0; v < ix.nodes.size(); ++v) {
      if (var[v] < 0) continue;
      for (const IndexedConstraint& c : ix.nodes[v].interval_constraints) {
        temporal::constrain(net, var[static_cast<std::size_t>(c.first)], var[static_cast<std::size_t>(c.second)], c.relation);
      }
    }
    if (temporal::testing::Oracle(net).consistent()) return true;
    std::size_t k = 0;
    while (k < pick.size()) {
      const auto fan = ix.nodes[static_cast<std::size_t>(or_nodes[k])].children.size();
      if (++pick[k] < fan) break;
      pick[k] = 0;
      ++k;
    }
    if (k == pick.size()) return false;
  }
}

RC_GTEST_PROP(TreeCheckProperty, AgreesWithBruteForceOnSmallTrees, ()) {
  // Up to 6 nodes: a root AND, inner nodes AND/OR, leaves; random sibling constraints.
  Instance inst;
  inst.name = "random";
  inst.types = {{"T", 1.0, 1.0}};
  inst.subnetworks = {"N1"};
  inst.robots = {{"a0", "T", {}, 1.0, "N1"}};
  inst.acquaintance = Eigen::MatrixXd::Identity(1, 1);
  inst.auction.auctioneer = "a0";
  const int count = *rc::gen::inRange(3, 7);
  std::vector<TaskNode> nodes(static_cast<std::size_t>(count));
  for (int v = 0; v < count; ++v) {
    nodes[static_cast<std::size_t>(v)].id = "n" + std::to_string(v);
    nodes[static_cast<std::size_t>(v)].capable_types = {"T"};
  }
  for (int v = 1; v < count; ++v) {
    const int parent = *rc::gen::inRange(0, v);
    nodes[static_cast<std::size_t>(parent)].children.push_back(nodes[static_cast<std::size_t>(v)].id);
  }
  for (int v = 0; v < count; ++v) {
    TaskNode& n = nodes[static_cast<std::size_t>(v)];
    if (n.children.empty()) {
      n.kind = NodeKind::Leaf;
      continue;
    }
    n.kind = v == 0 || *rc::gen::inRange(0, 3) > 0 ? NodeKind::And : NodeKind::Or;
    if (n.kind != NodeKind::And) continue;
    for (std::size_t i = 0; i < n.children.size(); ++i) {
      for (std::size_t j = i + 1; j < n.children.size(); ++j) {
        if (*rc::gen::inRange(0, 3) == 0) continue;
        const auto bits = *rc::gen::inRange<int>(1, 1 << 13);
        n.interval_constraints.push_back({n.children[i], n.children[j], {static_cast<std::uint16_t>(bits)}});
      }
    }
  }
  inst.tree = {"n0", nodes};
  RC_ASSERT(validate(inst).empty());
  const IndexedInstance ix = index_instance(inst);
  std::stringstream proof;
  const TreeCheck check = check_tree(ix, {}, &proof);
  RC_ASSERT(check.status != temporal::SolveStatus::Unknown);
  const bool expected = brute_force_consistent(ix);
  RC_ASSERT((check.status == temporal::SolveStatus::Consistent) == expected);
  if (!expected) {
    const proofs::CheckReport report = proofs::check_proof_stream(proof, "proof");
    RC_ASSERT(report.readable);
    for (const auto& v : report.proofs) RC_ASSERT(v.valid);
  }
}

GenerateOptions random_options() {
  GenerateOptions o;
  o.seed = *rc::gen::arbitrary<std::uint64_t>();
  o.robots = *rc::gen::inRange(1, 9);
  o.types = *rc::gen::inRange(1, 4);
  o.subnetworks = *rc::gen::inRange(1, std::min(3, o.robots) + 1);
  o.depth = *rc::gen::inRange(0, 4);
  o.min_branching = *rc::gen::inRange(1, 3);
  o.max_branching = o.min_branching + *rc::gen::inRange(0, 3);
  o.max_nodes = *rc::gen::inRange(1, 40);
  o.or_share = *rc::gen::inRange(0, 11) / 10.0;
  o.constraint_density = *rc::gen::inRange(0, 11) / 10.0;
  o.tightness = *rc::gen::inRange(0, 11) / 10.0;
  o.point_constraint_share = *rc::gen::inRange(0, 11) / 10.0;
  o.window_share = *rc::gen::inRange(0, 11) / 10.0;
  o.acquaintance_density = *rc::gen::inRange(0, 11) / 10.0;
  o.inner_bid_share = *rc::gen::inRange(0, 11) / 10.0;
  return o;
}

RC_GTEST_PROP(Generate, InstancesAreValidDeterministicAndPlantedConsistent, ()) {
  const GenerateOptions o = random_options();
  RC_ASSERT(check_options(o).empty());
  const Instance inst = generate_instance(o);
  for (const Problem& p : validate(inst)) RC_FAIL(p.describe());
  RC_ASSERT(static_cast<int>(inst.tree.nodes.size()) <= std::max(o.max_nodes, 1));
  RC_ASSERT(dump(generate_instance(o)) == dump(inst));
  const LoadResult again = load_instance_text(dump(inst), "gen");
  RC_ASSERT(again.ok());
  RC_ASSERT(dump(again.instance) == dump(inst));
  // The hidden schedule satisfies every planted constraint, for every OR choice.
  const TreeCheck check = check_tree(index_instance(inst));
  RC_ASSERT(check.status == temporal::SolveStatus::Consistent);
}

TEST(Generate, DefaultsAreSmall) {
  const Instance inst = generate_instance({});
  EXPECT_LE(inst.tree.nodes.size(), 25U);
  EXPECT_EQ(inst.robots.size(), 5U);
  EXPECT_FALSE(inst.bids.empty());
  EXPECT_TRUE(validate(inst).empty());
}

TEST(Generate, SizesBeyondTheLimitsAreRefusedBeforeAllocating) {
  // `coba gap --robots 1000000` once ended in std::bad_alloc (the acquaintance matrix).
  GenerateOptions o;
  o.robots = 1000000;
  EXPECT_EQ(check_options(o), "robots must be in [1, 1000] (the generator's limit), found 1000000");
  o = {};
  o.types = kMaxGeneratedTypes + 1;
  EXPECT_EQ(check_options(o), "types must be in [1, 1000] (the generator's limit), found 1001");
  o = {};
  o.max_nodes = 20000;
  EXPECT_EQ(check_options(o), "max nodes must be in [1, 10000] (the generator's limit), found 20000");
  o = {};
  o.depth = 1000;
  EXPECT_EQ(check_options(o), "depth must be in [0, 100] (the generator's limit), found 1000");
  o = {};
  o.max_branching = 2000000000;
  EXPECT_EQ(check_options(o), "max branching must be in [1, 100] (the generator's limit), found 2000000000");
  o = {};
  o.robots = 1000;
  o.max_nodes = 101;
  EXPECT_EQ(check_options(o), "robots × max nodes must be at most 100000 (the generator's limit), found 1000 × 101");
  o = {};
  o.robots = 0;
  EXPECT_EQ(check_options(o), "robots must be in [1, 1000], found 0");
  // At the limits it is accepted.
  o = {};
  o.robots = kMaxGeneratedRobots;
  o.types = kMaxGeneratedTypes;
  o.max_nodes = 100;
  o.depth = kMaxGeneratedDepth;
  o.max_branching = kMaxGeneratedBranching;
  EXPECT_EQ(check_options(o), "");
  o.robots = 10;
  o.max_nodes = kMaxGeneratedNodes;
  EXPECT_EQ(check_options(o), "");
}

}  // namespace
}  // namespace coba::model
