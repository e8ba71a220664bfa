#include "coba/solver/repair.hpp"
#include "coba/io/number.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "IpIpoptApplication.hpp"
#include "IpTNLP.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/schedule.hpp"
#include "coba/temporal/algebra.hpp"
#include "coba/temporal/network.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/solve.hpp"
#include "coba/temporal/stn.hpp"

namespace coba::solver {

const char* to_string(RepairStatus status) {
  switch (status) {
    case RepairStatus::Repaired: return "repaired";
    case RepairStatus::Infeasible: return "infeasible";
    case RepairStatus::Limit: return "limit";
    case RepairStatus::InvalidAllocation: return "invalid-allocation";
  }
  return "?";
}

std::string format_stats(const RepairStats& s) {
  return fmt::format(
      "nodes: {}\nqps: {}\npc_prunes: {}\nstn_prunes: {}\nbound_prunes: {}\npair_branches: {}\nhull_branches: {}\n"
      "candidates: {}\npolished: {}\nqp_failures: {}\nnumeric_rejects: {}\nseconds: {}\n",
      s.nodes, s.qps, s.pc_prunes, s.stn_prunes, s.bound_prunes, s.pair_branches, s.hull_branches, s.candidates,
      s.polished, s.qp_failures, s.numeric_rejects, io::human_number(s.seconds));
}

namespace {

using temporal::Relation;
using temporal::Sort;
using temporal::SortPair;
namespace allen = temporal::allen;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Two times within kEqualTol are equal; apart by kAmbiguousTol or more they
// differ. In between, a checker with a tolerance in that range may read them
// either way, so a relation must hold under both readings.
constexpr double kEqualTol = 1e-7;
constexpr double kAmbiguousTol = 5e-6;
// Times pinned from a QP solution may miss an equality by rounding; the small
// STNs built on them allow this much.
constexpr double kPinSlack = 1e-9;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// ---------------------------------------------------------------------------
// The solution tree of an allocation and its winners.

/// What the winner of one award fixes.
struct Winner {
  double duration = 1.0;
  double earliest = 0.0;
  std::string label;  ///< "the bid of r1", "the bid of r2 for r7", "the reserve"
  double cost = 0.0;
};

/// Invariants (when plan_allocation found no problem): award_of_node and
/// award_node are inverse; above[v] ⇔ v is a strict ancestor of an award;
/// chosen_child[v] >= 0 exactly for OR nodes above the cut; tree lists the
/// awarded and above nodes, parents before children.
struct Plan {
  std::vector<int> award_of_node;
  std::vector<char> above;
  std::vector<int> chosen_child;
  std::vector<int> tree;
  std::vector<int> award_node;
  std::vector<Winner> winners;
};

// Everything about the cut and the winners that moving times cannot fix.
std::vector<std::string> plan_allocation(const model::IndexedInstance& ix, const model::Allocation& alloc,
                                         Plan& plan) {
  const model::Instance& inst = *ix.source;
  std::vector<std::string> problems;
  const std::size_t n = ix.nodes.size();
  plan.award_of_node.assign(n, -1);
  plan.above.assign(n, 0);
  plan.chosen_child.assign(n, -1);
  std::vector<int> uses(inst.robots.size(), 0);
  auto robot_index = [&](const std::string& id) {
    const auto it = ix.ids.robot.find(id);
    return it == ix.ids.robot.end() ? -1 : it->second;
  };
  auto node_id = [&](int v) -> const std::string& { return inst.tree.nodes[at(v)].id; };
  for (std::size_t k = 0; k < alloc.awards.size(); ++k) {
    const model::Award& a = alloc.awards[k];
    const std::string where = fmt::format("award {} (node \"{}\")", k, a.node);
    plan.award_node.push_back(-1);
    plan.winners.emplace_back();
    const auto it = ix.ids.node.find(a.node);
    if (it == ix.ids.node.end()) {
      problems.push_back(where + ": unknown node");
      continue;
    }
    const int v = it->second;
    if (plan.award_of_node[at(v)] >= 0) {
      problems.push_back(fmt::format("{}: a second award on this node (award {} is on it)", where,
                                     plan.award_of_node[at(v)]));
      continue;
    }
    plan.award_of_node[at(v)] = static_cast<int>(k);
    plan.award_node[k] = v;
    if (!std::isfinite(a.start)) problems.push_back(where + ": the start is not a finite number");
    const model::IndexedNode& node = ix.nodes[at(v)];
    Winner& w = plan.winners[k];
    if (a.winner == model::WinnerKind::Reserve) {
      if (!a.robot.empty() || !a.executor.empty()) problems.push_back(where + ": a reserve award names no robot");
      if (node.reserve < 0) {
        problems.push_back(where + ": the auctioneer has no reserve for this node");
        continue;
      }
      const model::Reserve& r = inst.auction.reserves[at(node.reserve)];
      w = {r.duration, r.earliest_start, "the reserve", r.cost};
      continue;
    }
    const bool indirect = a.winner == model::WinnerKind::Indirect;
    const int relay = robot_index(a.robot);
    const int executor = indirect ? robot_index(a.executor) : -1;
    if (relay < 0) {
      problems.push_back(fmt::format("{}: unknown robot \"{}\"", where, a.robot));
      continue;
    }
    if (indirect && executor < 0) {
      problems.push_back(fmt::format("{}: unknown executor \"{}\"", where, a.executor));
      continue;
    }
    if (!indirect && !a.executor.empty()) {
      problems.push_back(where + ": a direct award names an executor");
      continue;
    }
    const model::IndexedBid* bid = nullptr;
    for (const int b : node.bids) {
      const model::IndexedBid& candidate = ix.bids[at(b)];
      if (candidate.robot == relay && candidate.executor == executor) bid = &candidate;
    }
    if (bid == nullptr) {
      problems.push_back(indirect ? fmt::format("{}: {} has no indirect bid for {} on this node", where, a.robot, a.executor)
                                  : fmt::format("{}: {} has no direct bid on this node", where, a.robot));
      continue;
    }
    if (!bid->valid) {
      problems.push_back(fmt::format("{}: the indirect bid of {} for {} is invalid ({} is in the auction's "
                                     "sub-network and bid directly)", where, a.robot, a.executor, a.executor));
    }
    if (indirect && inst.acquaintance.rows() > std::max(relay, executor) &&
        inst.acquaintance(relay, executor) <= 0.0) {
      problems.push_back(fmt::format("{}: {} has acquaintance 0 for {}", where, a.robot, a.executor));
    }
    const int doer = indirect ? executor : relay;
    if (node.kind == model::NodeKind::Leaf && !model::capable(ix, doer, v)) {
      problems.push_back(fmt::format("{}: {} is of type {}, which the leaf does not list", where,
                                     inst.robots[at(doer)].id, inst.robots[at(doer)].type));
    }
    ++uses[at(relay)];
    if (indirect) ++uses[at(executor)];
    w = {bid->duration, bid->earliest_start,
         indirect ? fmt::format("the bid of {} for {}", a.robot, a.executor) : fmt::format("the bid of {}", a.robot),
         bid->cost};
  }
  for (std::size_t r = 0; r < uses.size(); ++r) {
    if (uses[r] > 1) {
      problems.push_back(fmt::format("robot {} is the winner, relay or executor of {} awards", inst.robots[r].id, uses[r]));
    }
  }
  if (alloc.awards.empty()) problems.emplace_back("no awards: the root is not covered");
  for (std::size_t k = 0; k < plan.award_node.size(); ++k) {
    const int v = plan.award_node[k];
    if (v < 0) continue;
    for (int p = ix.nodes[at(v)].parent; p >= 0; p = ix.nodes[at(p)].parent) {
      if (plan.award_of_node[at(p)] >= 0) {
        problems.push_back(fmt::format("award {} (node \"{}\") is below the award on \"{}\"", k, node_id(v), node_id(p)));
      }
      plan.above[at(p)] = 1;
    }
  }
  auto on_tree = [&](int v) { return plan.award_of_node[at(v)] >= 0 || plan.above[at(v)] != 0; };
  for (const int v : ix.preorder) {
    if (!plan.above[at(v)]) continue;
    const model::IndexedNode& node = ix.nodes[at(v)];
    if (node.kind == model::NodeKind::And) {
      for (const int c : node.children) {
        if (!on_tree(c)) {
          problems.push_back(fmt::format("child \"{}\" of AND node \"{}\" has no award on or below it", node_id(c), node_id(v)));
        }
      }
    } else if (node.kind == model::NodeKind::Or) {
      std::vector<int> chosen;
      for (const int c : node.children) {
        if (on_tree(c)) chosen.push_back(c);
      }
      if (chosen.size() == 1) plan.chosen_child[at(v)] = chosen.front();
      if (chosen.size() > 1) {
        problems.push_back(fmt::format("OR node \"{}\" has awards under two children, \"{}\" and \"{}\"", node_id(v),
                                       node_id(chosen[0]), node_id(chosen[1])));
      }
    }
  }
  for (const int v : ix.preorder) {
    if (on_tree(v)) plan.tree.push_back(v);
  }
  for (const auto& [id, time] : alloc.milestones) {
    if (!ix.ids.milestone_owner.contains(id)) problems.push_back(fmt::format("unknown milestone \"{}\"", id));
    if (!std::isfinite(time)) problems.push_back(fmt::format("milestone \"{}\": the time is not a finite number", id));
  }
  return problems;
}

// ---------------------------------------------------------------------------
// The model: time points, the qualitative network, the fixed constraints.

/// The time `tp + offset`; tp 0 is the origin (time 0), so an absolute time t
/// is {0, t}.
struct Ref {
  int tp = 0;
  double offset = 0.0;
};

enum class VarKind { Node, Milestone, Time };

/// A variable of the qualitative network: a node on or above the cut (an
/// interval), a free milestone of an AND node above the cut, or an absolute
/// time (fixed milestones and the times of point constraints; a point).
/// Invariant: start == end for a point.
struct Var {
  VarKind kind = VarKind::Node;
  int node = -1;       ///< Node: the node; Milestone: the AND node owning it
  int milestone = -1;  ///< Milestone: index among its owner's milestones
  double time = 0.0;   ///< Time
  Ref start, end;
  std::string label;   ///< what it stands for, in messages and proof comments
};

/// A pair of variables (i < j) the schedule must satisfy, as given.
/// Invariants: input ⇒ relation is the intersection of the instance's
/// constraints on the pair (oriented i to j); reserve ⇒ both are reserve
/// awards (award_i, award_j) and the auctioneer needs travel_ij from i's
/// leaf to j's (travel_ji back).
struct InputPair {
  int i = 0, j = 0;
  bool input = false;
  Relation relation;
  std::string source;  ///< the constraints as written, for messages
  bool reserve = false;
  int award_i = -1, award_j = -1;
  double travel_ij = 0.0, travel_ji = 0.0;
};

enum class WhyKind {
  Duration, Earliest, Release, Deadline, OrSpan, OnlyChild, HullStart, HullEnd, FirstChild, LastChild,
  MilestoneWithin, Pair, Travel, NotNegative
};

/// Why a difference constraint is there (a, b: award, node or variable
/// indices, depending on the kind).
struct Why {
  WhyKind kind = WhyKind::Pair;
  int a = -1, b = -1;
  Relation relation;
  bool input = false;
};

Why because(WhyKind kind, int a = -1, int b = -1) {
  Why why;
  why.kind = kind;
  why.a = a;
  why.b = b;
  return why;
}

/// x_to - x_from <= bound.
struct Edge {
  int from = 0, to = 0;
  double bound = 0.0;
  Why why;
};

/// A point of a milestone that must lie within a node's interval.
struct Within {
  int point = 0;  ///< a Milestone or Time variable
  int node = 0;
};

struct Model {
  const model::IndexedInstance* ix = nullptr;
  const model::Allocation* alloc = nullptr;
  Plan plan;
  double gap = 0.0;
  int timepoints = 1;
  std::vector<int> start_tp, end_tp;  ///< per node, -1 off the tree
  std::vector<int> tp_var;            ///< per time point, -1 for the origin
  std::vector<std::string> tp_name;
  std::vector<Var> vars;
  std::vector<int> node_var;          ///< per node, -1 off the tree
  temporal::Network qcn;              ///< the network as built, before any reasoning
  std::vector<InputPair> pairs;
  std::map<std::pair<int, int>, int> pair_of;
  std::vector<Within> within;
  std::vector<Edge> base;             ///< constraints no choice changes
  std::vector<double> given;          ///< per award: the start in the input

  [[nodiscard]] const std::string& node_id(int v) const { return ix->source->tree.nodes[at(v)].id; }
  [[nodiscard]] bool is_milestone_tp(int tp) const {
    return tp > 0 && vars[at(tp_var[at(tp)])].kind == VarKind::Milestone;
  }
};

void add_edge(std::vector<Edge>& out, Ref from, Ref to, double bound, Why why) {
  // (x_to + off_to) - (x_from + off_from) <= bound.
  if (from.tp == to.tp) return;  // a comparison of constants (or of a point with itself)
  out.push_back({from.tp, to.tp, bound - to.offset + from.offset, why});
}

Ref start_of(const Model& m, int v) { return {m.start_tp[at(v)], 0.0}; }
Ref end_of(const Model& m, int v) { return {m.end_tp[at(v)], 0.0}; }

int time_var(Model& m, std::map<double, int>& times, double t, const std::string& what) {
  if (const auto it = times.find(t); it != times.end()) {
    if (!what.empty()) m.vars[at(it->second)].label += ", " + what;
    return it->second;
  }
  Var var;
  var.kind = VarKind::Time;
  var.time = t;
  var.start = var.end = {0, t};
  var.label = fmt::format("time {}", t) + (what.empty() ? "" : " (" + what + ")");
  m.vars.push_back(var);
  times[t] = static_cast<int>(m.vars.size() - 1);
  return times[t];
}

double shortest_duration(const Plan& plan) {
  double d = kInf;
  for (const Winner& w : plan.winners) d = std::min(d, w.duration);
  return d;
}

/// Builds everything but the plan (already made, without problems).
void build_model(Model& m, const RepairOptions& options) {
  const model::IndexedInstance& ix = *m.ix;
  const model::Instance& inst = *ix.source;
  const Plan& plan = m.plan;
  const temporal::Algebra& alg = temporal::algebra();
  m.gap = std::max(options.margin * std::min(1.0, shortest_duration(plan)), kMinimumGap);
  const std::size_t n = ix.nodes.size();
  m.start_tp.assign(n, -1);
  m.end_tp.assign(n, -1);
  m.node_var.assign(n, -1);
  m.tp_var.assign(1, -1);
  m.tp_name.assign(1, "time 0");
  auto new_tp = [&](std::string name, int var) {
    m.tp_name.push_back(std::move(name));
    m.tp_var.push_back(var);
    return m.timepoints++;
  };
  for (const int v : plan.tree) {
    const int var = static_cast<int>(m.vars.size());
    Var node_var;
    node_var.kind = VarKind::Node;
    node_var.node = v;
    node_var.label = "node " + m.node_id(v);
    m.start_tp[at(v)] = new_tp(m.node_id(v) + ".start", var);
    m.end_tp[at(v)] = new_tp(m.node_id(v) + ".end", var);
    node_var.start = start_of(m, v);
    node_var.end = end_of(m, v);
    m.vars.push_back(node_var);
    m.node_var[at(v)] = var;
  }
  // Milestones of AND nodes above the cut: free ones are variables, fixed
  // ones absolute times; every one lies within its node.
  std::map<double, int> times;
  auto is_above_and = [&](int v) { return plan.above[at(v)] && ix.nodes[at(v)].kind == model::NodeKind::And; };
  std::vector<std::vector<int>> milestone_var(n);
  for (const int v : plan.tree) {
    if (!is_above_and(v)) continue;
    const auto& milestones = inst.tree.nodes[at(v)].milestones;
    for (std::size_t k = 0; k < milestones.size(); ++k) {
      int var = -1;
      if (milestones[k].at) {
        var = time_var(m, times, *milestones[k].at, "milestone " + milestones[k].id);
      } else {
        var = static_cast<int>(m.vars.size());
        Var point;
        point.kind = VarKind::Milestone;
        point.node = v;
        point.milestone = static_cast<int>(k);
        point.label = "milestone " + milestones[k].id;
        const int tp = new_tp(milestones[k].id, var);
        point.start = point.end = {tp, 0.0};
        m.vars.push_back(point);
      }
      milestone_var[at(v)].push_back(var);
      m.within.push_back({var, v});
    }
  }
  for (const int v : plan.tree) {
    if (!is_above_and(v)) continue;
    for (const model::IndexedPointConstraint& c : ix.nodes[at(v)].point_constraints) {
      if (c.milestone < 0) (void)time_var(m, times, c.time, "");
    }
  }

  // The qualitative network.
  std::vector<Sort> sorts;
  for (const Var& var : m.vars) sorts.push_back(var.kind == VarKind::Node ? Sort::Interval : Sort::Point);
  m.qcn = temporal::make_network(sorts, inst.name.empty() ? "repair" : inst.name + " (repair)");
  temporal::Network& q = m.qcn;
  auto constrain = [&](int i, int j, Relation rel) {
    // An empty relation is kept: the proof starts from it.
    (void)temporal::constrain(q, i, j, rel);
  };
  auto note_pair = [&](int i, int j, Relation rel) -> InputPair& {
    if (i > j) {
      rel = alg.converse(rel, q.pair(i, j));
      std::swap(i, j);
    }
    const auto key = std::make_pair(i, j);
    auto it = m.pair_of.find(key);
    if (it == m.pair_of.end()) {
      InputPair p;
      p.i = i;
      p.j = j;
      p.relation = Relation::universal(q.pair(i, j));
      m.pairs.push_back(p);
      it = m.pair_of.emplace(key, static_cast<int>(m.pairs.size() - 1)).first;
    }
    InputPair& p = m.pairs[at(it->second)];
    p.relation &= rel;
    return p;
  };
  const Relation part_of = Relation::basic(allen::kStarts) | Relation::basic(allen::kDuring) |
                           Relation::basic(allen::kFinishes) | Relation::basic(allen::kEquals);
  const Relation same = Relation::basic(allen::kEquals);
  const Relation within_point = Relation::basic(1) | Relation::basic(2) | Relation::basic(3);  // point s d f interval
  for (const int v : plan.tree) {
    if (!plan.above[at(v)]) continue;
    const model::IndexedNode& node = ix.nodes[at(v)];
    if (node.kind == model::NodeKind::Or) {
      constrain(m.node_var[at(plan.chosen_child[at(v)])], m.node_var[at(v)], same);
      continue;
    }
    for (const int c : node.children) {
      constrain(m.node_var[at(c)], m.node_var[at(v)], node.children.size() == 1 ? same : part_of);
    }
  }
  for (const Within& w : m.within) constrain(w.point, m.node_var[at(w.node)], within_point);
  for (const auto& [t1, v1] : times) {
    for (const auto& [t2, v2] : times) {
      if (t1 < t2) constrain(v1, v2, Relation::basic(0));  // <
    }
  }
  for (const int v : plan.tree) {
    if (!is_above_and(v)) continue;
    const model::TaskNode& source = inst.tree.nodes[at(v)];
    const model::IndexedNode& node = ix.nodes[at(v)];
    for (std::size_t k = 0; k < node.interval_constraints.size(); ++k) {
      const model::IndexedConstraint& c = node.interval_constraints[k];
      const int i = m.node_var[at(c.first)], j = m.node_var[at(c.second)];
      constrain(i, j, c.relation);
      InputPair& p = note_pair(i, j, c.relation);
      p.input = true;
      p.source += fmt::format("{}{} {{{}}} {} (constraint of {})", p.source.empty() ? "" : "; ", m.node_id(c.first),
                              temporal::relation_names(c.relation, temporal::kIntervalInterval), m.node_id(c.second),
                              m.node_id(v));
    }
    for (std::size_t k = 0; k < node.point_constraints.size(); ++k) {
      const model::IndexedPointConstraint& c = node.point_constraints[k];
      const int i = m.node_var[at(c.node)];
      const int j = c.milestone >= 0 ? milestone_var[at(v)][at(c.milestone)] : times.at(c.time);
      constrain(i, j, c.relation);
      InputPair& p = note_pair(i, j, c.relation);
      p.input = true;
      const std::string point = c.milestone >= 0 ? source.milestones[at(c.milestone)].id : fmt::format("{}", c.time);
      p.source += fmt::format("{}{} {{{}}} {} (point constraint of {})", p.source.empty() ? "" : "; ", m.node_id(c.node),
                              temporal::relation_names(c.relation, temporal::kIntervalPoint), point, m.node_id(v));
    }
  }
  // The auctioneer's reserve awards, one after another with travel between.
  std::vector<int> reserve_awards;
  for (std::size_t k = 0; k < m.alloc->awards.size(); ++k) {
    if (m.alloc->awards[k].winner == model::WinnerKind::Reserve) reserve_awards.push_back(static_cast<int>(k));
  }
  for (std::size_t x = 0; x < reserve_awards.size(); ++x) {
    for (std::size_t y = x + 1; y < reserve_awards.size(); ++y) {
      const int a = reserve_awards[x], b = reserve_awards[y];
      const int va = plan.award_node[at(a)], vb = plan.award_node[at(b)];
      const double travel = model::reserve_travel(ix, va, vb), back = model::reserve_travel(ix, vb, va);
      // a then b: before, or meets when no travel is needed; or b then a.
      Relation apart = Relation::basic(allen::kBefore) | Relation::basic(allen::kAfter);
      if (travel <= 0.0) apart |= Relation::basic(allen::kMeets);
      if (back <= 0.0) apart |= Relation::basic(allen::kMetBy);
      const int i = m.node_var[at(va)], j = m.node_var[at(vb)];
      constrain(i, j, apart);
      InputPair& p = note_pair(i, j, Relation::universal(temporal::kIntervalInterval));
      const bool swapped = p.i != i;
      p.reserve = true;
      p.award_i = swapped ? b : a;
      p.award_j = swapped ? a : b;
      p.travel_ij = swapped ? back : travel;
      p.travel_ji = swapped ? travel : back;
    }
  }

  // Constraints no choice changes.
  std::vector<Edge>& e = m.base;
  for (std::size_t k = 0; k < plan.award_node.size(); ++k) {
    const int v = plan.award_node[k];
    const Winner& w = plan.winners[k];
    const int award = static_cast<int>(k);
    add_edge(e, start_of(m, v), end_of(m, v), w.duration, because(WhyKind::Duration, award));
    add_edge(e, end_of(m, v), start_of(m, v), -w.duration, because(WhyKind::Duration, award));
    add_edge(e, start_of(m, v), Ref{}, -w.earliest, because(WhyKind::Earliest, award));
    m.given.push_back(m.alloc->awards[k].start);
  }
  for (const int v : plan.tree) {
    const model::Window& window = inst.tree.nodes[at(v)].window;
    if (window.release) add_edge(e, start_of(m, v), Ref{}, -*window.release, because(WhyKind::Release, v));
    if (window.deadline) add_edge(e, Ref{}, end_of(m, v), *window.deadline, because(WhyKind::Deadline, v));
    if (!plan.above[at(v)]) continue;
    const model::IndexedNode& node = ix.nodes[at(v)];
    const bool spans_one = node.kind == model::NodeKind::Or || node.children.size() == 1;
    if (spans_one) {
      const int c = node.kind == model::NodeKind::Or ? plan.chosen_child[at(v)] : node.children.front();
      const WhyKind why = node.kind == model::NodeKind::Or ? WhyKind::OrSpan : WhyKind::OnlyChild;
      add_edge(e, start_of(m, c), start_of(m, v), 0.0, because(why, v, c));
      add_edge(e, start_of(m, v), start_of(m, c), 0.0, because(why, v, c));
      add_edge(e, end_of(m, c), end_of(m, v), 0.0, because(why, v, c));
      add_edge(e, end_of(m, v), end_of(m, c), 0.0, because(why, v, c));
      continue;
    }
    // The hull, relaxed: v starts no later and ends no earlier than each
    // child. Which child attains it is a choice (FirstChild, LastChild).
    for (const int c : node.children) {
      add_edge(e, start_of(m, c), start_of(m, v), 0.0, because(WhyKind::HullStart, v, c));
      add_edge(e, end_of(m, v), end_of(m, c), 0.0, because(WhyKind::HullEnd, v, c));
    }
  }
  for (const Within& w : m.within) {
    const Var& point = m.vars[at(w.point)];
    add_edge(e, point.start, start_of(m, w.node), 0.0, because(WhyKind::MilestoneWithin, w.point, w.node));
    add_edge(e, end_of(m, w.node), point.start, 0.0, because(WhyKind::MilestoneWithin, w.point, w.node));
  }
}

// ---------------------------------------------------------------------------
// Relations as endpoint comparisons.

/// Bits 3k..3k+2 of an endpoint projection (k = x- y-, x- y+, x+ y-, x+ y+):
/// which of <, =, > occur.
unsigned comparison(std::uint16_t projection, unsigned k) { return (projection >> (3 * k)) & 7U; }

/// A relation equal to the conjunction of its endpoint projections, none of
/// them ≠: exactly what a set of difference constraints expresses.
bool is_convex(Relation rel, SortPair pair) {
  const temporal::Algebra& alg = temporal::algebra();
  const std::uint16_t proj = alg.endpoint_projection(rel, pair);
  for (unsigned k = 0; k < 4; ++k) {
    if (comparison(proj, k) == 5U) return false;  // < or >
  }
  for (int b = 0; b < temporal::basic_count(pair); ++b) {
    if (rel.has(b)) continue;
    const std::uint16_t pb = alg.endpoint_projection(Relation::basic(b), pair);
    if ((pb & ~proj & 0x0FFFU) == 0) return false;  // b meets every projection yet is not in rel
  }
  return true;
}

/// A cover of rel by convex pieces, first fit over its basic relations, most
/// generic first.
std::vector<Relation> convex_pieces(Relation rel, SortPair pair) {
  std::vector<Relation> pieces;
  for (const Relation b : temporal::algebra().basics_most_generic_first(rel, pair)) {
    bool placed = false;
    for (Relation& piece : pieces) {
      if (is_convex(piece | b, pair)) {
        piece |= b;
        placed = true;
        break;
      }
    }
    if (!placed) pieces.push_back(b);
  }
  return pieces;
}

constexpr Relation kFirstThenSecond = Relation::basic(allen::kBefore) | Relation::basic(allen::kMeets);
constexpr Relation kSecondThenFirst = Relation::basic(allen::kAfter) | Relation::basic(allen::kMetBy);

/// The reserve pair's order: 1 (i first), -1 (j first) or 0 (undecided).
int reserve_order(Relation current) {
  if (kFirstThenSecond.contains(current)) return 1;
  if (kSecondThenFirst.contains(current)) return -1;
  return 0;
}

bool needs_split(const Model& m, const InputPair& p, Relation current) {
  if (p.reserve && reserve_order(current) == 0) return true;
  return p.input && !is_convex(current, m.qcn.pair(p.i, p.j));
}

std::vector<Relation> split_pieces(const Model& m, const InputPair& p, Relation current) {
  if (p.reserve && reserve_order(current) == 0) {
    std::vector<Relation> pieces;
    for (const Relation side : {current & kFirstThenSecond, current & kSecondThenFirst}) {
      if (!side.empty()) pieces.push_back(side);
    }
    return pieces;
  }
  return convex_pieces(current, m.qcn.pair(p.i, p.j));
}

/// Which readings of a - b a checker with a tolerance in [kEqualTol,
/// kAmbiguousTol] can make (bit 0 <, 1 =, 2 >).
unsigned readings(double a, double b) {
  const double d = a - b;
  if (std::abs(d) <= kEqualTol) return 2U;
  const unsigned side = d < 0.0 ? 1U : 4U;
  return std::abs(d) < kAmbiguousTol ? (side | 2U) : side;
}

/// True when the endpoints satisfy rel under every such reading.
bool holds(Relation rel, SortPair pair, double x_lo, double x_hi, double y_lo, double y_hi) {
  const temporal::Algebra& alg = temporal::algebra();
  const std::array<unsigned, 4> seen{readings(x_lo, y_lo), readings(x_lo, y_hi), readings(x_hi, y_lo),
                                     readings(x_hi, y_hi)};
  bool some = false;
  for (int b = 0; b < temporal::basic_count(pair); ++b) {
    const std::uint16_t pb = alg.endpoint_projection(Relation::basic(b), pair);
    bool fits = true;
    for (unsigned k = 0; k < 4; ++k) fits = fits && (comparison(pb, k) & seen[k]) != 0;
    if (!fits) continue;
    some = true;
    if (!rel.has(b)) return false;
  }
  return some;
}

// ---------------------------------------------------------------------------
// The constraints of one search node.

/// Per AND node above the cut with two or more children: the child chosen to
/// start it (first) and to end it (last), or -1 while undecided.
struct Decisions {
  std::vector<int> first, last;
};

std::vector<Edge> node_edges(const Model& m, const temporal::Network& net, const Decisions& dec) {
  const temporal::Algebra& alg = temporal::algebra();
  std::vector<Edge> edges = m.base;
  const int n = net.size();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Relation r = net.at(i, j);
      const SortPair pair = net.pair(i, j);
      if (r == Relation::universal(pair)) continue;
      const Var& x = m.vars[at(i)];
      const Var& y = m.vars[at(j)];
      if (x.kind == VarKind::Time && y.kind == VarKind::Time) continue;
      const auto found = m.pair_of.find({i, j});
      const InputPair* p = found == m.pair_of.end() ? nullptr : &m.pairs[at(found->second)];
      // Strictness gets the gap only where the instance asks for it; a
      // derived relation keeps its (implied) order without a separation.
      const bool input = p != nullptr && p->input;
      const std::uint16_t proj = alg.endpoint_projection(r, pair);
      for (unsigned k = 0; k < 4; ++k) {
        const Ref a = (k >> 1U) == 0 ? x.start : x.end;
        const Ref b = (k & 1U) == 0 ? y.start : y.end;
        const unsigned c = comparison(proj, k);
        Why why = because(WhyKind::Pair, i, j);
        why.relation = r;
        why.input = input;
        if ((c & 4U) == 0) add_edge(edges, b, a, c == 1U && input ? -m.gap : 0.0, why);  // a <= b (a < b)
        if ((c & 1U) == 0) add_edge(edges, a, b, c == 4U && input ? -m.gap : 0.0, why);  // b <= a (b < a)
      }
      if (p != nullptr && p->reserve) {
        const int order = reserve_order(r);
        const Why why = because(WhyKind::Travel, order > 0 ? p->award_i : p->award_j, order > 0 ? p->award_j : p->award_i);
        if (order > 0) add_edge(edges, y.start, x.end, -p->travel_ij, why);  // y.start - x.end >= travel
        if (order < 0) add_edge(edges, x.start, y.end, -p->travel_ji, why);
      }
    }
  }
  for (std::size_t v = 0; v < dec.first.size(); ++v) {
    const int node = static_cast<int>(v);
    if (dec.first[v] >= 0) {
      add_edge(edges, start_of(m, node), start_of(m, dec.first[v]), 0.0, because(WhyKind::FirstChild, node, dec.first[v]));
    }
    if (dec.last[v] >= 0) {
      add_edge(edges, end_of(m, dec.last[v]), end_of(m, node), 0.0, because(WhyKind::LastChild, node, dec.last[v]));
    }
  }
  return edges;
}

temporal::Stn to_stn(int nodes, const std::vector<Edge>& edges) {
  temporal::Stn stn;
  stn.nodes = nodes;
  stn.constraints.reserve(edges.size());
  for (const Edge& e : edges) stn.constraints.push_back({e.from, e.to, e.bound, false});
  return stn;
}

/// The edges of a negative cycle of solve_stn (its implicit "tp >= origin"
/// constraints made explicit).
std::vector<Edge> cycle_edges(const std::vector<Edge>& edges, const std::vector<std::size_t>& cycle) {
  std::vector<Edge> out;
  for (const std::size_t k : cycle) {
    if (k < edges.size()) {
      out.push_back(edges[k]);
    } else {
      const int tp = static_cast<int>(k - edges.size()) + 1;
      out.push_back({tp, 0, 0.0, because(WhyKind::NotNegative, tp)});
    }
  }
  return out;
}

// ---------------------------------------------------------------------------
// Checking a schedule against the real constraints.

/// Invariant: feasible ⇒ tp_time holds every time point (node endpoints from
/// the award starts through the hulls; free milestones from a small STN) and
/// every constraint holds under every reading a checker may make.
struct ScheduleCheck {
  bool feasible = false;
  std::vector<double> tp_time;
  std::vector<int> involved;        ///< variables of violated constraints
  std::vector<int> violated_pairs;  ///< indices into Model::pairs
  std::string violation;            ///< the first one, in words
};

ScheduleCheck check_schedule(const Model& m, const std::vector<Edge>& edges, const std::vector<double>& starts) {
  const model::IndexedInstance& ix = *m.ix;
  const model::Instance& inst = *ix.source;
  ScheduleCheck out;
  out.tp_time.assign(at(m.timepoints), 0.0);
  std::vector<double>& t = out.tp_time;
  for (auto it = m.plan.tree.rbegin(); it != m.plan.tree.rend(); ++it) {
    const int v = *it;
    double s = 0.0, f = 0.0;
    if (const int k = m.plan.award_of_node[at(v)]; k >= 0) {
      s = starts[at(k)];
      f = s + m.plan.winners[at(k)].duration;
    } else if (ix.nodes[at(v)].kind == model::NodeKind::Or) {
      const int c = m.plan.chosen_child[at(v)];
      s = t[at(m.start_tp[at(c)])];
      f = t[at(m.end_tp[at(c)])];
    } else {
      s = kInf;
      f = -kInf;
      for (const int c : ix.nodes[at(v)].children) {
        s = std::min(s, t[at(m.start_tp[at(c)])]);
        f = std::max(f, t[at(m.end_tp[at(c)])]);
      }
    }
    t[at(m.start_tp[at(v)])] = s;
    t[at(m.end_tp[at(v)])] = f;
  }
  auto violate = [&](std::string what, std::initializer_list<int> vars) {
    if (out.violation.empty()) out.violation = std::move(what);
    for (const int var : vars) out.involved.push_back(var);
  };

  // Free milestones: the earliest times that meet this node's constraints
  // with every node endpoint pinned (the given times, when they fit).
  std::vector<int> local(at(m.timepoints), -1);
  std::vector<int> milestone_tps;
  for (int tp = 1; tp < m.timepoints; ++tp) {
    if (m.is_milestone_tp(tp)) {
      local[at(tp)] = static_cast<int>(milestone_tps.size()) + 1;
      milestone_tps.push_back(tp);
    }
  }
  if (!milestone_tps.empty()) {
    temporal::Stn stn;
    stn.nodes = static_cast<int>(milestone_tps.size()) + 1;
    std::vector<std::size_t> origin;  // per STN constraint: the edge it came from
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const Edge& e = edges[k];
      const bool free_from = local[at(e.from)] > 0, free_to = local[at(e.to)] > 0;
      if (!free_from && !free_to) continue;
      const double pinned_from = free_from ? 0.0 : t[at(e.from)];
      const double pinned_to = free_to ? 0.0 : t[at(e.to)];
      stn.constraints.push_back({free_from ? local[at(e.from)] : 0, free_to ? local[at(e.to)] : 0,
                                 e.bound + pinned_from - pinned_to, false});
      origin.push_back(k);
    }
    const std::size_t own = stn.constraints.size();
    temporal::Stn preferring = stn;
    for (const int tp : milestone_tps) {
      const Var& var = m.vars[at(m.tp_var[at(tp)])];
      const std::string& id = inst.tree.nodes[at(var.node)].milestones[at(var.milestone)].id;
      if (const auto it = m.alloc->milestones.find(id); it != m.alloc->milestones.end()) {
        preferring.constraints.push_back({0, local[at(tp)], it->second, false});
        preferring.constraints.push_back({local[at(tp)], 0, -it->second, false});
      }
    }
    // The given times if they fit, else the earliest; exactly if possible,
    // else with the pinned times' rounding allowed for.
    temporal::StnResult solved = temporal::solve_stn(preferring);
    if (!solved.consistent && preferring.constraints.size() > own) solved = temporal::solve_stn(stn);
    if (!solved.consistent) {
      temporal::Stn slack = stn;
      for (std::size_t k = 0; k < own; ++k) slack.constraints[k].bound += kPinSlack;
      solved = temporal::solve_stn(slack);
    }
    if (!solved.consistent) {
      violate("no time for the free milestones fits the node intervals", {});
      for (const std::size_t k : solved.negative_cycle) {
        if (k >= origin.size()) continue;
        const Edge& e = edges[origin[k]];
        for (const int tp : {e.from, e.to}) {
          if (tp > 0) out.involved.push_back(m.tp_var[at(tp)]);
        }
      }
      return out;
    }
    for (const int tp : milestone_tps) t[at(tp)] = solved.times[at(local[at(tp)])];
  }
  auto value = [&](Ref r) { return (r.tp == 0 ? 0.0 : t[at(r.tp)]) + r.offset; };

  for (std::size_t k = 0; k < m.plan.award_node.size(); ++k) {
    const int v = m.plan.award_node[k];
    if (starts[k] < m.plan.winners[k].earliest - kEqualTol) {
      violate(fmt::format("{} starts at {}, before {}", m.node_id(v), starts[k], m.plan.winners[k].earliest),
              {m.node_var[at(v)]});
    }
  }
  for (const int v : m.plan.tree) {
    const model::Window& w = inst.tree.nodes[at(v)].window;
    if (w.release && t[at(m.start_tp[at(v)])] < *w.release - kEqualTol) {
      violate(fmt::format("{} starts before its release {}", m.node_id(v), *w.release), {m.node_var[at(v)]});
    }
    if (w.deadline && t[at(m.end_tp[at(v)])] > *w.deadline + kEqualTol) {
      violate(fmt::format("{} ends after its deadline {}", m.node_id(v), *w.deadline), {m.node_var[at(v)]});
    }
  }
  for (const Within& w : m.within) {
    const double p = value(m.vars[at(w.point)].start);
    if (p < t[at(m.start_tp[at(w.node)])] - kEqualTol || p > t[at(m.end_tp[at(w.node)])] + kEqualTol) {
      violate(fmt::format("{} is outside {}", m.vars[at(w.point)].label, m.node_id(w.node)),
              {w.point, m.node_var[at(w.node)]});
    }
  }
  for (std::size_t k = 0; k < m.pairs.size(); ++k) {
    const InputPair& p = m.pairs[k];
    const Var& x = m.vars[at(p.i)];
    const Var& y = m.vars[at(p.j)];
    bool ok = true;
    if (p.input) {
      ok = holds(p.relation, m.qcn.pair(p.i, p.j), value(x.start), value(x.end), value(y.start), value(y.end));
    }
    if (ok && p.reserve) {
      ok = value(y.start) - value(x.end) >= p.travel_ij - kEqualTol ||
           value(x.start) - value(y.end) >= p.travel_ji - kEqualTol;
    }
    if (!ok) {
      violate(p.input ? "violated: " + p.source : "reserve awards overlap: " + x.label + ", " + y.label, {p.i, p.j});
      out.violated_pairs.push_back(static_cast<int>(k));
    }
  }
  out.feasible = out.violation.empty();
  return out;
}

// ---------------------------------------------------------------------------
// The QP of a search node, solved with Ipopt.

/// min Σ weight_c (y_c - target_c)² subject to lower_c <= y_c <= upper_c and
/// lower <= y_j - y_i <= upper for each row. Invariant: weight > 0.
struct QpProblem {
  std::vector<double> weight, target, lower, upper;
  struct Row {
    int i = 0, j = 0;
    double lower = -kInf, upper = kInf;
  };
  std::vector<Row> rows;
};

constexpr double kIpoptInfinity = 1e20;  // beyond Ipopt's ±1e19 "no bound"

double finite_or(double x) { return std::isfinite(x) ? x : (x > 0 ? kIpoptInfinity : -kIpoptInfinity); }

class ProjectionNlp final : public Ipopt::TNLP {
 public:
  ProjectionNlp(const QpProblem& problem, std::vector<double>& solution, bool& solved)
      : p_(problem), solution_(solution), solved_(solved) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(p_.weight.size());
    m = static_cast<Ipopt::Index>(p_.rows.size());
    nnz_jac_g = 2 * m;
    nnz_h_lag = n;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index c = 0; c < n; ++c) {
      x_l[c] = finite_or(p_.lower[at(c)]);
      x_u[c] = finite_or(p_.upper[at(c)]);
    }
    for (Ipopt::Index r = 0; r < m; ++r) {
      g_l[r] = finite_or(p_.rows[at(r)].lower);
      g_u[r] = finite_or(p_.rows[at(r)].upper);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool /*init_z*/, Ipopt::Number* /*z_L*/,
                          Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/, bool /*init_lambda*/,
                          Ipopt::Number* /*lambda*/) override {
    if (!init_x) return true;
    for (Ipopt::Index c = 0; c < n; ++c) x[c] = std::clamp(p_.target[at(c)], p_.lower[at(c)], p_.upper[at(c)]);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Number& obj_value) override {
    obj_value = 0.0;
    for (Ipopt::Index c = 0; c < n; ++c) {
      const double d = x[c] - p_.target[at(c)];
      obj_value += p_.weight[at(c)] * d * d;
    }
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Number* grad_f) override {
    for (Ipopt::Index c = 0; c < n; ++c) grad_f[c] = 2.0 * p_.weight[at(c)] * (x[c] - p_.target[at(c)]);
    return true;
  }
  bool eval_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m, Ipopt::Number* g) override {
    for (Ipopt::Index r = 0; r < m; ++r) g[r] = x[p_.rows[at(r)].j] - x[p_.rows[at(r)].i];
    return true;
  }
  bool eval_jac_g(Ipopt::Index /*n*/, const Ipopt::Number* /*x*/, bool /*new_x*/, Ipopt::Index m,
                  Ipopt::Index /*nele_jac*/, Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    for (Ipopt::Index r = 0; r < m; ++r) {
      if (values == nullptr) {
        iRow[2 * r] = r;
        jCol[2 * r] = p_.rows[at(r)].i;
        iRow[2 * r + 1] = r;
        jCol[2 * r + 1] = p_.rows[at(r)].j;
      } else {
        values[2 * r] = -1.0;
        values[2 * r + 1] = 1.0;
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* /*x*/, bool /*new_x*/, Ipopt::Number obj_factor, Ipopt::Index /*m*/,
              const Ipopt::Number* /*lambda*/, bool /*new_lambda*/, Ipopt::Index /*nele_hess*/, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    for (Ipopt::Index c = 0; c < n; ++c) {
      if (values == nullptr) {
        iRow[c] = c;
        jCol[c] = c;
      } else {
        values[c] = 2.0 * obj_factor * p_.weight[at(c)];
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* /*z_L*/, const Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/,
                         const Ipopt::Number* /*g*/, const Ipopt::Number* /*lambda*/, Ipopt::Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/, Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    solved_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    solution_.assign(x, x + n);
  }

 private:
  const QpProblem& p_;
  std::vector<double>& solution_;
  bool& solved_;
};

double qp_objective(const QpProblem& p, const std::vector<double>& y) {
  double sum = 0.0;
  for (std::size_t c = 0; c < y.size(); ++c) sum += p.weight[c] * (y[c] - p.target[c]) * (y[c] - p.target[c]);
  return sum;
}

bool qp_feasible(const QpProblem& p, const std::vector<double>& y, double tol) {
  auto within = [tol](double v, double lo, double hi) {
    return v >= lo - tol * (1.0 + std::abs(lo)) && v <= hi + tol * (1.0 + std::abs(hi));
  };
  for (std::size_t c = 0; c < y.size(); ++c) {
    if (!within(y[c], p.lower[c], p.upper[c])) return false;
  }
  for (const QpProblem::Row& r : p.rows) {
    if (!within(y[at(r.j)] - y[at(r.i)], r.lower, r.upper)) return false;
  }
  return true;
}

/// The interior point Ipopt returns is within its tolerance of the optimum;
/// projecting the target onto the constraints active there makes it exact
/// (equalities to the last bit), which is then kept if it is feasible and no
/// worse.
bool polish(const QpProblem& p, std::vector<double>& y) {
  constexpr double kActive = 1e-6;
  const auto n = static_cast<Eigen::Index>(y.size());
  std::vector<std::pair<Eigen::VectorXd, double>> active;
  auto is_active = [](double v, double bound) { return std::isfinite(bound) && std::abs(v - bound) <= kActive * (1.0 + std::abs(bound)); };
  // In z = sqrt(w) y the objective is the plain distance to sqrt(w) target.
  Eigen::VectorXd scale(n), z0(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    scale(c) = std::sqrt(p.weight[at(static_cast<int>(c))]);
    z0(c) = scale(c) * p.target[at(static_cast<int>(c))];
  }
  for (Eigen::Index c = 0; c < n; ++c) {
    for (const double bound : {p.lower[at(static_cast<int>(c))], p.upper[at(static_cast<int>(c))]}) {
      if (!is_active(y[at(static_cast<int>(c))], bound)) continue;
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      row(c) = 1.0 / scale(c);
      active.emplace_back(row, bound);
      break;
    }
  }
  for (const QpProblem::Row& r : p.rows) {
    const double g = y[at(r.j)] - y[at(r.i)];
    for (const double bound : {r.lower, r.upper}) {
      if (!is_active(g, bound)) continue;
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      row(r.j) = 1.0 / scale(r.j);
      row(r.i) = -1.0 / scale(r.i);
      active.emplace_back(row, bound);
      break;
    }
  }
  Eigen::VectorXd z = z0;
  if (!active.empty()) {
    Eigen::MatrixXd a(static_cast<Eigen::Index>(active.size()), n);
    Eigen::VectorXd b(static_cast<Eigen::Index>(active.size()));
    for (std::size_t k = 0; k < active.size(); ++k) {
      a.row(static_cast<Eigen::Index>(k)) = active[k].first.transpose();
      b(static_cast<Eigen::Index>(k)) = active[k].second;
    }
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
    z = z0 + cod.solve(b - a * z0);  // the least-norm correction onto {a z = b}
  }
  std::vector<double> polished(y.size());
  for (Eigen::Index c = 0; c < n; ++c) polished[at(static_cast<int>(c))] = z(c) / scale(c);
  if (!qp_feasible(p, polished, 1e-12)) return false;
  const double before = qp_objective(p, y), after = qp_objective(p, polished);
  if (after > before + 1e-9 * (1.0 + before)) return false;
  y = std::move(polished);
  return true;
}

/// One Ipopt application for every QP of a repair, created on first use.
class QpSolver {
 public:
  QpSolver() : app_(IpoptApplicationFactory()) {
    Ipopt::OptionsList& o = *app_->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");  // no banner
    o.SetNumericValue("tol", 1e-10);
    o.SetNumericValue("bound_relax_factor", 1e-10);
    o.SetStringValue("hessian_constant", "yes");
    o.SetStringValue("jac_c_constant", "yes");
    o.SetStringValue("jac_d_constant", "yes");
    // Measured on these small QPs: the monotone barrier update and a small
    // MUMPS workspace take a third of the time of the adaptive one and the
    // default 1000 % extra workspace (allocated afresh for every solve).
    o.SetStringValue("mu_strategy", "monotone");
    o.SetIntegerValue("mumps_mem_percent", 10);
    ready_ = app_->Initialize("") == Ipopt::Solve_Succeeded;  // "": read no ipopt.opt
  }

  /// False when Ipopt did not converge. A target that meets every
  /// constraint is its own projection: no Ipopt run (and no QP counted).
  bool solve(const QpProblem& p, std::vector<double>& y, RepairStats& stats) {
    if (qp_feasible(p, p.target, 0.0)) {
      y = p.target;
      return true;
    }
    if (!ready_) return false;
    ++stats.qps;
    bool solved = false;
    const Ipopt::SmartPtr<Ipopt::TNLP> nlp = new ProjectionNlp(p, y, solved);
    const Ipopt::ApplicationReturnStatus status = app_->OptimizeTNLP(nlp);
    if (!solved || (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level)) return false;
    if (polish(p, y)) ++stats.polished;
    return true;
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  bool ready_ = false;
};

/// A QP value (the lower bound of everything below the node) and its award
/// starts.
struct QpOutcome {
  bool ok = false;
  double objective = 0.0;
  std::vector<double> starts;
};

/// The QP over the award starts: the node's difference constraints projected
/// onto them (all-pairs shortest paths), awards tied by equalities merged.
QpOutcome solve_node_qp(const Model& m, const std::vector<Edge>& edges, QpSolver& solver, RepairStats& stats) {
  const auto n = at(m.timepoints);
  std::vector<double> d(n * n, kInf);  // d[i*n+j]: tightest bound on x_j - x_i
  for (std::size_t i = 0; i < n; ++i) d[i * n + i] = 0.0;
  for (const Edge& e : edges) d[at(e.from) * n + at(e.to)] = std::min(d[at(e.from) * n + at(e.to)], e.bound);
  for (std::size_t v = 1; v < n; ++v) d[v * n] = std::min(d[v * n], 0.0);  // every time point is at or after 0
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const double ik = d[i * n + k];
      if (ik == kInf) continue;
      for (std::size_t j = 0; j < n; ++j) {
        const double via = ik + d[k * n + j];
        if (via < d[i * n + j]) d[i * n + j] = via;
      }
    }
  }
  QpOutcome out;
  for (std::size_t i = 0; i < n; ++i) {
    if (d[i * n + i] < -1e-9) return out;  // the STN said consistent: only rounding gets here
  }
  auto dist = [&](int i, int j) { return d[at(i) * n + at(j)]; };
  auto equal = [&](int i, int j) {
    const double a = dist(i, j), b = dist(j, i);
    return std::isfinite(a) && std::isfinite(b) && a + b <= 1e-9 * (1.0 + std::abs(a));
  };
  // Classes of awards whose starts differ by a constant; class -1: fixed.
  const std::size_t awards = m.plan.award_node.size();
  std::vector<int> cls(awards, -1), rep;
  std::vector<double> offset(awards, 0.0);
  for (std::size_t k = 0; k < awards; ++k) {
    const int tp = m.start_tp[at(m.plan.award_node[k])];
    if (equal(0, tp)) {
      offset[k] = 0.5 * (dist(0, tp) - dist(tp, 0));
      continue;
    }
    for (std::size_t c = 0; c < rep.size() && cls[k] < 0; ++c) {
      if (equal(rep[c], tp)) {
        cls[k] = static_cast<int>(c);
        offset[k] = 0.5 * (dist(rep[c], tp) - dist(tp, rep[c]));
      }
    }
    if (cls[k] < 0) {
      cls[k] = static_cast<int>(rep.size());
      rep.push_back(tp);
    }
  }
  QpProblem qp;
  qp.weight.assign(rep.size(), 0.0);
  qp.target.assign(rep.size(), 0.0);
  for (std::size_t k = 0; k < awards; ++k) {
    if (cls[k] < 0) continue;
    qp.weight[at(cls[k])] += 1.0;
    qp.target[at(cls[k])] += m.given[k] - offset[k];
  }
  for (std::size_t c = 0; c < rep.size(); ++c) {
    qp.target[c] /= qp.weight[c];
    qp.lower.push_back(-dist(rep[c], 0));
    qp.upper.push_back(dist(0, rep[c]));
    for (std::size_t c2 = c + 1; c2 < rep.size(); ++c2) {
      const double upper = dist(rep[c], rep[c2]), lower = -dist(rep[c2], rep[c]);
      if (std::isfinite(upper) || std::isfinite(lower)) {
        qp.rows.push_back({static_cast<int>(c), static_cast<int>(c2), lower, upper});
      }
    }
  }
  std::vector<double> y;
  if (!solver.solve(qp, y, stats)) return out;
  out.ok = true;
  for (std::size_t k = 0; k < awards; ++k) {
    double s = cls[k] < 0 ? offset[k] : y[at(cls[k])] + offset[k];
    if (std::abs(s - m.given[k]) <= 1e-9 * (1.0 + std::abs(s))) s = m.given[k];
    out.starts.push_back(s);
    out.objective += (s - m.given[k]) * (s - m.given[k]);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Messages.

std::string number(double x) { return fmt::format("{}", x + 0.0); }  // + 0.0: no "-0"

std::string why_text(const Model& m, const Why& w) {
  const model::Instance& inst = *m.ix->source;
  auto award_node = [&](int k) { return m.node_id(m.plan.award_node[at(k)]); };
  switch (w.kind) {
    case WhyKind::Duration:
      return fmt::format("{} lasts {} ({})", award_node(w.a), number(m.plan.winners[at(w.a)].duration),
                         m.plan.winners[at(w.a)].label);
    case WhyKind::Earliest:
      return fmt::format("{} cannot start before {} (earliest start of {})", award_node(w.a),
                         number(m.plan.winners[at(w.a)].earliest), m.plan.winners[at(w.a)].label);
    case WhyKind::Release:
      return fmt::format("{} cannot start before {} (release)", m.node_id(w.a),
                         number(*inst.tree.nodes[at(w.a)].window.release));
    case WhyKind::Deadline:
      return fmt::format("{} must end by {} (deadline)", m.node_id(w.a), number(*inst.tree.nodes[at(w.a)].window.deadline));
    case WhyKind::OrSpan: return fmt::format("OR node {} spans its chosen child {}", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::OnlyChild: return fmt::format("{} spans its only child {}", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::HullStart: return fmt::format("{} starts no later than its child {}", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::HullEnd: return fmt::format("{} ends no earlier than its child {}", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::FirstChild: return fmt::format("{} starts with its child {} (choice)", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::LastChild: return fmt::format("{} ends with its child {} (choice)", m.node_id(w.a), m.node_id(w.b));
    case WhyKind::MilestoneWithin: return fmt::format("{} lies within {}", m.vars[at(w.a)].label, m.node_id(w.b));
    case WhyKind::Pair: {
      const std::string rel = temporal::relation_names(w.relation, m.qcn.pair(w.a, w.b));
      const auto found = m.pair_of.find({w.a, w.b});
      const std::string given = w.input && found != m.pair_of.end() ? ", from " + m.pairs[at(found->second)].source : "";
      return fmt::format("{} {{{}}} {}{}{}", m.vars[at(w.a)].label, rel, m.vars[at(w.b)].label,
                         w.input ? "" : " (implied)", given);
    }
    case WhyKind::Travel: {
      const double travel = model::reserve_travel(*m.ix, m.plan.award_node[at(w.a)], m.plan.award_node[at(w.b)]);
      return fmt::format("the auctioneer does {} then {} and travels {} between them", award_node(w.a), award_node(w.b),
                         number(travel));
    }
    case WhyKind::NotNegative: return "times are not negative";
  }
  return "?";
}

std::string edge_text(const Model& m, const Edge& e) {
  // x_to - x_from <= bound, read as a bound on x_to.
  const std::string& to = m.tp_name[at(e.to)];
  const std::string& from = m.tp_name[at(e.from)];
  std::string text;
  if (e.from == 0) {
    text = fmt::format("{} <= {}", to, number(e.bound));
  } else if (e.to == 0) {
    text = fmt::format("{} >= {}", from, number(-e.bound));
  } else if (e.bound == 0.0) {
    text = fmt::format("{} <= {}", to, from);
  } else {
    text = fmt::format("{} <= {} {} {}", to, from, e.bound > 0 ? "+" : "-", number(std::abs(e.bound)));
  }
  return text + "   [" + why_text(m, e.why) + "]";
}

std::string cycle_text(const Model& m, const std::vector<Edge>& cycle) {
  double sum = 0.0;
  std::string lines;
  for (const Edge& e : cycle) {
    sum += e.bound;
    lines += "\n  " + edge_text(m, e);
  }
  return fmt::format("these constraints cannot all hold (added up around the cycle they say 0 <= {}):{}", number(sum),
                     lines);
}

std::string proof_comments(const Model& m) {
  std::string out = "% coba repair: the qualitative network of the nodes on and above the cut\n";
  for (std::size_t v = 0; v < m.vars.size(); ++v) out += fmt::format("% var {} = {}\n", v, m.vars[v].label);
  return out;
}

// ---------------------------------------------------------------------------
// The search.

/// A split of the search: a pair's relation into pieces, or an AND node's
/// first or last child among its children.
struct Branch {
  enum class Kind { None, Pair, First, Last } kind = Kind::None;
  int index = -1;  ///< Pair: index into Model::pairs; First/Last: the node
  std::vector<Relation> pieces;
  std::vector<int> children;
  [[nodiscard]] std::size_t size() const { return kind == Kind::Pair ? pieces.size() : children.size(); }
};

/// The first undecided AND node on the chain that fixes `v`'s start (or end):
/// a node's start is its first child's, an OR node's its chosen child's.
/// -1 when the chain reaches an award, so the relaxed time is the real one.
int undecided_on_chain(const Model& m, const Decisions& dec, int v, bool start) {
  for (;;) {
    if (m.plan.award_of_node[at(v)] >= 0) return -1;
    const model::IndexedNode& node = m.ix->nodes[at(v)];
    if (node.kind == model::NodeKind::Or) {
      v = m.plan.chosen_child[at(v)];
    } else if (node.children.size() == 1) {
      v = node.children.front();
    } else {
      const int c = start ? dec.first[at(v)] : dec.last[at(v)];
      if (c < 0) return v;
      v = c;
    }
  }
}

Branch choose_branch(const Model& m, const temporal::Network& net, const Decisions& dec, const ScheduleCheck& check) {
  Branch br;
  // A violation that involves a node whose time is still relaxed: fix which
  // child attains its hull first.
  for (const int var : check.involved) {
    const Var& x = m.vars[at(var)];
    if (x.kind == VarKind::Time) continue;
    for (const bool start : {true, false}) {
      const int h = undecided_on_chain(m, dec, x.node, start);
      if (h < 0) continue;
      br.kind = start ? Branch::Kind::First : Branch::Kind::Last;
      br.index = h;
      br.children = m.ix->nodes[at(h)].children;
      return br;
    }
  }
  for (const int k : check.violated_pairs) {
    const InputPair& p = m.pairs[at(k)];
    const Relation current = net.at(p.i, p.j);
    if (!needs_split(m, p, current)) continue;
    br.kind = Branch::Kind::Pair;
    br.index = k;
    br.pieces = split_pieces(m, p, current);
    return br;
  }
  return br;  // the violation is numerical: every choice it depends on is made
}

/// The deepest search node whose STN has a negative cycle (the choices made
/// to get there, and the cycle): the explanation when no schedule exists.
struct Failure {
  int depth = -1;
  std::vector<Edge> cycle;
  std::vector<std::string> decisions;
};

/// A search node that survived its STN and QP: its QP value bounds every
/// schedule below it; feasible ⇒ its QP solution became the best schedule;
/// otherwise `branch` splits it.
struct Evaluated {
  double bound = 0.0;
  bool feasible = false;
  Branch branch;
};

/// The depth-first branch and bound over the choices: each node's choices
/// are the working network's relations (narrowed by path consistency) and
/// the hull decisions; a node is pruned by path consistency, by a negative
/// cycle of its STN, or by its QP value; a QP solution that meets the real
/// constraints is a schedule, else the node is split on what it violates.
class Search {
 public:
  Search(const Model& model, const RepairOptions& options, RepairStats& stats)
      : m_(model), options_(options), stats_(stats), net_(model.qcn), pc_(net_) {
    const std::size_t n = model.ix->nodes.size();
    dec_.first.assign(n, -1);
    dec_.last.assign(n, -1);
    // The caller has refuted (with a proof) any network this closure empties.
    (void)pc_.close();
    pc_.set_trail(true);
  }

  /// The constraints before any choice (the closed network's).
  [[nodiscard]] std::vector<Edge> root_edges() const { return node_edges(m_, net_, dec_); }

  /// Whether the given starts already meet everything (no QP needed).
  bool accept_given() {
    const ScheduleCheck check = check_schedule(m_, root_edges(), m_.given);
    if (!check.feasible) return false;
    best_ = 0.0;
    best_starts_ = m_.given;
    best_times_ = check.tp_time;
    return true;
  }

  void run() {
    if (std::optional<Evaluated> root = evaluate()) explore(*root);
  }

  [[nodiscard]] bool found() const { return std::isfinite(best_); }
  [[nodiscard]] bool limit_hit() const { return limit_hit_; }
  [[nodiscard]] const std::vector<double>& best_starts() const { return best_starts_; }
  [[nodiscard]] const std::vector<double>& best_times() const { return best_times_; }
  [[nodiscard]] const Failure& failure() const { return failure_; }

 private:
  /// No better than the best schedule (up to the QP's tolerance).
  [[nodiscard]] bool prunable(double bound) const {
    return std::isfinite(best_) && bound >= best_ - 1e-9 * (1.0 + best_);
  }

  std::optional<Evaluated> evaluate() {
    ++stats_.nodes;
    const std::vector<Edge> edges = node_edges(m_, net_, dec_);
    const temporal::StnResult stn = temporal::solve_stn(to_stn(m_.timepoints, edges));
    if (!stn.consistent) {
      ++stats_.stn_prunes;
      if (depth_ > failure_.depth) failure_ = {depth_, cycle_edges(edges, stn.negative_cycle), path_};
      return std::nullopt;
    }
    if (options_.qp_limit != 0 && stats_.qps >= options_.qp_limit) {
      limit_hit_ = true;
      return std::nullopt;
    }
    if (!solver_) solver_ = std::make_unique<QpSolver>();
    QpOutcome qp = solve_node_qp(m_, edges, *solver_, stats_);
    if (!qp.ok) {
      ++stats_.qp_failures;
      return std::nullopt;
    }
    Evaluated out;
    out.bound = qp.objective;
    if (prunable(out.bound)) {
      ++stats_.bound_prunes;
      return std::nullopt;
    }
    ++stats_.candidates;
    const ScheduleCheck check = check_schedule(m_, edges, qp.starts);
    if (check.feasible) {
      out.feasible = true;
      best_ = qp.objective;
      best_starts_ = qp.starts;
      best_times_ = check.tp_time;
      return out;
    }
    out.branch = choose_branch(m_, net_, dec_, check);
    if (out.branch.kind == Branch::Kind::None) {
      ++stats_.numeric_rejects;
      return std::nullopt;
    }
    return out;
  }

  struct Applied {
    bool consistent = true;
    std::size_t mark = 0;
  };

  Applied apply(const Branch& br, std::size_t k) {
    Applied a;
    switch (br.kind) {
      case Branch::Kind::Pair: {
        const InputPair& p = m_.pairs[at(br.index)];
        a.mark = pc_.mark();
        a.consistent = pc_.restrict(p.i, p.j, br.pieces[k]).consistent;
        path_.push_back(fmt::format("{} {{{}}} {}", m_.vars[at(p.i)].label,
                                    temporal::relation_names(br.pieces[k], m_.qcn.pair(p.i, p.j)), m_.vars[at(p.j)].label));
        break;
      }
      case Branch::Kind::First:
        dec_.first[at(br.index)] = br.children[k];
        path_.push_back(fmt::format("{} starts with {}", m_.node_id(br.index), m_.node_id(br.children[k])));
        break;
      case Branch::Kind::Last:
        dec_.last[at(br.index)] = br.children[k];
        path_.push_back(fmt::format("{} ends with {}", m_.node_id(br.index), m_.node_id(br.children[k])));
        break;
      case Branch::Kind::None: break;
    }
    ++depth_;
    return a;
  }

  void undo(const Branch& br, const Applied& a) {
    --depth_;
    path_.pop_back();
    if (br.kind == Branch::Kind::Pair) pc_.undo(a.mark);
    if (br.kind == Branch::Kind::First) dec_.first[at(br.index)] = -1;
    if (br.kind == Branch::Kind::Last) dec_.last[at(br.index)] = -1;
  }

  void explore(const Evaluated& here) {
    if (here.feasible) return;
    const Branch& br = here.branch;
    ++(br.kind == Branch::Kind::Pair ? stats_.pair_branches : stats_.hull_branches);
    // Evaluate every piece first, then go down the most promising first.
    std::vector<std::pair<std::size_t, Evaluated>> children;
    for (std::size_t k = 0; k < br.size(); ++k) {
      const Applied a = apply(br, k);
      std::optional<Evaluated> child;
      if (a.consistent) {
        child = evaluate();
      } else {
        ++stats_.pc_prunes;
      }
      undo(br, a);
      if (limit_hit_) return;
      if (child && !child->feasible) children.emplace_back(k, std::move(*child));
    }
    std::stable_sort(children.begin(), children.end(),
                     [](const auto& x, const auto& y) { return x.second.bound < y.second.bound; });
    for (const auto& [k, child] : children) {
      if (prunable(child.bound)) {
        ++stats_.bound_prunes;
        continue;
      }
      const Applied a = apply(br, k);
      explore(child);
      undo(br, a);
      if (limit_hit_) return;
    }
  }

  const Model& m_;
  const RepairOptions& options_;
  RepairStats& stats_;
  temporal::Network net_;
  temporal::PathConsistency pc_;
  Decisions dec_;
  std::unique_ptr<QpSolver> solver_;
  double best_ = kInf;
  std::vector<double> best_starts_, best_times_;
  bool limit_hit_ = false;
  int depth_ = 0;
  std::vector<std::string> path_;
  Failure failure_;
};

// ---------------------------------------------------------------------------
// The result.

void fill_schedule(const Model& m, const std::vector<double>& starts, const std::vector<double>& tp_time,
                   RepairResult& result) {
  const model::Instance& inst = *m.ix->source;
  result.has_schedule = true;
  result.allocation = *m.alloc;
  model::Allocation& out = result.allocation;
  out.method = out.method.empty() ? "coba repair" : out.method + " + coba repair";
  result.squared_distance = 0.0;
  // Everything derived is derived again: a stale end, award cost or total
  // in the input must not survive into a schedule that verify/ would reject.
  double total = 0.0;
  for (std::size_t k = 0; k < out.awards.size(); ++k) {
    const double shift = starts[k] - m.given[k];
    result.shifts.push_back({out.awards[k].node, m.given[k], starts[k], shift});
    result.squared_distance += shift * shift;
    out.awards[k].start = starts[k];
    if (out.awards[k].end) out.awards[k].end = starts[k] + m.plan.winners[k].duration;
    if (out.awards[k].cost) out.awards[k].cost = m.plan.winners[k].cost;
    total += m.plan.winners[k].cost;
  }
  out.total_cost = total;
  for (const Var& var : m.vars) {
    if (var.kind != VarKind::Milestone) continue;
    out.milestones[inst.tree.nodes[at(var.node)].milestones[at(var.milestone)].id] = tp_time[at(var.start.tp)];
  }
  // Milestones given for nodes on the cut: within the award; fixed ones at
  // their time.
  for (auto& [id, time] : out.milestones) {
    const int owner = m.ix->ids.milestone_owner.at(id);
    for (const model::Milestone& ms : inst.tree.nodes[at(owner)].milestones) {
      if (ms.id != id) continue;
      if (ms.at) {
        time = *ms.at;
      } else if (const int k = m.plan.award_of_node[at(owner)]; k >= 0 && !m.plan.above[at(owner)]) {
        time = std::clamp(time, starts[at(k)], starts[at(k)] + m.plan.winners[at(k)].duration);
      }
    }
  }
}

/// Rounds starts to 1e-9 when that keeps every constraint (files then say 7,
/// not 6.999999999999998).
std::vector<double> tidy(const Model& m, const std::vector<Edge>& edges, const std::vector<double>& starts,
                         std::vector<double>& tp_time) {
  std::vector<double> rounded = starts;
  for (double& s : rounded) {
    if (std::abs(s) < 1e6) s = std::round(s * 1e9) / 1e9;
  }
  if (rounded == starts) return starts;
  ScheduleCheck check = check_schedule(m, edges, rounded);
  if (!check.feasible) return starts;
  tp_time = std::move(check.tp_time);
  return rounded;
}

}  // namespace

RepairResult repair_schedule(const model::Instance& instance, const model::Allocation& allocation,
                             const RepairOptions& options) {
  const auto begin = std::chrono::steady_clock::now();
  RepairResult result;
  auto finish = [&]() -> RepairResult {
    result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return std::move(result);
  };
  const model::IndexedInstance ix = model::index_instance(instance);
  Model m;
  m.ix = &ix;
  m.alloc = &allocation;
  result.problems = plan_allocation(ix, allocation, m.plan);
  if (!result.problems.empty()) {
    result.status = RepairStatus::InvalidAllocation;
    result.explanation = "the cut or the winners are wrong; repair only moves start times";
    return finish();
  }
  build_model(m, options);
  result.gap = m.gap;

  // The qualitative relations alone, refuted with a proof.
  auto qualitative_refutation = [&](bool search) {
    temporal::ProofWriter writer(m.qcn);
    std::ostringstream proof;
    int empty_i = -1, empty_j = -1;
    for (int i = 0; i < m.qcn.size() && empty_i < 0; ++i) {
      for (int j = 0; j < m.qcn.size(); ++j) {
        if (i != j && m.qcn.at(i, j).empty()) {
          empty_i = i;
          empty_j = j;
          break;
        }
      }
    }
    if (empty_i < 0) {
      if (search) {
        if (temporal::solve(m.qcn, {}, &writer).status != temporal::SolveStatus::Inconsistent) return false;
        writer.write_unsat(proof);
        result.proof = proof_comments(m) + proof.str();
        result.explanation =
            "no schedule exists for these winners: no scenario of the temporal relations on and above the cut is "
            "consistent (refuted by search; see the proof)";
        return true;
      }
      temporal::Network closed = m.qcn;
      const temporal::PcOutcome outcome = temporal::enforce_path_consistency(closed, &writer);
      if (outcome.consistent) return false;
      empty_i = outcome.empty_i;
      empty_j = outcome.empty_j;
    }
    writer.empty(empty_i, empty_j);
    writer.write_unsat(proof);
    result.proof = proof_comments(m) + proof.str();
    result.explanation = fmt::format(
        "no schedule exists for these winners: the temporal relations on and above the cut are inconsistent "
        "(path consistency empties the relation between {} and {}; see the proof)",
        m.vars[at(empty_i)].label, m.vars[at(empty_j)].label);
    return true;
  };
  if (qualitative_refutation(false)) {
    result.status = RepairStatus::Infeasible;
    return finish();
  }

  Search search(m, options, result.stats);
  if (!search.accept_given()) search.run();
  if (search.found()) {
    std::vector<double> times = search.best_times();
    const std::vector<double> starts = tidy(m, search.root_edges(), search.best_starts(), times);
    fill_schedule(m, starts, times, result);
    result.status = search.limit_hit() ? RepairStatus::Limit : RepairStatus::Repaired;
    if (search.limit_hit()) {
      result.explanation = fmt::format(
          "the QP limit ({}) was reached: the schedule meets every constraint but may not be the nearest",
          options.qp_limit);
    }
    return finish();
  }
  if (search.limit_hit()) {
    result.status = RepairStatus::Limit;
    result.explanation =
        fmt::format("the QP limit ({}) was reached before any schedule was found; whether one exists is not decided",
                    options.qp_limit);
    return finish();
  }
  if (result.stats.qp_failures + result.stats.numeric_rejects > 0) {
    result.status = RepairStatus::Limit;
    result.explanation = fmt::format(
        "no schedule was found, but {} QPs failed or were off their constraints: whether one exists is not decided",
        result.stats.qp_failures + result.stats.numeric_rejects);
    return finish();
  }
  result.status = RepairStatus::Infeasible;
  if (qualitative_refutation(true)) return finish();
  const Failure& f = search.failure();
  if (f.depth <= 0) {
    result.explanation = "no schedule exists for these winners: " + cycle_text(m, f.cycle);
  } else {
    std::string choices;
    for (const std::string& d : f.decisions) choices += (choices.empty() ? "" : ", ") + d;
    result.explanation = fmt::format(
        "no schedule exists for these winners: each of the {} scenarios tried (of those path consistency leaves) "
        "fails; for instance, with {}, {}",
        result.stats.nodes, choices, cycle_text(m, f.cycle));
  }
  return finish();
}

}  // namespace coba::solver
