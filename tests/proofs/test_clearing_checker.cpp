// proofs/clearing_checker: the certificates that solver/ writes pass; every kind of
// corruption is rejected with the line at fault; random single-line corruptions are
// rejected unless harmless; `coba proof check` exits 0 / 1 / 2.
//
// The solver is used here only to produce certificates (coba::proofs does not link it).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>
#include <sys/wait.h>

#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/validate.hpp"
#include "coba/proofs/clearing_checker.hpp"
#include "coba/solver/branch_and_bound.hpp"
#include "coba/solver/certificate.hpp"
#include "common/run_command.hpp"

namespace coba::proofs {
namespace {

constexpr double kTol = 1e-6;

model::Instance example(const std::string& name) {
  const model::LoadResult loaded =
      model::load_instance(std::string(COBA_SOURCE_DIR) + "/data/examples/" + name + "/instance.json");
  EXPECT_TRUE(loaded.ok()) << name;
  return loaded.instance;
}

struct Certified {
  solver::ClearingResult result;
  std::string text;
  double root_bound = 0.0;
};

Certified certify(const model::Instance& inst) {
  const model::IndexedInstance ix = model::index_instance(inst);
  solver::CertificateWriter writer(ix);
  solver::ClearingOptions options;
  options.tolerance = kTol;
  solver::BranchAndBoundStats stats;
  Certified c;
  c.result = solver::solve_branch_and_bound(ix, options, &stats, &writer);
  std::ostringstream out;
  EXPECT_TRUE(writer.write(out, c.result, kTol));
  c.text = out.str();
  c.root_bound = stats.root_bound;
  return c;
}

ClearingCheckReport check(const std::string& text, const model::Instance& inst, double epsilon = 1e-6) {
  std::istringstream in(text);
  return check_clearing_certificate(in, "test.cert", inst, epsilon);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + '\n';
  return out;
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

/// Shortest text that reads back as v (17 significant digits).
std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

std::string head(const std::string& line) {
  const std::vector<std::string> t = tokens(line);
  return t.empty() ? std::string() : t[0];
}

std::string retoken(const std::vector<std::string>& t) {
  std::string out;
  for (const std::string& s : t) out += (out.empty() ? "" : " ") + s;
  return out;
}

/// The search tree of a certificate, as the tests need it (lines are indices into the
/// certificate's lines).
struct TreeView {
  struct Node {
    std::uint64_t id = 0;
    std::string parent;
    std::size_t line = 0;
    std::size_t closure_line = 0;
    std::vector<std::string> decision;  // tokens from the 4th on
    std::string closure;                // branch / bound / complete
    std::vector<std::uint64_t> children;
  };
  std::map<std::uint64_t, Node> nodes;

  explicit TreeView(const std::vector<std::string>& lines) {
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::vector<std::string> t = tokens(lines[k]);
      if (t.empty()) continue;
      if (t[0] == "n") {
        Node n;
        n.id = std::stoull(t[1]);
        n.parent = t[2];
        n.line = k;
        n.decision.assign(t.begin() + 3, t.end());
        nodes[n.id] = n;
        if (n.parent != "-") nodes[std::stoull(n.parent)].children.push_back(n.id);
      } else if (t[0] == "branch" || t[0] == "bound" || t[0] == "complete") {
        Node& n = nodes[std::stoull(t[1])];
        n.closure = t[0];
        n.closure_line = k;
      }
    }
  }

  /// The lines of the subtree of `id` (node lines and closures).
  [[nodiscard]] std::set<std::size_t> subtree_lines(std::uint64_t id) const {
    std::set<std::size_t> out;
    std::vector<std::uint64_t> stack{id};
    while (!stack.empty()) {
      const Node& n = nodes.at(stack.back());
      stack.pop_back();
      out.insert(n.line);
      out.insert(n.closure_line);
      for (const std::uint64_t c : n.children) stack.push_back(c);
    }
    return out;
  }

  /// The robots the awards on the path to `id` use (its own decision included).
  [[nodiscard]] std::set<std::string> used_on_path(std::uint64_t id) const {
    std::set<std::string> out;
    for (std::string at = std::to_string(id); at != "-";) {
      const Node& n = nodes.at(std::stoull(at));
      if (!n.decision.empty() && n.decision[0] == "award") {
        for (std::size_t k = 2; k < n.decision.size(); ++k) out.insert(n.decision[k]);
      }
      at = n.parent;
    }
    return out;
  }

  [[nodiscard]] std::uint64_t fresh_id() const { return nodes.empty() ? 0 : nodes.rbegin()->first + 1; }
};

std::vector<std::string> without(const std::vector<std::string>& lines, const std::set<std::size_t>& drop) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (drop.count(k) == 0) out.push_back(lines[k]);
  }
  return out;
}

/// The index of the first line satisfying `pred`, or lines.size().
template <class Pred>
std::size_t find_line(const std::vector<std::string>& lines, Pred pred) {
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (pred(tokens(lines[k]))) return k;
  }
  return lines.size();
}

/// Options of the generated instances of the sweeps, drawn from one seed.
model::GenerateOptions sweep_options(std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  model::GenerateOptions g;
  g.seed = seed;
  g.robots = pick(2, 6);
  g.types = pick(1, 3);
  g.subnetworks = pick(1, std::min(2, g.robots));
  g.depth = pick(1, 3);
  g.max_nodes = pick(3, 12);
  g.or_share = pick(0, 6) / 10.0;
  g.window_share = pick(0, 6) / 10.0;
  g.window_slack = pick(1, 6) / 10.0;
  g.constraint_density = pick(2, 9) / 10.0;
  g.tightness = pick(2, 9) / 10.0;
  g.point_constraint_share = pick(0, 5) / 10.0;
  g.reserve_share = pick(0, 10) / 10.0;
  g.inner_bid_share = pick(0, 4) / 10.0;
  g.absent_share = pick(0, 1) / 10.0;
  g.bid_density = pick(4, 10) / 10.0;
  if (seed % 2 == 0) {
    // Temporally tight: more coverings without a schedule, for the schedule check.
    g.window_share = pick(3, 9) / 10.0;
    g.window_slack = pick(0, 3) / 10.0 + 0.02;
    g.tightness = pick(6, 10) / 10.0;
    g.constraint_density = pick(5, 10) / 10.0;
    g.reserve_share = pick(5, 10) / 10.0;
    g.or_share = pick(0, 3) / 10.0;
  }
  return g;
}

/// The arguments printed one after another.
template <class... Args>
std::string str(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

/// Writes a failing instance and its certificate where a person can rerun the check.
std::string keep(const model::Instance& inst, const std::string& certificate, const std::string& tag) {
  const std::string base = std::string(COBA_BINARY_DIR) + "/failing-clearing-" + tag;
  {
    std::ofstream out(base + ".json");
    model::write_instance(out, inst);
  }
  std::ofstream(base + ".cert") << certificate;
  return "rerun: coba proof check " + base + ".cert --instance " + base + ".json";
}

// ---------------------------------------------------------------------------
// Certificates of the solver pass
// ---------------------------------------------------------------------------

TEST(ClearingChecker, BundledExamplesPass) {
  {
    const model::Instance inst = example("fig3");
    const Certified c = certify(inst);
    ASSERT_EQ(c.result.status, solver::ClearingStatus::Optimal);
    const ClearingCheckReport r = check(c.text, inst);
    EXPECT_TRUE(r.readable) << r.error;
    EXPECT_TRUE(r.valid) << r.failure;
    EXPECT_EQ(r.claim, "optimal");
    EXPECT_DOUBLE_EQ(r.cost, 240.0);
    EXPECT_EQ(r.nodes, 9U);
    EXPECT_EQ(r.branches + r.bound_closures + r.conflict_closures + r.completes, r.nodes);
    EXPECT_GE(r.completes, 1U);
  }
  {
    const model::Instance inst = example("disaster");
    const Certified c = certify(inst);
    ASSERT_EQ(c.result.status, solver::ClearingStatus::Optimal);
    const ClearingCheckReport r = check(c.text, inst);
    EXPECT_TRUE(r.valid) << r.failure << r.error;
    EXPECT_NEAR(r.cost, c.result.cost, 1e-9);
  }
  {
    const model::Instance inst = example("impossible");
    const Certified c = certify(inst);
    ASSERT_EQ(c.result.status, solver::ClearingStatus::Unallocatable);
    const ClearingCheckReport r = check(c.text, inst);
    EXPECT_TRUE(r.valid) << r.failure << r.error;
    EXPECT_EQ(r.claim, "unallocatable");
    EXPECT_GT(r.infeasible_completes, 0U);
    EXPECT_EQ(r.infeasible_completes, r.completes);
    EXPECT_GT(r.scenarios, r.infeasible_completes);
  }
}

// Ids are one token each (docs/instance-format.md, "Ids"): anything without
// whitespace or control characters, UTF-8 and punctuation included, goes
// through the certificate as it is and checks.
TEST(ClearingChecker, UnusualButLegalIdsCheck) {
  std::ifstream in(std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/instance.json");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::vector<std::pair<std::string, std::string>> renames = {
      {"\"T\"", "\"Τ/α\""},           {"\"t11\"", "\"t11·🚀\""},      {"\"r1\"", "\"r#1\""},
      {"\"a0\"", "\"a0@base\""},      {"\"report\"", "\"report:€\""}, {"\"N1\"", "\"N1(ñ)\""},
      {"\"GROUND\"", "\"GROUND|x\""}, {"\"e1\"", "\"e1\\\"q\""},     {"\"r5\"", "\"r5~%\""},
      {"\"t31\"", "\"%t31\""}};
  for (const auto& [from, to] : renames) {
    std::size_t n = 0;
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()), ++n) {
      text.replace(at, from.size(), to);
    }
    ASSERT_GT(n, 0U) << from;
  }
  const model::LoadResult loaded = model::load_instance_text(text, "unusual-ids.json");
  ASSERT_TRUE(loaded.ok()) << (loaded.problems.empty() ? loaded.error.describe() : loaded.problems.front().describe());
  const Certified c = certify(loaded.instance);
  ASSERT_EQ(c.result.status, solver::ClearingStatus::Optimal);
  for (const char* id : {"Τ/α", "r#1", "%t31", "report:€"}) EXPECT_NE(c.text.find(id), std::string::npos) << id << "\n" << c.text;
  const ClearingCheckReport r = check(c.text, loaded.instance);
  EXPECT_TRUE(r.readable) << r.error;
  EXPECT_TRUE(r.valid) << r.failure << "\n" << c.text;
  EXPECT_DOUBLE_EQ(r.cost, 240.0);
}

TEST(ClearingChecker, AReserveTheAuctioneerCannotExecuteIsNoOption) {
  // With GROUND allowed on t11, the cheap reserve there is optimal...
  model::Instance can = example("fig3");
  can.auction.reserves.push_back({"t11", 1.0, 10.0, 0.0});
  for (model::TaskNode& n : can.tree.nodes) {
    if (n.id == "t11") n.capable_types.push_back("GROUND");
  }
  const Certified c = certify(can);
  ASSERT_EQ(c.result.status, solver::ClearingStatus::Optimal);
  ASSERT_TRUE(check(c.text, can).valid);
  // ...and the same certificate is refused once a0 (GROUND) cannot do t11.
  model::Instance cannot = example("fig3");
  cannot.auction.reserves.push_back({"t11", 1.0, 10.0, 0.0});
  const ClearingCheckReport refused = check(c.text, cannot);
  EXPECT_FALSE(refused.valid);
  // The solver's own certificate for that instance passes.
  const Certified honest = certify(cannot);
  const ClearingCheckReport r = check(honest.text, cannot);
  EXPECT_TRUE(r.valid) << r.failure << r.error;
  EXPECT_DOUBLE_EQ(r.cost, 240.0);
}

TEST(ClearingChecker, ThousandsOfGeneratedInstancesPass) {
  constexpr std::uint64_t kInstances = 2500;
  std::uint64_t optimal = 0, unallocatable = 0, infeasible = 0, nodes = 0, with_infeasible = 0;
  double check_seconds = 0.0;
  for (std::uint64_t seed = 1; seed <= kInstances; ++seed) {
    const model::GenerateOptions g = sweep_options(seed);
    const model::Instance inst = model::generate_instance(g);
    const Certified c = certify(inst);
    ASSERT_NE(c.result.status, solver::ClearingStatus::Limit);
    const auto begin = std::chrono::steady_clock::now();
    const ClearingCheckReport r = check(c.text, inst);
    check_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    ASSERT_TRUE(r.readable && r.valid) << "seed " << seed << ": " << r.error << r.failure << "\n"
                                       << keep(inst, c.text, "sweep-" + std::to_string(seed));
    if (c.result.status == solver::ClearingStatus::Optimal) {
      ++optimal;
      EXPECT_NEAR(r.cost, c.result.cost, kTol);
    } else {
      ++unallocatable;
      EXPECT_EQ(r.claim, "unallocatable");
    }
    infeasible += r.infeasible_completes;
    with_infeasible += r.infeasible_completes > 0 ? 1 : 0;
    nodes += r.nodes;
  }
  std::printf("[ sweep    ] %llu instances: %llu optimal, %llu unallocatable; %llu search nodes, %llu infeasible "
              "completes (in %llu instances); checking took %.3f s\n",
              static_cast<unsigned long long>(kInstances), static_cast<unsigned long long>(optimal),
              static_cast<unsigned long long>(unallocatable), static_cast<unsigned long long>(nodes),
              static_cast<unsigned long long>(infeasible), static_cast<unsigned long long>(with_infeasible),
              check_seconds);
  // The sweep must exercise both claims and the schedule check, or it proves little.
  EXPECT_GT(optimal, kInstances / 4);
  EXPECT_GT(unallocatable, 10U);
  EXPECT_GT(with_infeasible, 50U);
}

// Readings A7 (docs/sim.md): the auctioneer also relays, through its own
// acquaintances, on leaves it cannot do. Its certificates check like any.
TEST(ClearingChecker, CertificatesCheckWhenTheAuctioneerRelays) {
  int relayed = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    model::GenerateOptions g = sweep_options(seed);
    g.types = std::max(g.types, 2);
    g.subnetworks = g.robots;  // everyone elsewhere: the auctioneer relays to them
    g.acquaintance_density = 0.9;
    g.auctioneer_relay_share = 1.0;
    const model::Instance inst = model::generate_instance(g);
    const Certified c = certify(inst);
    ASSERT_NE(c.result.status, solver::ClearingStatus::Limit);
    const ClearingCheckReport r = check(c.text, inst);
    ASSERT_TRUE(r.readable && r.valid) << "seed " << seed << ": " << r.error << r.failure << "\n"
                                       << keep(inst, c.text, "auctioneer-relays-" + std::to_string(seed));
    if (c.result.status != solver::ClearingStatus::Optimal) continue;
    EXPECT_NEAR(r.cost, c.result.cost, kTol);
    for (const model::Award& a : c.result.allocation.awards) {
      relayed += a.winner == model::WinnerKind::Indirect && a.robot == inst.auction.auctioneer ? 1 : 0;
    }
  }
  EXPECT_GT(relayed, 10) << "the auctioneer must win through an acquaintance in some optima";
}

TEST(ClearingChecker, CommentsBlankLinesAndSpacingDoNotMatter) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  std::vector<std::string> out{"% a comment before the header", ""};
  for (const std::string& l : lines) {
    std::string spaced;
    for (const std::string& t : tokens(l)) spaced += "  " + t + "\t";
    out.push_back(spaced);
    out.push_back("   % between the lines");
  }
  const ClearingCheckReport r = check(join(out), inst);
  EXPECT_TRUE(r.valid) << r.failure << r.error;
}

// ---------------------------------------------------------------------------
// The schedule semantics, against ground truth typed in here from the definitions
// ---------------------------------------------------------------------------

/// Allen's relation of [a, b] to [c, d] (a < b, c < d), as a bit of temporal/relation.hpp
/// (= < > d di o oi m mi s si f fi), from the textbook definitions.
int allen_of(int a, int b, int c, int d) {
  if (a == c && b == d) return 0;
  if (b < c) return 1;
  if (d < a) return 2;
  if (c < a && b < d) return 3;
  if (a < c && d < b) return 4;
  if (a < c && c < b && b < d) return 5;
  if (c < a && a < d && d < b) return 6;
  if (b == c) return 7;
  if (d == a) return 8;
  if (a == c) return b < d ? 9 : 10;
  return c < a ? 11 : 12;  // b == d
}

/// The interval-point relation of [a, b] to p (> si di fi <).
int point_of(double a, double b, double p) {
  if (p < a) return 0;
  if (p == a) return 1;
  if (p < b) return 2;
  if (p == b) return 3;
  return 4;
}

/// Root AND node T over leaves A = [a0, a1] and B = [b0, b1], each pinned by a window that
/// its duration fills exactly; r1 bids on A, r2 on B (cost 1 each). Times are tenths, so
/// start + duration is the deadline only up to rounding.
model::Instance pinned_pair(int a0, int a1, int b0, int b1) {
  model::Instance inst;
  inst.name = "pinned";
  inst.types = {{"T", 1.0, 1.0}};
  inst.subnetworks = {"N1"};
  for (const char* id : {"a0", "r1", "r2"}) inst.robots.push_back({id, "T", {0.0, 0.0}, 1.0, "N1"});
  inst.acquaintance = Eigen::MatrixXd::Identity(3, 3);
  model::TaskNode root;
  root.id = "T";
  root.kind = model::NodeKind::And;
  root.children = {"A", "B"};
  inst.tree.root = "T";
  inst.tree.nodes.push_back(root);
  for (const auto& [id, lo, hi] : {std::tuple{"A", a0, a1}, std::tuple{"B", b0, b1}}) {
    model::TaskNode leaf;
    leaf.id = id;
    leaf.kind = model::NodeKind::Leaf;
    leaf.capable_types = {"T"};
    leaf.duration = 0.1 * hi - 0.1 * lo;
    leaf.window.release = 0.1 * lo;
    leaf.window.deadline = 0.1 * hi;
    inst.tree.nodes.push_back(leaf);
  }
  inst.bids = {{"r1", "A", 1.0, 0.1 * a1 - 0.1 * a0, 0.0, {}}, {"r2", "B", 1.0, 0.1 * b1 - 0.1 * b0, 0.0, {}}};
  inst.auction.auctioneer = "a0";
  return inst;
}

/// Certifies inst and checks the certificate: valid, and claiming what `feasible` says.
void expect_certified(const model::Instance& inst, bool feasible, const std::string& what) {
  ASSERT_TRUE(model::validate(inst).empty()) << what;
  const Certified c = certify(inst);
  const ClearingCheckReport r = check(c.text, inst);
  ASSERT_TRUE(r.readable && r.valid) << what << ": " << r.error << r.failure << "\n" << c.text;
  EXPECT_EQ(r.claim, feasible ? "optimal" : "unallocatable") << what << "\n" << c.text;
  if (!feasible) {
    EXPECT_GE(r.infeasible_completes, 1U) << what;
  }
}

TEST(ClearingCheckerSchedule, EveryAllenRelationMeansItsEndpoints) {
  // Every configuration of two intervals on 0..4 (tenths), under each basic relation:
  // feasible exactly when it is the configuration's relation (strict ones included:
  // meeting intervals are not before one another).
  int cases = 0;
  for (int a = 0; a <= 4; ++a)
    for (int b = a + 1; b <= 4; ++b)
      for (int c = 0; c <= 4; ++c)
        for (int d = c + 1; d <= 4; ++d)
          for (int rel = 0; rel < 13; ++rel) {
            model::Instance inst = pinned_pair(a, b, c, d);
            inst.tree.nodes[0].interval_constraints.push_back({"A", "B", temporal::Relation::basic(rel)});
            expect_certified(inst, allen_of(a, b, c, d) == rel,
                             str("A [", a, ", ", b, "] B [", c, ", ", d, "] relation ", rel));
            ++cases;
          }
  EXPECT_EQ(cases, 100 * 13);
}

TEST(ClearingCheckerSchedule, EveryIntervalPointRelationMeansItsEndpoints) {
  // A on 0..4 against a point p in 0..4: a fixed milestone of T (which spans B = [0, 4])
  // and an absolute time.
  int cases = 0;
  for (int a = 0; a <= 4; ++a)
    for (int b = a + 1; b <= 4; ++b)
      for (int p = 0; p <= 4; ++p)
        for (int rel = 0; rel < 5; ++rel)
          for (const bool milestone : {true, false}) {
            model::Instance inst = pinned_pair(a, b, 0, 4);
            model::PointConstraint pc;
            pc.node = "A";
            pc.relation = temporal::Relation::basic(rel);
            if (milestone) {
              inst.tree.nodes[0].milestones.push_back({"m", 0.1 * p});
              pc.milestone = "m";
            } else {
              pc.time = 0.1 * p;
            }
            inst.tree.nodes[0].point_constraints.push_back(pc);
            expect_certified(inst, point_of(a, b, p) == rel,
                             str("A [", a, ", ", b, milestone ? "] milestone " : "] time ", p, " relation ", rel));
            ++cases;
          }
  EXPECT_EQ(cases, 10 * 5 * 5 * 2);
}

TEST(ClearingCheckerSchedule, FreeMilestonesLieWithinTheirNode) {
  // A free milestone related to both leaves: some time in T's hull must fit both
  // relations (half-integers suffice to find one when one exists).
  int cases = 0, feasible_cases = 0;
  for (int a = 0; a <= 4; ++a)
    for (int b = a + 1; b <= 4; ++b)
      for (int c = 0; c <= 4; c += 2)
        for (int d = c + 1; d <= 4; d += 2)
          for (int ra = 0; ra < 5; ++ra)
            for (int rb = 0; rb < 5; ++rb) {
              model::Instance inst = pinned_pair(a, b, c, d);
              inst.tree.nodes[0].milestones.push_back({"m", std::nullopt});
              model::PointConstraint pa, pb;
              pa.node = "A";
              pa.milestone = "m";
              pa.relation = temporal::Relation::basic(ra);
              pb.node = "B";
              pb.milestone = "m";
              pb.relation = temporal::Relation::basic(rb);
              inst.tree.nodes[0].point_constraints = {pa, pb};
              bool feasible = false;
              for (int twice = 2 * std::min(a, c); twice <= 2 * std::max(b, d); ++twice) {
                const double p = twice / 2.0;
                feasible = feasible || (point_of(a, b, p) == ra && point_of(c, d, p) == rb);
              }
              feasible_cases += feasible ? 1 : 0;
              expect_certified(inst, feasible, str("A [", a, ", ", b, "] B [", c, ", ", d, "] relations ", ra, " ", rb));
              ++cases;
            }
  EXPECT_GT(feasible_cases, cases / 10);
}

TEST(ClearingCheckerSchedule, TheAuctioneerTravelsBetweenReserveLeaves) {
  // Two leaves kept at reserve, pinned to [0, 1] and [1 + gap, 2 + gap], `distance` apart;
  // the auctioneer (speed 1) makes it exactly when gap >= distance.
  for (const double distance : {0.0, 1.0, 1.5}) {
    for (const double gap : {0.0, 0.5, 1.0, 1.5, 2.0}) {
      model::Instance inst = pinned_pair(0, 10, 10, 20);
      inst.bids.clear();
      inst.tree.nodes[2].location = {distance, 0.0};
      inst.tree.nodes[2].window.release = 1.0 + gap;
      inst.tree.nodes[2].window.deadline = 2.0 + gap;
      inst.tree.nodes[2].duration = 1.0;
      inst.tree.nodes[1].duration = 1.0;
      inst.auction.reserves = {{"A", 5.0, 1.0, 0.0}, {"B", 5.0, 1.0, 0.0}};
      expect_certified(inst, gap >= distance, str("distance ", distance, " gap ", gap));
    }
  }
}

TEST(ClearingCheckerSchedule, AnAndNodeSpansTheHullOfItsChildren) {
  // T = hull(A, B) under R = AND(T, C): C must meet T, i.e. start when the later of A and
  // B ends (a hull, not any interval containing A and B).
  for (int c0 = 2; c0 <= 6; ++c0) {
    model::Instance inst = pinned_pair(0, 2, 1, 4);  // hull [0, 0.4]
    model::TaskNode r;
    r.id = "R";
    r.kind = model::NodeKind::And;
    r.children = {"T", "C"};
    r.interval_constraints.push_back({"T", "C", temporal::Relation::basic(7)});  // T m C
    model::TaskNode leaf;
    leaf.id = "C";
    leaf.kind = model::NodeKind::Leaf;
    leaf.capable_types = {"T"};
    leaf.duration = 0.5;
    leaf.window.release = 0.1 * c0;
    leaf.window.deadline = 0.1 * c0 + 0.5;
    inst.tree.root = "R";
    inst.tree.nodes.push_back(r);
    inst.tree.nodes.push_back(leaf);
    inst.robots.push_back({"r3", "T", {0.0, 0.0}, 1.0, "N1"});
    inst.acquaintance = Eigen::MatrixXd::Identity(4, 4);
    inst.bids.push_back({"r3", "C", 1.0, 0.5, 0.0, {}});
    expect_certified(inst, c0 == 4, str("C starts at ", c0));
  }
}

// ---------------------------------------------------------------------------
// Corruptions, one kind each
// ---------------------------------------------------------------------------

void expect_rejected(const ClearingCheckReport& r, std::size_t line_index, const std::string& words) {
  EXPECT_TRUE(r.readable) << r.error;
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failure_line, line_index + 1) << r.failure;
  EXPECT_NE(r.failure.find(words), std::string::npos) << r.failure;
  EXPECT_EQ(r.failure.rfind("line " + std::to_string(line_index + 1) + ": ", 0), 0U) << r.failure;
}

TEST(ClearingCheckerCorruption, BoundChanged) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "bound" && t[2] != "inf"; });
  ASSERT_LT(k, lines.size());
  std::vector<std::string> t = tokens(lines[k]);
  // Merely changed (still above the claim): it is no longer the bound the checker computes.
  t[2] = number(std::stod(t[2]) + 0.5);
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "the bound is");
}

/// fig3 where only r2 bids, on T1, T2 and T3: the tree needs two robots at least.
model::Instance one_robot_for_three_nodes() {
  model::Instance inst = example("fig3");
  inst.bids.clear();
  inst.auction.reserves.clear();
  for (const char* n : {"T1", "T2", "T3"}) inst.bids.push_back({"r2", n, 10.0, 5.0, 0.0, {}});
  return inst;
}

TEST(ClearingCheckerConflict, ARobotConflictIsClosedByCountingRobots) {
  const model::Instance inst = one_robot_for_three_nodes();
  const Certified c = certify(inst);
  ASSERT_EQ(c.result.status, solver::ClearingStatus::Unallocatable);
  const ClearingCheckReport r = check(c.text, inst);
  EXPECT_TRUE(r.valid) << r.failure << r.error << "\n" << c.text;
  EXPECT_EQ(r.claim, "unallocatable");
  EXPECT_GE(r.conflict_closures, 1U) << c.text;
  EXPECT_EQ(r.branches + r.bound_closures + r.conflict_closures + r.completes, r.nodes);
}

TEST(ClearingCheckerCorruption, ToleranceTooLarge) {
  // A tolerance as large as the costs would let every bound pass.
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "tolerance"; });
  ASSERT_LT(k, lines.size());
  lines[k] = "tolerance 100";
  expect_rejected(check(join(lines), inst), k, "at most 0.024");
  lines[k] = "tolerance 0.02";  // below 1e-4 of the claimed 240: accepted
  EXPECT_TRUE(check(join(lines), inst).valid);
}

TEST(ClearingCheckerCorruption, ConflictCountsChanged) {
  const model::Instance inst = one_robot_for_three_nodes();
  const std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "conflict"; });
  ASSERT_LT(k, lines.size());
  for (const std::size_t field : {2U, 3U}) {
    std::vector<std::string> changed = lines;
    std::vector<std::string> t = tokens(changed[k]);
    t[field] = std::to_string(std::stoul(t[field]) + (field == 2 ? 1 : 5));
    changed[k] = retoken(t);
    expect_rejected(check(join(changed), inst), k, "robots and");
  }
}

TEST(ClearingCheckerCorruption, ConflictWhereRobotsSuffice) {
  // fig3's root needs a few robots, and more than that are free: claiming a
  // conflict there would hide every allocation.
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t tree = find_line(lines, [](const auto& t) { return t[0] == "tree"; });
  ASSERT_LT(tree, lines.size());
  lines.resize(tree + 1);
  lines.push_back("n 0 - root");
  lines.push_back("conflict 0 1 0");
  lines.push_back("end");
  const ClearingCheckReport r = check(join(lines), inst);
  ASSERT_FALSE(r.valid);
  const std::string needed = r.failure.substr(r.failure.find("need ") + 5);
  // Restate the true counts: still rejected, now as no conflict at all.
  const std::string counts = needed.substr(0, needed.find(" robots")) + " " +
                             needed.substr(needed.find("and ") + 4, needed.find(" free") - needed.find("and ") - 4);
  lines[tree + 2] = "conflict 0 " + counts;
  expect_rejected(check(join(lines), inst), tree + 2, "is no conflict");
}

TEST(ClearingCheckerCorruption, BoundBelowTheClaim) {
  // A node closed by its true bound, which is below the claim: the root of an instance
  // whose first dive was not optimal, closed at once.
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const model::Instance inst = model::generate_instance(sweep_options(seed));
    const Certified c = certify(inst);
    if (c.result.status != solver::ClearingStatus::Optimal || c.root_bound >= c.result.cost - 1e-3) continue;
    std::vector<std::string> lines = lines_of(c.text);
    const std::size_t tree = find_line(lines, [](const auto& t) { return t[0] == "tree"; });
    lines.resize(tree + 1);
    lines.push_back("n 0 - root");
    lines.push_back("bound 0 " + number(c.root_bound));
    lines.push_back("end");
    expect_rejected(check(join(lines), inst), tree + 2, "below the claimed optimum");
    // A lowered bound value on a correct tree is rejected too.
    std::vector<std::string> orig = lines_of(c.text);
    const std::size_t k = find_line(orig, [](const auto& t) { return t[0] == "bound" && t[2] != "inf"; });
    if (k < orig.size()) {
      std::vector<std::string> t = tokens(orig[k]);
      t[2] = number(c.result.cost - 1.0);
      orig[k] = retoken(t);
      expect_rejected(check(join(orig), inst), k, "the bound is");
    }
    return;
  }
  FAIL() << "no generated instance with a root bound below its optimum";
}

TEST(ClearingCheckerCorruption, BranchRemoved) {
  const model::Instance inst = example("fig3");
  const std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  // Remove each child line with its whole subtree in turn: always detected at the parent.
  int removed = 0;
  for (const auto& [id, n] : tree.nodes) {
    if (n.parent == "-") continue;
    const std::vector<std::string> cut = without(lines, tree.subtree_lines(id));
    const std::size_t branch_line = tree.nodes.at(std::stoull(n.parent)).closure_line;
    expect_rejected(check(join(cut), inst), branch_line, "has no child (a branch is missing)");
    ++removed;
  }
  EXPECT_GE(removed, 8);
}

TEST(ClearingCheckerCorruption, ChildDuplicated) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  // A closed leaf of the search tree, copied under a fresh id.
  for (const auto& [id, n] : tree.nodes) {
    if (n.parent == "-" || n.closure == "branch") continue;
    const std::uint64_t fresh = tree.fresh_id();
    std::vector<std::string> t = tokens(lines[n.line]);
    t[1] = std::to_string(fresh);
    std::vector<std::string> c = tokens(lines[n.closure_line]);
    c[1] = std::to_string(fresh);
    std::vector<std::string> out = lines;
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(n.closure_line) + 1, {retoken(t), retoken(c)});
    expect_rejected(check(join(out), inst), n.closure_line + 1, "repeats");
    return;
  }
  FAIL() << "no closed child";
}

TEST(ClearingCheckerCorruption, DecisionOnAUsedRobot) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  // Node 5 awards t31 to r3 below the award of T2 to r2; r2 also bids (for r5) on t31.
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "n" && t.size() == 6 && t[3] == "award" && t[4] == "t31"; });
  ASSERT_LT(k, lines.size());
  ASSERT_TRUE(TreeView(lines).used_on_path(std::stoull(tokens(lines[k])[1])).count("r2"));
  std::vector<std::string> t = tokens(lines[k]);
  t[5] = "r2";
  t.push_back("r5");
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "r2 is already used on this path");
}

TEST(ClearingCheckerCorruption, DecisionOnAUsedRobotInGeneratedInstances) {
  // Replace an award's robot by one already used on its path that bids on the node too.
  // One such corruption per instance, in as many instances as it takes.
  const auto capable = [](const model::Instance& inst, const model::Bid& b) {
    const auto node = std::find_if(inst.tree.nodes.begin(), inst.tree.nodes.end(),
                                   [&](const model::TaskNode& v) { return v.id == b.node; });
    if (node->kind != model::NodeKind::Leaf) return true;
    const auto robot = std::find_if(inst.robots.begin(), inst.robots.end(),
                                    [&](const model::Robot& r) { return r.id == b.robot; });
    return std::find(node->capable_types.begin(), node->capable_types.end(), robot->type) != node->capable_types.end();
  };
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 1000 && found < 20; ++seed) {
    const model::Instance inst = model::generate_instance(sweep_options(seed));
    const std::vector<std::string> lines = lines_of(certify(inst).text);
    const TreeView tree(lines);
    bool done = false;
    for (const auto& [id, n] : tree.nodes) {
      if (done || n.decision.size() != 3 || n.decision[0] != "award") continue;  // direct awards
      const std::set<std::string> used = tree.used_on_path(std::stoull(n.parent));
      for (const model::Bid& b : inst.bids) {
        if (b.node != n.decision[1] || !b.executor.empty() || used.count(b.robot) == 0 || !capable(inst, b)) continue;
        std::vector<std::string> out = lines;
        std::vector<std::string> t = tokens(out[n.line]);
        t[5] = b.robot;
        out[n.line] = retoken(t);
        expect_rejected(check(join(out), inst), n.line, "is already used on this path");
        ++found;
        done = true;
        break;
      }
    }
  }
  EXPECT_GE(found, 20);
}

TEST(ClearingCheckerCorruption, DecisionOnAnUnusableBid) {
  model::Instance inst = example("fig3");
  // r1 is AERIAL; T2 needs GROUND: a bid the clearing may not use.
  inst.bids.push_back({"r1", "T2", 1.0, 20.0, 0.0, {}});
  // r3 relays for r2, who is in the auction's sub-network and bids directly on T2: dropped (SPEC §3).
  inst.bids.push_back({"r3", "T2", 2.0, 20.0, 0.0, "r2"});
  ASSERT_TRUE(model::validate(inst).empty());
  const Certified c = certify(inst);
  ASSERT_TRUE(check(c.text, inst).valid) << check(c.text, inst).failure;
  std::vector<std::string> lines = lines_of(c.text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "n" && t.size() == 5 && t[3] == "reserve" && t[4] == "T2"; });
  ASSERT_LT(k, lines.size());
  {
    std::vector<std::string> out = lines;
    std::vector<std::string> t = tokens(out[k]);
    t[3] = "award";
    t.push_back("r1");
    out[k] = retoken(t);
    expect_rejected(check(join(out), inst), k, "is of type AERIAL, which T2 does not list");
  }
  {
    std::vector<std::string> out = lines;
    std::vector<std::string> t = tokens(out[k]);
    t[3] = "award";
    t.push_back("r3");
    t.push_back("r2");
    out[k] = retoken(t);
    expect_rejected(check(join(out), inst), k, "dropped (SPEC §3)");
  }
  {
    // And no bid at all (checked before the acquaintance case below, on the same line).
    std::vector<std::string> out = lines;
    std::vector<std::string> t = tokens(out[k]);
    t[3] = "award";
    t.push_back("r4");
    out[k] = retoken(t);
    expect_rejected(check(join(out), inst), k, "r4 has no direct bid on T2");
  }
}

TEST(ClearingCheckerCorruption, DecisionOnAnIndirectBidThroughAcquaintanceZero) {
  model::Instance inst = example("fig3");
  // r6 knows nobody: its bid for r5 on t31 cannot stand (eq. 2 divides by a_rs²).
  inst.robots.push_back({"r6", "HEAVY", {100.0, 90.0}, 1.0, "N1"});
  inst.acquaintance.conservativeResize(7, 7);
  inst.acquaintance.row(6).setZero();
  inst.acquaintance.col(6).setZero();
  inst.acquaintance(6, 6) = 1.0;
  inst.bids.push_back({"r6", "t31", 1.0, 40.0, 70.0, "r5"});
  ASSERT_TRUE(model::validate(inst).empty());
  const Certified c = certify(inst);
  const ClearingCheckReport ok = check(c.text, inst);
  ASSERT_TRUE(ok.valid) << ok.failure;
  EXPECT_DOUBLE_EQ(ok.cost, 240.0);  // not 101: the bid is no option
  std::vector<std::string> lines = lines_of(c.text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "n" && t.size() == 6 && t[3] == "award" && t[4] == "t31"; });
  ASSERT_LT(k, lines.size());
  std::vector<std::string> t = tokens(lines[k]);
  t[5] = "r6";
  t.push_back("r5");
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "stands on acquaintance degree 0 of r6 for r5");
}

TEST(ClearingCheckerCorruption, DecisionOnAnotherNode) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "n" && t.size() == 5 && t[3] == "reserve"; });
  ASSERT_LT(k, lines.size());
  std::vector<std::string> t = tokens(lines[k]);
  t[4] = "e1";
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "but its parent");
}

TEST(ClearingCheckerCorruption, ClaimedCostLowered) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "claim"; });
  lines[k] = "claim optimal 230";
  expect_rejected(check(join(lines), inst), k, "but the incumbent costs 240");
}

TEST(ClearingCheckerCorruption, IncumbentInvalid) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  // T1 (r1, 30 long) must end before T3 starts at 100: starting it at 80 breaks {< m}.
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "award" && t[1] == "T1"; });
  ASSERT_LT(k, lines.size());
  lines[k] = "award T1 robot r1 start 80";
  expect_rejected(check(join(lines), inst), k, "allen: T1 [80, 110] and T3 [100, 140]");
}

TEST(ClearingCheckerCorruption, InfeasibleCompleteThatIsFeasible) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "complete" && t[3] == "feasible"; });
  ASSERT_LT(k, lines.size());
  std::vector<std::string> t = tokens(lines[k]);
  t[3] = "infeasible";
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "but a schedule exists: T1 [");
}

TEST(ClearingCheckerCorruption, InfeasibleCompletesThatAreFeasibleInGeneratedInstances) {
  // Every feasible complete of many certificates, claimed infeasible: the checker's own
  // schedule search must find the schedule that the solver found.
  int flipped = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const model::Instance inst = model::generate_instance(sweep_options(seed));
    const std::vector<std::string> lines = lines_of(certify(inst).text);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      std::vector<std::string> t = tokens(lines[k]);
      if (t.empty() || t[0] != "complete" || t[3] != "feasible") continue;
      t[3] = "infeasible";
      std::vector<std::string> out = lines;
      out[k] = retoken(t);
      const ClearingCheckReport r = check(join(out), inst);
      ASSERT_FALSE(r.valid) << "seed " << seed << "\n" << keep(inst, join(out), "flip-" + std::to_string(seed));
      EXPECT_EQ(r.failure_line, k + 1) << r.failure;
      EXPECT_NE(r.failure.find("a schedule exists"), std::string::npos) << r.failure;
      ++flipped;
    }
  }
  EXPECT_GT(flipped, 150);
}

TEST(ClearingCheckerCorruption, FeasibleCompleteCheaperThanTheClaim) {
  // An infeasible covering cheaper than the optimum, claimed feasible.
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const model::Instance inst = model::generate_instance(sweep_options(seed));
    const Certified c = certify(inst);
    if (c.result.status != solver::ClearingStatus::Optimal) continue;
    std::vector<std::string> lines = lines_of(c.text);
    const std::size_t k = find_line(lines, [&](const auto& t) {
      return t[0] == "complete" && t[3] == "infeasible" && std::stod(t[2]) < c.result.cost - 1e-3;
    });
    if (k == lines.size()) continue;
    std::vector<std::string> t = tokens(lines[k]);
    t[3] = "feasible";
    lines[k] = retoken(t);
    expect_rejected(check(join(lines), inst), k, "a feasible covering cheaper than the claimed optimum");
    return;
  }
  FAIL() << "no instance with an infeasible covering cheaper than its optimum";
}

TEST(ClearingCheckerCorruption, FeasibleCompleteUnderClaimUnallocatable) {
  const model::Instance inst = example("impossible");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "complete"; });
  ASSERT_LT(k, lines.size());
  std::vector<std::string> t = tokens(lines[k]);
  t[3] = "feasible";
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "contradicts claim unallocatable");
}

TEST(ClearingCheckerCorruption, CompleteCostChanged) {
  const model::Instance inst = example("impossible");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "complete"; });
  std::vector<std::string> t = tokens(lines[k]);
  t[2] = "59";
  lines[k] = retoken(t);
  expect_rejected(check(join(lines), inst), k, "the awards on the path cost 60");
}

TEST(ClearingCheckerCorruption, NodeWithNoClosure) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  const auto& n = tree.nodes.at(6);
  ASSERT_EQ(n.closure, "bound");
  expect_rejected(check(join(without(lines, {n.closure_line})), inst), n.line, "node 6 has no `branch`, `bound` or `complete`");
}

TEST(ClearingCheckerCorruption, NodeClosedTwiceAndChildrenOfAClosedNode) {
  const model::Instance inst = example("fig3");
  const std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  {
    std::vector<std::string> out = lines;
    const std::size_t k = tree.nodes.at(6).closure_line;
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(k) + 1, "bound 6 320");
    expect_rejected(check(join(out), inst), k + 1, "already closed by `bound`");
  }
  {
    // Node 1 branches; close it by a bound instead: its children are then wrong.
    std::vector<std::string> out = lines;
    out[tree.nodes.at(1).closure_line] = "bound 1 240";
    expect_rejected(check(join(out), inst), tree.nodes.at(2).line, "closed by `bound`");
  }
}

TEST(ClearingCheckerCorruption, BranchOnANodeThatIsNotOpen) {
  const model::Instance inst = example("fig3");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  const std::size_t k = tree.nodes.at(2).closure_line;  // branch 2 T2
  lines[k] = "branch 2 T1";
  expect_rejected(check(join(lines), inst), k, "T1 is not open");
}

TEST(ClearingCheckerCorruption, UnallocatableWithAFiniteBound) {
  const model::Instance inst = example("impossible");
  std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  // Close node 3 (t3 to r1, t7 at reserve; t5 open) by its finite bound.
  const auto& n = tree.nodes.at(3);
  std::set<std::size_t> drop = tree.subtree_lines(3);
  drop.erase(n.line);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (k == n.closure_line) out.push_back("bound 3 60");
    else if (drop.count(k) == 0) out.push_back(lines[k]);
  }
  const std::size_t at = find_line(out, [](const auto& t) { return t[0] == "bound"; });
  expect_rejected(check(join(out), inst), at, "only when it is inf");
}

TEST(ClearingCheckerCorruption, UnknownIdsAndBadStructure) {
  const model::Instance inst = example("fig3");
  const std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  {
    std::vector<std::string> out = lines;
    out[tree.nodes.at(7).line] = "n 7 2 reserve T9";
    expect_rejected(check(join(out), inst), tree.nodes.at(7).line, "unknown node \"T9\"");
  }
  {
    std::vector<std::string> out = lines;
    out[tree.nodes.at(7).line] = "n 7 99 reserve T2";
    expect_rejected(check(join(out), inst), tree.nodes.at(7).line, "node 99 is not defined on an earlier line");
  }
  {
    std::vector<std::string> out = lines;
    out[tree.nodes.at(7).line] = "n 3 2 reserve T2";
    expect_rejected(check(join(out), inst), tree.nodes.at(7).line, "node 3 is already defined");
  }
  {
    std::vector<std::string> out = lines;
    out[tree.nodes.at(0).line] = "n 1 - root";
    expect_rejected(check(join(out), inst), tree.nodes.at(0).line, "the root is node 0");
  }
}

TEST(ClearingCheckerCorruption, SyntaxErrorNamesItsLine) {
  const model::Instance inst = example("fig3");
  const std::vector<std::string> lines = lines_of(certify(inst).text);
  const TreeView tree(lines);
  const std::size_t k = tree.nodes.at(6).closure_line;
  {
    std::vector<std::string> out = lines;
    out[k] = "bound 6";
    const ClearingCheckReport r = check(join(out), inst);
    EXPECT_FALSE(r.readable);
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.error, "test.cert:" + std::to_string(k + 1) + ": expected `bound <id> <value>`");
  }
  {
    std::vector<std::string> out = lines;
    out[k] = "bound 6 lots";
    const ClearingCheckReport r = check(join(out), inst);
    EXPECT_FALSE(r.readable);
    EXPECT_EQ(r.error, "test.cert:" + std::to_string(k + 1) + ": expected a bound (a number or inf), found \"lots\"");
  }
  {
    std::vector<std::string> out = lines;
    out.pop_back();  // `end`
    const ClearingCheckReport r = check(join(out), inst);
    EXPECT_FALSE(r.readable);
    EXPECT_NE(r.error.find("the certificate ends; expected `end`"), std::string::npos) << r.error;
  }
  {
    const ClearingCheckReport r = check("qcn-proof 1\n", inst);
    EXPECT_FALSE(r.readable);
    EXPECT_EQ(r.error, "test.cert:1: expected `coba-clearing-certificate 1`");
  }
  {
    std::vector<std::string> out = lines;
    out.push_back("n 99 0 expand T");
    const ClearingCheckReport r = check(join(out), inst);
    EXPECT_FALSE(r.readable);
    EXPECT_EQ(r.error, "test.cert:" + std::to_string(out.size()) + ": nothing may follow `end`");
  }
}

// ---------------------------------------------------------------------------
// Random single-line corruptions
// ---------------------------------------------------------------------------

/// Uniform in [lo, hi): rc::gen::inRange scales with the test's size (tiny first), which
/// would make most instances trivial; the size is fixed at RapidCheck's nominal 100.
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(lo, hi));
}

/// What a corruption does to the proof: Harmless ones must leave it valid, Harmful ones
/// must be rejected; of the others (the incumbent's numbers, the tolerance) the checker
/// may accept only a certificate whose claim is still the solver's.
enum class Effect { Harmless, Harmful, Unknown };

struct Corruption {
  std::vector<std::string> lines;
  Effect effect = Effect::Unknown;
  std::string what;
};

Corruption corrupt(const std::vector<std::string>& lines, const model::Instance& inst, const Certified& c) {
  const TreeView tree(lines);
  const bool optimal = c.result.status == solver::ClearingStatus::Optimal;
  const std::size_t n = lines.size();
  const auto line_where = [&](auto pred) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < n; ++k) {
      if (pred(tokens(lines[k]))) out.push_back(k);
    }
    return out;
  };
  Corruption out;
  out.lines = lines;
  const int kind = uniform<int>(0, 9);
  const std::size_t any = uniform<std::size_t>(0, n);
  const std::string h = head(lines[any]);
  switch (kind) {
    case 0: {
      std::string text = *rc::gen::arbitrary<std::string>();
      std::erase(text, '\n');
      out.lines.insert(out.lines.begin() + static_cast<std::ptrdiff_t>(any), "% " + text);
      out.effect = Effect::Harmless;
      out.what = "comment inserted";
      return out;
    }
    case 1: {
      std::vector<std::string> t = tokens(lines[any]);
      std::string spaced;
      for (const std::string& s : t) spaced += " \t " + s;
      out.lines[any] = spaced + "  ";
      out.effect = Effect::Harmless;
      out.what = "spacing of line " + std::to_string(any + 1);
      return out;
    }
    case 2:
      out.lines.erase(out.lines.begin() + static_cast<std::ptrdiff_t>(any));
      out.effect = h == "instance" ? Effect::Harmless : h == "milestone" ? Effect::Unknown : Effect::Harmful;
      out.what = "line " + std::to_string(any + 1) + " deleted";
      return out;
    case 3:
      out.lines.insert(out.lines.begin() + static_cast<std::ptrdiff_t>(any), lines[any]);
      out.effect = h == "milestone" ? Effect::Harmless : Effect::Harmful;
      out.what = "line " + std::to_string(any + 1) + " duplicated";
      return out;
    case 4: {  // a number changed by at least 1 (far beyond the tolerance)
      const std::vector<std::size_t> ks = line_where([](const std::vector<std::string>& t) {
        return t[0] == "claim" ? t.size() == 3
                               : t[0] == "tolerance" || t[0] == "bound" || t[0] == "complete" || t[0] == "award" ||
                                     t[0] == "milestone";
      });
      const std::size_t k = *rc::gen::elementOf(ks);
      std::vector<std::string> t = tokens(lines[k]);
      const std::size_t at = t[0] == "award" ? t.size() - 1 : t[0] == "tolerance" ? 1 : 2;
      const double delta = *rc::gen::element(-100.0, -10.0, -1.0, 1.0, 10.0, 100.0, 0.5e6);
      t[at] = t[at] == "inf" ? number(delta) : number(std::stod(t[at]) + delta);
      out.lines[k] = retoken(t);
      out.effect = (t[0] == "claim" || t[0] == "bound" || t[0] == "complete") ? Effect::Harmful : Effect::Unknown;
      out.what = "number on line " + std::to_string(k + 1) + " changed by " + std::to_string(delta);
      return out;
    }
    case 5: {  // a search-node id changed
      const std::vector<std::size_t> ks = line_where([](const std::vector<std::string>& t) {
        return t[0] == "n" || t[0] == "branch" || t[0] == "bound" || t[0] == "complete";
      });
      const std::size_t k = *rc::gen::elementOf(ks);
      std::vector<std::string> t = tokens(lines[k]);
      const std::size_t at = (t[0] == "n" && t[2] != "-" && *rc::gen::arbitrary<bool>()) ? 2 : 1;
      std::vector<std::string> others;
      for (const auto& [id, node] : tree.nodes) {
        if (std::to_string(id) != t[at]) others.push_back(std::to_string(id));
      }
      others.push_back(std::to_string(tree.fresh_id()));
      t[at] = *rc::gen::elementOf(others);
      out.lines[k] = retoken(t);
      out.effect = Effect::Harmful;
      out.what = "node id on line " + std::to_string(k + 1);
      return out;
    }
    case 6: {  // an instance id changed: in a decision or a branching (harmful), in the incumbent (unknown)
      const std::vector<std::size_t> ks = line_where([](const std::vector<std::string>& t) {
        return (t[0] == "n" && t[3] != "root") || t[0] == "branch" || t[0] == "award";
      });
      if (ks.empty()) return corrupt(lines, inst, c);
      const std::size_t k = *rc::gen::elementOf(ks);
      std::vector<std::string> t = tokens(lines[k]);
      std::vector<std::size_t> slots;
      if (t[0] == "n") {
        for (std::size_t s = 4; s < t.size(); ++s) slots.push_back(s);
      } else if (t[0] == "branch") {
        slots = {2};
      } else {
        slots.push_back(1);
        for (std::size_t s = 2; s + 1 < t.size(); ++s) {
          if (t[s] == "robot" || t[s] == "executor") slots.push_back(s + 1);
        }
      }
      const std::size_t s = *rc::gen::elementOf(slots);
      std::vector<std::string> others;
      const bool robot = (t[0] == "n" && t[3] == "award" && s >= 5) || (t[0] == "award" && s > 1);
      if (robot) {
        for (const model::Robot& r : inst.robots) others.push_back(r.id);
      } else {
        for (const model::TaskNode& v : inst.tree.nodes) others.push_back(v.id);
      }
      std::erase(others, t[s]);
      if (others.empty()) return corrupt(lines, inst, c);
      t[s] = *rc::gen::elementOf(others);
      out.lines[k] = retoken(t);
      const bool branch_without_children =
          t[0] == "branch" && tree.nodes.at(std::stoull(t[1])).children.empty();
      out.effect = t[0] == "award" || branch_without_children ? Effect::Unknown : Effect::Harmful;
      out.what = "id on line " + std::to_string(k + 1) + " is now " + t[s];
      return out;
    }
    case 7: {  // feasible <-> infeasible
      const std::vector<std::size_t> ks = line_where([](const std::vector<std::string>& t) { return t[0] == "complete"; });
      if (ks.empty()) return corrupt(lines, inst, c);
      const std::size_t k = *rc::gen::elementOf(ks);
      std::vector<std::string> t = tokens(lines[k]);
      const bool was_feasible = t[3] == "feasible";
      t[3] = was_feasible ? "infeasible" : "feasible";
      out.lines[k] = retoken(t);
      // A feasible covering is in no contradiction with the claim when it costs no less.
      out.effect = was_feasible || !optimal || std::stod(t[2]) < c.result.cost - kTol ? Effect::Harmful
                                                                                       : Effect::Harmless;
      out.what = "complete on line " + std::to_string(k + 1) + " now " + t[3];
      return out;
    }
    default: {  // the claim swapped
      const std::size_t k = *line_where([](const std::vector<std::string>& t) { return t[0] == "claim"; }).begin();
      out.lines[k] = optimal ? "claim unallocatable" : "claim optimal 0";
      out.effect = Effect::Harmful;
      out.what = "claim swapped";
      return out;
    }
  }
}

model::GenerateOptions arbitrary_options() {
  model::GenerateOptions g;
  g.seed = *rc::gen::arbitrary<std::uint64_t>();
  g.robots = uniform<int>(2, 7);
  g.types = uniform<int>(1, 4);
  g.subnetworks = uniform<int>(1, std::min(2, g.robots) + 1);
  g.depth = uniform<int>(1, 4);
  g.max_nodes = uniform<int>(3, 13);
  g.or_share = uniform<int>(0, 7) / 10.0;
  g.window_share = uniform<int>(0, 6) / 10.0;
  g.point_constraint_share = uniform<int>(0, 5) / 10.0;
  g.reserve_share = uniform<int>(0, 11) / 10.0;
  g.tightness = uniform<int>(2, 10) / 10.0;
  g.constraint_density = uniform<int>(2, 10) / 10.0;
  g.absent_share = uniform<int>(0, 2) / 10.0;
  g.inner_bid_share = uniform<int>(0, 5) / 10.0;
  return g;
}

RC_GTEST_PROP(ClearingCheckerProperty, CertificatesOfRandomInstancesAreValid, ()) {
  const model::Instance inst = model::generate_instance(arbitrary_options());
  const Certified c = certify(inst);
  RC_ASSERT(c.result.status != solver::ClearingStatus::Limit);
  const ClearingCheckReport r = check(c.text, inst);
  if (!r.valid) RC_FAIL(r.error + r.failure + "\n" + keep(inst, c.text, "property"));
  RC_TAG(r.claim, r.nodes < 5 ? "<5 nodes" : r.nodes < 50 ? "5-49 nodes" : ">=50 nodes",
         r.infeasible_completes > 0 ? "schedule refuted" : "");
  RC_ASSERT(r.claim == (c.result.status == solver::ClearingStatus::Optimal ? "optimal" : "unallocatable"));
}

RC_GTEST_PROP(ClearingCheckerProperty, SingleLineCorruptionsAreRejectedUnlessHarmless, ()) {
  const model::Instance inst = model::generate_instance(arbitrary_options());
  const Certified c = certify(inst);
  RC_ASSERT(c.result.status != solver::ClearingStatus::Limit);
  const std::vector<std::string> lines = lines_of(c.text);
  const Corruption bad = corrupt(lines, inst, c);
  const std::string text = join(bad.lines);
  const ClearingCheckReport r = check(text, inst);
  RC_TAG(bad.effect == Effect::Harmless ? "harmless" : bad.effect == Effect::Harmful ? "harmful" : "unknown",
         r.valid ? "accepted" : "rejected");
  const auto why = [&] { return bad.what + ": " + (r.valid ? "valid" : r.error + r.failure) + "\n" + keep(inst, text, "corrupt"); };
  switch (bad.effect) {
    case Effect::Harmless:
      if (!r.valid) RC_FAIL("a harmless corruption was rejected: " + why());
      break;
    case Effect::Harmful:
      if (r.valid) RC_FAIL("a harmful corruption was accepted: " + why());
      break;
    case Effect::Unknown:
      if (r.valid) {
        // Accepted: then the claim proven is still the true one.
        const bool optimal = c.result.status == solver::ClearingStatus::Optimal;
        RC_ASSERT(r.claim == (optimal ? "optimal" : "unallocatable"));
        if (optimal) RC_ASSERT(std::abs(r.cost - c.result.cost) <= r.tolerance + kTol);
      }
      break;
  }
}

// ---------------------------------------------------------------------------
// coba proof check
// ---------------------------------------------------------------------------

using coba::testing::CommandRun;

CommandRun run(const std::string& args) { return coba::testing::run_command(std::string(COBA_EXE) + " " + args); }

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "clearing-cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(ClearingCheckerCli, ExitCodes) {
  const std::string fig3 = std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/instance.json";
  const std::string impossible = std::string(COBA_SOURCE_DIR) + "/data/examples/impossible/instance.json";
  const std::string good = (scratch() / "fig3.cert").string();
  const std::string none = (scratch() / "impossible.cert").string();
  ASSERT_EQ(run("solve " + fig3 + " --proof " + good).code, 0);
  run("solve " + impossible + " --proof " + none);
  ASSERT_TRUE(std::filesystem::exists(none));

  const CommandRun ok = run("proof check " + good + " --instance " + fig3);
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ok.output, good + ": optimal 240 certificate valid (9 nodes, 5 branchings, 3 bound closures, 0 conflict "
                              "closures, 1 complete coverings, 0 infeasible)\n");
  const CommandRun ok2 = run("proof check " + none + " --instance " + impossible + " --epsilon 1e-7");
  EXPECT_EQ(ok2.code, 0) << ok2.output;
  EXPECT_NE(ok2.output.find(": unallocatable certificate valid ("), std::string::npos) << ok2.output;

  // Invalid: exit 1, the line at fault.
  std::vector<std::string> lines = lines_of(read_file(good));
  const std::size_t k = find_line(lines, [](const auto& t) { return t[0] == "claim"; });
  lines[k] = "claim optimal 200";
  const std::string bad = (scratch() / "bad.cert").string();
  std::ofstream(bad) << join(lines);
  const CommandRun invalid = run("proof check " + good + " " + bad + " --instance " + fig3);
  EXPECT_EQ(invalid.code, 1) << invalid.output;
  EXPECT_NE(invalid.output.find(bad + ": certificate INVALID: line " + std::to_string(k + 1) +
                                ": claim optimal 200, but the incumbent costs 240"),
            std::string::npos)
      << invalid.output;

  // The wrong instance: readable, but not its certificate.
  EXPECT_EQ(run("proof check " + good + " --instance " + impossible).code, 1);

  // Unreadable: no --instance, a syntax error, a missing file, a broken instance: exit 2.
  const CommandRun no_instance = run("proof check " + good);
  EXPECT_EQ(no_instance.code, 2) << no_instance.output;
  EXPECT_NE(no_instance.output.find("--instance INSTANCE"), std::string::npos) << no_instance.output;
  lines[k] = "claim optimal";
  const std::string broken = (scratch() / "broken.cert").string();
  std::ofstream(broken) << join(lines);
  const CommandRun syntax = run("proof check " + broken + " --instance " + fig3);
  EXPECT_EQ(syntax.code, 2) << syntax.output;
  EXPECT_NE(syntax.output.find(broken + ":" + std::to_string(k + 1) + ": expected `claim optimal <cost>`"),
            std::string::npos)
      << syntax.output;
  EXPECT_EQ(run("proof check " + (scratch() / "missing.cert").string() + " --instance " + fig3).code, 2);
  const std::string garbage = (scratch() / "garbage.json").string();
  std::ofstream(garbage) << "{ not json";
  EXPECT_EQ(run("proof check " + good + " --instance " + garbage).code, 2);
  const std::string other = (scratch() / "other.txt").string();
  std::ofstream(other) << "% nothing\nhello world\n";
  EXPECT_EQ(run("proof check " + other).code, 2);
  // Invalid and unreadable together: unreadable wins.
  EXPECT_EQ(run("proof check " + bad + " " + broken + " --instance " + fig3).code, 2);
}

TEST(ClearingCheckerCli, QcnProofsStillChecked) {
  const std::string gqr = (scratch() / "p.gqr").string();
  std::ofstream(gqr) << "2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n";
  const std::string proof = (scratch() / "p.proof").string();
  ASSERT_EQ(run("temporal solve " + gqr + " --proof " + proof).code, 0);
  const CommandRun r = run("proof check " + proof);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("#cyc: unsat proof valid"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace coba::proofs
