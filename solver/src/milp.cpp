#include "coba/solver/milp.hpp"
#include "coba/io/number.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <ostream>
#include <set>
#include <unordered_set>
#include <utility>
#include <vector>

#include "CbcModel.hpp"
#include "CbcSolver.hpp"
#include "CoinLpIO.hpp"
#include "CoinPackedMatrix.hpp"
#include "OsiClpSolverInterface.hpp"
#include "coba/temporal/deadline.hpp"
#include "coba/temporal/relation.hpp"
#include "coba/temporal/semantics.hpp"
#include "coba/temporal/stn.hpp"

namespace coba::solver {

std::string check_options(const MilpOptions& o) {
  if (!(o.strict_gap > 1e-6) || !std::isfinite(o.strict_gap)) {
    return "the strict gap must be finite and exceed 1e-6 (the checker's tolerance)";
  }
  if (o.log_level < 0 || o.log_level > 4) return "the CBC log level must be in [0, 4]";
  if (!(o.limits.time_limit_s >= 0.0) || !(o.limits.tolerance >= 0.0)) return "limits and tolerance must be >= 0";
  return {};
}

std::string format_stats(const MilpStats& s) {
  return fmt::format(
      "variables: {}\nbinaries: {}\ncontinuous: {}\nconstraints: {}\nnonzeros: {}\nwitness_binaries: {}\n"
      "relation_binaries: {}\norder_binaries: {}\nhorizon: {}\nlargest_big_m: {}\ncbc_nodes: {}\ncbc_iterations: {}\n"
      "cbc_solves: {}\ninfeasibility_checks: {}\ninfeasibility_overruled: {}\nschedule_gap: {}\ncbc_seconds: {}\n"
      "seconds: {}\n",
      s.variables, s.binaries, s.continuous, s.constraints, s.nonzeros, s.witness_binaries, s.relation_binaries,
      s.order_binaries, io::human_number(s.horizon), io::human_number(s.largest_big_m), s.cbc_nodes, s.cbc_iterations, s.cbc_solves, s.infeasibility_checks,
      s.infeasibility_overruled, io::human_number(s.schedule_gap), io::human_number(s.cbc_seconds),
      io::human_number(s.seconds));
}

namespace {

using model::IndexedInstance;
using model::NodeKind;
using temporal::Relation;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Floating-point noise that non-strict comparisons of the schedule absorb
/// (far below the checker's ε = 1e-6; data are rounded far coarser).
constexpr double kNoise = 1e-9;
/// Clp's primal feasibility tolerance (its default 1e-7 is too coarse for δ
/// at big-M scale, see run_cbc()).
constexpr double kPrimalTolerance = 1e-9;
/// A binary is read as set above this.
constexpr double kHalf = 0.5;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ---------------------------------------------------------------------------
// Endpoint semantics of the basic relations, derived from temporal/.

/// sign of a − b: −1, 0, +1.
int sign(std::int64_t a, std::int64_t b) { return a < b ? -1 : (a > b ? 1 : 0); }

/// For each basic relation, the order it fixes between endpoint pairs:
/// Allen (x−,y−), (x−,y+), (x+,y−), (x+,y+); interval-point (x−,p), (x+,p).
/// Invariant (ok): every basic relation was seen and fixes each order.
struct SignTables {
  std::array<std::array<int, 4>, 13> allen{};
  std::array<std::array<int, 2>, 5> point{};
  bool ok = false;
};

SignTables derive_signs() {
  SignTables t;
  std::array<bool, 13> seen_allen{};
  std::array<bool, 5> seen_point{};
  bool consistent = true;
  for (std::int64_t xl = 0; xl < 5; ++xl) {
    for (std::int64_t xh = xl + 1; xh < 5; ++xh) {
      for (std::int64_t yl = 0; yl < 5; ++yl) {
        for (std::int64_t yh = yl + 1; yh < 5; ++yh) {
          const int r = temporal::basic_between(temporal::kIntervalInterval, {xl, xh}, {yl, yh});
          if (r < 0 || r >= 13) return t;
          const std::array<int, 4> s{sign(xl, yl), sign(xl, yh), sign(xh, yl), sign(xh, yh)};
          if (seen_allen[at(r)] && t.allen[at(r)] != s) consistent = false;
          t.allen[at(r)] = s;
          seen_allen[at(r)] = true;
        }
        // The interval against a point at yl.
        const int r = temporal::basic_between(temporal::kIntervalPoint, {xl, xh}, {yl, yl});
        if (r < 0 || r >= 5) return t;
        const std::array<int, 2> s{sign(xl, yl), sign(xh, yl)};
        if (seen_point[at(r)] && t.point[at(r)] != s) consistent = false;
        t.point[at(r)] = s;
        seen_point[at(r)] = true;
      }
    }
  }
  t.ok = consistent && std::all_of(seen_allen.begin(), seen_allen.end(), [](bool b) { return b; }) &&
         std::all_of(seen_point.begin(), seen_point.end(), [](bool b) { return b; });
  return t;
}

/// Name-safe words for the basic relations (LP names allow no '<', '=').
constexpr std::array<const char*, 13> kAllenWords{"eq", "b", "bi", "d", "di", "o", "oi", "m", "mi", "s", "si", "f", "fi"};
constexpr std::array<const char*, 5> kPointWords{"after", "startedby", "contains", "finishedby", "before"};

// ---------------------------------------------------------------------------
// A linear model, kept in a form both CBC and the LP writer take.

/// Invariant: lb <= ub.
struct LpColumn {
  std::string name;
  double lb = 0.0;
  double ub = 0.0;
  double obj = 0.0;
  bool integer = false;
};

/// Invariant: exactly one sense — lb = −∞ (≤ ub), ub = +∞ (≥ lb) or lb == ub;
/// never ranged, so a written LP file reads back with the same rows.
struct LpRow {
  std::string name;
  std::vector<std::pair<int, double>> terms;
  double lb = -kInf;
  double ub = kInf;
};

/// Invariant: names unique (among columns, among rows); every term's column exists.
class LpModel {
 public:
  int column(const std::string& name, double lb, double ub, bool integer, double obj = 0.0) {
    cols_.push_back({unique(name, col_names_), lb, ub, obj, integer});
    return static_cast<int>(cols_.size()) - 1;
  }
  void le(const std::string& name, std::vector<std::pair<int, double>> terms, double rhs) {
    add(name, std::move(terms), -kInf, rhs);
  }
  void ge(const std::string& name, std::vector<std::pair<int, double>> terms, double rhs) {
    add(name, std::move(terms), rhs, kInf);
  }
  void eq(const std::string& name, std::vector<std::pair<int, double>> terms, double rhs) {
    add(name, std::move(terms), rhs, rhs);
  }
  [[nodiscard]] const std::vector<LpColumn>& cols() const { return cols_; }
  [[nodiscard]] const std::vector<LpRow>& rows() const { return rows_; }
  void set_bounds(int col, double lb, double ub) {
    cols_[at(col)].lb = lb;
    cols_[at(col)].ub = ub;
  }

 private:
  void add(const std::string& name, std::vector<std::pair<int, double>> terms, double lb, double ub) {
    // Merge repeated columns, drop zeros.
    std::sort(terms.begin(), terms.end());
    std::vector<std::pair<int, double>> merged;
    for (const auto& [c, v] : terms) {
      if (!merged.empty() && merged.back().first == c) merged.back().second += v;
      else merged.emplace_back(c, v);
    }
    std::erase_if(merged, [](const std::pair<int, double>& t) { return t.second == 0.0; });
    rows_.push_back({unique(name, row_names_), std::move(merged), lb, ub});
  }
  static std::string unique(const std::string& name, std::unordered_set<std::string>& used) {
    std::string base = name.size() > 90 ? name.substr(0, 90) : name;
    std::string out = base;
    for (int k = 2; used.count(out) != 0; ++k) out = fmt::format("{}_{}", base, k);
    used.insert(out);
    return out;
  }
  std::vector<LpColumn> cols_;
  std::vector<LpRow> rows_;
  std::unordered_set<std::string> col_names_, row_names_;
};

/// An id made safe for LP names: [A-Za-z0-9_] kept, anything else '_'.
std::string safe(const std::string& id) {
  std::string out;
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out += ok ? c : '_';
  }
  return out.empty() ? std::string("_") : out;
}

/// A time of the model: a column with its box, or a constant (col < 0).
struct Time {
  int col = -1;
  double value = 0.0;  ///< for a constant
  double lb = 0.0;
  double ub = 0.0;
  static Time constant(double v) { return {-1, v, v, v}; }
};

// ---------------------------------------------------------------------------
// The formulation: what each column means, for decoding a solution.

/// One award binary. Invariant: bid >= 0 (an index into ix.bids) or bid == -1
/// for the reserve of a leaf.
struct AwardVar {
  int node = 0;
  int bid = -1;
  int col = -1;
  double cost = 0.0;
  double duration = 0.0;
  double earliest = 0.0;
};

/// A relation set between children of an AND node, as a disjunction.
/// Invariants: basics non-empty; choice[k] is the indicator column of
/// basics[k] (the parent's above column when there is one basic relation);
/// point ⇒ `second` unused, the point is `milestone` (free: milestone_col >= 0;
/// fixed: its time in `time`) or the absolute `time`.
struct Disjunction {
  int parent = 0;
  int first = 0;
  int second = -1;
  bool point = false;
  int milestone = -1;
  double time = 0.0;
  std::vector<int> basics;
  std::vector<int> choice;
};

/// Invariant: a < b (node indices, reserve leaves); ab set ⇒ a before b.
struct ReservePair {
  int a = 0;
  int b = 0;
  int ab = -1;
  int ba = -1;
  double travel = 0.0;
};

/// Invariants: every per-node vector has one entry per node; reachable[v] ⇔
/// v has columns; above[v] >= 0 ⇒ v is inner and can be above the cut;
/// start/finish >= 0 ⇔ temporal && reachable; witness columns only where
/// exact[v] and v has two or more children (with one child, v's above
/// column stands for the witness).
struct Formulation {
  LpModel lp;
  bool temporal = true;
  std::vector<bool> reachable, exact;
  std::vector<int> active, above, start, finish;
  std::vector<double> lo, hi;  ///< box of start and finish
  std::vector<std::vector<int>> awards_on;
  std::vector<AwardVar> awards;
  std::vector<std::vector<int>> milestone_col;   ///< per node, per milestone: column of a free one, else -1
  std::vector<std::vector<int>> start_witness;   ///< per node, per child index
  std::vector<std::vector<int>> finish_witness;
  std::vector<Disjunction> disjunctions;
  std::vector<ReservePair> reserve_pairs;
  double horizon = 0.0;
  double largest_m = 0.0;
  int witness_binaries = 0, relation_binaries = 0, order_binaries = 0;
};

/// A bid clearing may use: usable() and, if indirect, through a relay that
/// knows its executor (the checker's acquaintance-zero rule).
bool clearable(const IndexedInstance& ix, const model::IndexedBid& b) {
  if (!b.usable()) return false;
  if (b.executor < 0) return true;
  return ix.source->acquaintance(b.robot, b.executor) > 0.0;
}

class Builder {
 public:
  Builder(const IndexedInstance& ix, const MilpOptions& o, const SignTables& signs, bool temporal)
      : ix_(ix), in_(*ix.source), o_(o), signs_(signs) {
    f_.temporal = temporal;
  }

  Formulation build() {
    const std::size_t n = ix_.nodes.size();
    f_.reachable.assign(n, false);
    f_.exact.assign(n, false);
    f_.active.assign(n, -1);
    f_.above.assign(n, -1);
    f_.start.assign(n, -1);
    f_.finish.assign(n, -1);
    f_.lo.assign(n, 0.0);
    f_.hi.assign(n, kInf);
    f_.awards_on.assign(n, {});
    f_.milestone_col.assign(n, {});
    f_.start_witness.assign(n, {});
    f_.finish_witness.assign(n, {});
    if (f_.temporal) {
      f_.horizon = horizon();
      boxes();
    }
    reach();
    if (f_.temporal) mark_exact();
    columns();
    structure();
    if (f_.temporal) {
      times();
      hulls();
      relations();
      milestones();
      reserves();
    }
    return std::move(f_);
  }

 private:
  const IndexedInstance& ix_;
  const model::Instance& in_;
  const MilpOptions& o_;
  const SignTables& signs_;
  Formulation f_;
  std::vector<bool> coverable_, above_able_;

  const model::TaskNode& tn(int v) const { return in_.tree.nodes[at(v)]; }
  std::string nid(int v) const { return safe(tn(v).id); }
  const model::IndexedNode& node(int v) const { return ix_.nodes[at(v)]; }

  /// The winners a node may have: (bid index or -1 for the reserve, duration, earliest start, cost).
  struct Offer {
    int bid;
    double duration, earliest, cost;
  };
  std::vector<Offer> offers(int v) const {
    std::vector<Offer> out;
    for (const int b : node(v).bids) {
      const model::IndexedBid& bid = ix_.bids[at(b)];
      if (clearable(ix_, bid)) out.push_back({b, bid.duration, bid.earliest_start, bid.cost});
    }
    if (node(v).kind == NodeKind::Leaf && node(v).reserve >= 0) {
      const model::Reserve& r = in_.auction.reserves[at(node(v).reserve)];
      out.push_back({-1, r.duration, r.earliest_start, r.cost});
    }
    return out;
  }
  /// The offer fits the node's box (temporal model only).
  bool fits(int v, const Offer& of) const {
    if (!f_.temporal) return true;
    return std::max(f_.lo[at(v)], of.earliest) + of.duration <= f_.hi[at(v)] + kNoise;
  }

  // --- the horizon and the boxes -------------------------------------------

  /// The most winning durations a solution tree below v can add up.
  double most_duration(int v) const {
    double own = 0.0;
    for (const Offer& of : offers(v)) own = std::max(own, of.duration);
    const model::IndexedNode& nd = node(v);
    double below = 0.0;
    for (const int c : nd.children) {
      const double d = most_duration(c);
      below = nd.kind == NodeKind::And ? below + d : std::max(below, d);
    }
    return std::max(own, below);
  }

  /// H: every time of the earliest schedule of a feasible allocation is at
  /// most H. That schedule is the longest-path solution of its difference
  /// constraints (a scenario: one basic relation per constrained pair, the
  /// hull witnesses, the reserve order), so each time is the sum of the
  /// weights along a simple path from the origin: one anchor (a release, an
  /// earliest start, a fixed milestone, an absolute time, +δ if strict), at
  /// most one duration per award, the travel times between consecutive
  /// reserve leaves, and a δ per strict comparison; all other weights are
  /// zero or negative (deadlines, equalities, hulls).
  double horizon() const {
    double anchor = 0.0;
    int strict = 0;
    std::vector<int> reserve_leaves;
    for (std::size_t v = 0; v < ix_.nodes.size(); ++v) {
      const model::TaskNode& t = in_.tree.nodes[v];
      if (t.window.release) anchor = std::max(anchor, *t.window.release);
      for (const Offer& of : offers(static_cast<int>(v))) anchor = std::max(anchor, of.earliest);
      for (const model::Milestone& m : t.milestones) {
        if (m.at) anchor = std::max(anchor, *m.at + o_.strict_gap);
      }
      for (const model::IndexedPointConstraint& pc : ix_.nodes[v].point_constraints) {
        if (pc.milestone < 0) anchor = std::max(anchor, pc.time + o_.strict_gap);
        strict += 2;
      }
      strict += 4 * static_cast<int>(ix_.nodes[v].interval_constraints.size());
      if (ix_.nodes[v].reserve >= 0) reserve_leaves.push_back(static_cast<int>(v));
    }
    double travel = 0.0;
    const double speed = in_.robots[at(ix_.auctioneer)].speed;
    for (const int a : reserve_leaves) {
      for (const int b : reserve_leaves) travel = std::max(travel, model::distance(tn(a).location, tn(b).location) / speed);
    }
    const double travels = reserve_leaves.empty() ? 0.0 : static_cast<double>(reserve_leaves.size() - 1) * travel;
    return anchor + most_duration(ix_.root) + travels + static_cast<double>(strict) * o_.strict_gap + 1.0;
  }

  /// start, finish ∈ [lo, hi]: lo the latest release of v and its
  /// ancestors, hi the earliest deadline (or H). An active node lies within
  /// each active ancestor, so the windows of all of them hold on it.
  void boxes() {
    for (const int v : ix_.preorder) {
      const int p = node(v).parent;
      double lo = p >= 0 ? f_.lo[at(p)] : 0.0;
      double hi = p >= 0 ? f_.hi[at(p)] : f_.horizon;
      const model::Window& w = tn(v).window;
      if (w.release) lo = std::max(lo, *w.release);
      if (w.deadline) hi = std::min(hi, *w.deadline);
      f_.lo[at(v)] = lo;
      f_.hi[at(v)] = hi;
    }
  }

  /// coverable: v has a winner that fits, or is an AND whose children all
  /// are, or an OR with one that is; reachable: v can be active.
  void reach() {
    const std::size_t n = ix_.nodes.size();
    coverable_.assign(n, false);
    above_able_.assign(n, false);
    for (auto it = ix_.preorder.rbegin(); it != ix_.preorder.rend(); ++it) {
      const int v = *it;
      const model::IndexedNode& nd = node(v);
      const bool box_ok = !f_.temporal || f_.lo[at(v)] <= f_.hi[at(v)] + kNoise;
      bool own = false;
      for (const Offer& of : offers(v)) own = own || fits(v, of);
      if (nd.kind != NodeKind::Leaf) {
        const auto cov = [&](int c) { return static_cast<bool>(coverable_[at(c)]); };
        above_able_[at(v)] = box_ok && (nd.kind == NodeKind::And ? std::all_of(nd.children.begin(), nd.children.end(), cov)
                                                                  : std::any_of(nd.children.begin(), nd.children.end(), cov));
      }
      coverable_[at(v)] = box_ok && (own || above_able_[at(v)]);
    }
    for (const int v : ix_.preorder) {
      const int p = node(v).parent;
      f_.reachable[at(v)] = p < 0 || (f_.reachable[at(p)] && above_able_[at(p)] && coverable_[at(v)]);
    }
  }

  /// Whether a relation set can be checked on a hull that is only known to
  /// contain the true one: {<, >} (Allen) and {after, before} (point) keep
  /// holding when an interval shrinks.
  static bool monotone_allen(Relation r) {
    return (r.bits & ~(Relation::basic(temporal::allen::kBefore) | Relation::basic(temporal::allen::kAfter)).bits) == 0;
  }
  static bool monotone_point(Relation r) { return (r.bits & ~std::uint16_t{0b10001}) == 0; }

  /// exact[v]: v's interval must be its hull exactly — it owns milestones,
  /// is in a relation set that is not monotone, or its parent is exact.
  void mark_exact() {
    std::vector<bool> needed(ix_.nodes.size(), false);
    for (std::size_t v = 0; v < ix_.nodes.size(); ++v) {
      const model::IndexedNode& nd = ix_.nodes[v];
      if (!in_.tree.nodes[v].milestones.empty()) needed[v] = true;
      for (const model::IndexedConstraint& c : nd.interval_constraints) {
        if (c.relation == temporal::allen::kUniversal || monotone_allen(c.relation)) continue;
        needed[at(c.first)] = true;
        needed[at(c.second)] = true;
      }
      for (const model::IndexedPointConstraint& c : nd.point_constraints) {
        if (!monotone_point(c.relation)) needed[at(c.node)] = true;
      }
    }
    for (const int v : ix_.preorder) {
      const int p = node(v).parent;
      f_.exact[at(v)] = o_.exact_hulls_everywhere || needed[at(v)] || (p >= 0 && f_.exact[at(p)]);
    }
  }

  // --- columns --------------------------------------------------------------

  void columns() {
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)]) continue;
      const bool root = v == ix_.root;
      f_.active[at(v)] = f_.lp.column("active_" + nid(v), root ? 1.0 : 0.0, 1.0, true);
      if (above_able_[at(v)]) f_.above[at(v)] = f_.lp.column("above_" + nid(v), 0.0, 1.0, true);
      for (const Offer& of : offers(v)) {
        if (!fits(v, of)) continue;
        std::string name;
        if (of.bid < 0) {
          name = "reserve_" + nid(v);
        } else {
          const model::IndexedBid& b = ix_.bids[at(of.bid)];
          name = "award_" + nid(v) + "_" + safe(in_.robots[at(b.robot)].id);
          if (b.executor >= 0) name += "_for_" + safe(in_.robots[at(b.executor)].id);
        }
        const int col = f_.lp.column(name, 0.0, 1.0, true, of.cost);
        f_.awards_on[at(v)].push_back(static_cast<int>(f_.awards.size()));
        f_.awards.push_back({v, of.bid, col, of.cost, of.duration, of.earliest});
      }
      if (f_.temporal) {
        f_.start[at(v)] = f_.lp.column("start_" + nid(v), f_.lo[at(v)], std::max(f_.lo[at(v)], f_.hi[at(v)]), false);
        f_.finish[at(v)] = f_.lp.column("finish_" + nid(v), f_.lo[at(v)], std::max(f_.lo[at(v)], f_.hi[at(v)]), false);
        f_.milestone_col[at(v)].assign(tn(v).milestones.size(), -1);
        if (above_able_[at(v)] && node(v).kind == NodeKind::And) {
          for (std::size_t m = 0; m < tn(v).milestones.size(); ++m) {
            if (tn(v).milestones[m].at) continue;
            f_.milestone_col[at(v)][m] = f_.lp.column("milestone_" + safe(tn(v).milestones[m].id), f_.lo[at(v)],
                                                      std::max(f_.lo[at(v)], f_.hi[at(v)]), false);
          }
        }
      }
    }
  }

  std::vector<std::pair<int, double>> awarded_terms(int v, double coef = 1.0) const {
    std::vector<std::pair<int, double>> t;
    for (const int a : f_.awards_on[at(v)]) t.emplace_back(f_.awards[at(a)].col, coef);
    return t;
  }

  /// The cut, the winners and the robots.
  void structure() {
    if (!f_.reachable[at(ix_.root)]) return;
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)]) continue;
      // active = awarded + above.
      auto terms = awarded_terms(v);
      terms.emplace_back(f_.active[at(v)], -1.0);
      if (f_.above[at(v)] >= 0) terms.emplace_back(f_.above[at(v)], 1.0);
      f_.lp.eq("cover_" + nid(v), terms, 0.0);
      if (f_.above[at(v)] < 0) continue;
      const model::IndexedNode& nd = node(v);
      if (nd.kind == NodeKind::And) {
        for (const int c : nd.children) {
          f_.lp.eq("and_" + nid(v) + "_" + nid(c), {{f_.active[at(c)], 1.0}, {f_.above[at(v)], -1.0}}, 0.0);
        }
      } else {
        std::vector<std::pair<int, double>> t{{f_.above[at(v)], -1.0}};
        for (const int c : nd.children) {
          if (f_.reachable[at(c)]) t.emplace_back(f_.active[at(c)], 1.0);
        }
        f_.lp.eq("or_" + nid(v), t, 0.0);
      }
    }
    // A robot is the direct winner, relay or executor of at most one award.
    for (std::size_t r = 0; r < in_.robots.size(); ++r) {
      std::vector<std::pair<int, double>> t;
      for (const AwardVar& a : f_.awards) {
        if (a.bid < 0) continue;
        const model::IndexedBid& b = ix_.bids[at(a.bid)];
        if (b.robot == static_cast<int>(r) || b.executor == static_cast<int>(r)) t.emplace_back(a.col, 1.0);
      }
      if (t.size() >= 2) f_.lp.le("robot_" + safe(in_.robots[r].id), t, 1.0);
    }
  }

  // --- times ----------------------------------------------------------------

  Time start_of(int v) const { return {f_.start[at(v)], 0.0, f_.lo[at(v)], std::max(f_.lo[at(v)], f_.hi[at(v)])}; }
  Time finish_of(int v) const { return {f_.finish[at(v)], 0.0, f_.lo[at(v)], std::max(f_.lo[at(v)], f_.hi[at(v)])}; }

  /// Adds the terms of p − q to `t` and returns the constant part of p − q.
  static double difference(Time p, Time q, std::vector<std::pair<int, double>>& t) {
    double constant = 0.0;
    if (p.col >= 0) t.emplace_back(p.col, 1.0);
    else constant += p.value;
    if (q.col >= 0) t.emplace_back(q.col, -1.0);
    else constant -= q.value;
    return constant;
  }

  /// A big-M for a row whose left-hand side exceeds its bound by at most
  /// `most` when relaxed: none needed (0) when `most` <= 0, else at least 1.
  /// A larger M than `most` is as valid; keeping every coefficient on a
  /// binary at 1 or more keeps CBC's presolve from treating it as noise
  /// (with δ = 1e-5 as a coefficient CBC 2.10 "proved" feasible models
  /// infeasible).
  double big_m(double most) {
    if (!(most > 0.0)) return 0.0;
    const double m = std::max(most, 1.0);
    f_.largest_m = std::max(f_.largest_m, m);
    return m;
  }

  /// ind = 1 ⇒ p − q <= c: p − q + M·ind <= c + M (no row when it always holds).
  void implies_le(const std::string& name, int ind, Time p, Time q, double c) {
    const double m = big_m(p.ub - q.lb - c);
    if (m == 0.0) return;
    std::vector<std::pair<int, double>> t;
    const double k = difference(p, q, t);
    t.emplace_back(ind, m);
    f_.lp.le(name, t, c + m - k);
  }

  void times() {
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)] || f_.awards_on[at(v)].empty()) continue;
      const Time s = start_of(v), e = finish_of(v);
      // Awarded: finish − start = Σ duration × award. Otherwise finish −
      // start is at most the box's width W: finish − start <= Σ d·award +
      // W·above + W·(1 − active), and at least 0 (a hull, or free).
      const double w = big_m(s.ub - s.lb);
      std::vector<std::pair<int, double>> hi{{e.col, 1.0}, {s.col, -1.0}}, lo = hi;
      for (const int a : f_.awards_on[at(v)]) {
        hi.emplace_back(f_.awards[at(a)].col, -f_.awards[at(a)].duration);
        lo.emplace_back(f_.awards[at(a)].col, -f_.awards[at(a)].duration);
      }
      if (f_.above[at(v)] >= 0) hi.emplace_back(f_.above[at(v)], -w);
      hi.emplace_back(f_.active[at(v)], w);
      f_.lp.le("durhi_" + nid(v), hi, w);
      f_.lp.ge("durlo_" + nid(v), lo, 0.0);
      // start >= the winner's earliest start.
      std::vector<std::pair<int, double>> es{{s.col, 1.0}};
      bool any = false;
      for (const int a : f_.awards_on[at(v)]) {
        if (f_.awards[at(a)].earliest <= s.lb) continue;
        es.emplace_back(f_.awards[at(a)].col, -f_.awards[at(a)].earliest);
        any = true;
      }
      if (any) f_.lp.ge("earliest_" + nid(v), es, 0.0);
    }
  }

  void hulls() {
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)] || f_.above[at(v)] < 0) continue;
      const model::IndexedNode& nd = node(v);
      const int above = f_.above[at(v)];
      const Time s = start_of(v), e = finish_of(v);
      if (nd.kind == NodeKind::Or) {
        // Above the cut, an OR node is its chosen child.
        for (const int c : nd.children) {
          if (!f_.reachable[at(c)]) continue;
          const int act = f_.active[at(c)];
          const std::string suffix = nid(v) + "_" + nid(c);
          implies_le("orstart_lo_" + suffix, act, s, start_of(c), 0.0);
          implies_le("orfinish_hi_" + suffix, act, finish_of(c), e, 0.0);
          if (f_.exact[at(v)]) {
            implies_le("orstart_hi_" + suffix, act, start_of(c), s, 0.0);
            implies_le("orfinish_lo_" + suffix, act, e, finish_of(c), 0.0);
          }
        }
        continue;
      }
      // AND: no later than every child's start, no earlier than every end.
      for (const int c : nd.children) {
        const std::string suffix = nid(v) + "_" + nid(c);
        implies_le("hullstart_lo_" + suffix, above, s, start_of(c), 0.0);
        implies_le("hullfinish_hi_" + suffix, above, finish_of(c), e, 0.0);
      }
      if (!f_.exact[at(v)]) continue;
      // Exact: equal to some child's start (end), the witness.
      f_.start_witness[at(v)].assign(nd.children.size(), above);
      f_.finish_witness[at(v)].assign(nd.children.size(), above);
      if (nd.children.size() >= 2) {
        std::vector<std::pair<int, double>> ws{{above, -1.0}}, we{{above, -1.0}};
        for (std::size_t k = 0; k < nd.children.size(); ++k) {
          const int c = nd.children[k];
          f_.start_witness[at(v)][k] = f_.lp.column("hullstart_" + nid(v) + "_" + nid(c), 0.0, 1.0, true);
          f_.finish_witness[at(v)][k] = f_.lp.column("hullfinish_" + nid(v) + "_" + nid(c), 0.0, 1.0, true);
          f_.witness_binaries += 2;
          ws.emplace_back(f_.start_witness[at(v)][k], 1.0);
          we.emplace_back(f_.finish_witness[at(v)][k], 1.0);
        }
        f_.lp.eq("witstart_" + nid(v), ws, 0.0);
        f_.lp.eq("witfinish_" + nid(v), we, 0.0);
      }
      for (std::size_t k = 0; k < nd.children.size(); ++k) {
        const int c = nd.children[k];
        const std::string suffix = nid(v) + "_" + nid(c);
        implies_le("hullstart_hi_" + suffix, f_.start_witness[at(v)][k], start_of(c), s, 0.0);
        implies_le("hullfinish_lo_" + suffix, f_.finish_witness[at(v)][k], e, finish_of(c), 0.0);
      }
    }
  }

  /// One disjunction: Σ choice = above(parent); for each endpoint pair
  /// (p, q), with U, L the largest and least p − q over the boxes and Σ<,
  /// Σ=, Σ> the indicators of the basic relations putting p <, =, > q:
  ///   p − q <= U·Σ> + U·(1 − above)      (when some basic relation has =)
  ///   p − q >= L·Σ< + L·(1 − above)      (when some basic relation has =)
  ///   p − q <= −δ + (U + δ)·(1 − Σ<)     (when some has <)
  ///   p − q >=  δ − (δ − L)·(1 − Σ>)     (when some has >)
  /// δ stays on the right-hand side: no coefficient is small.
  void disjunction(Disjunction d, const std::vector<std::pair<Time, Time>>& pairs,
                   const std::vector<std::vector<int>>& sign_of,  // [basic k][pair]
                   const std::string& name, const auto& word) {
    const int above = f_.above[at(d.parent)];
    if (d.basics.size() == 1) {
      d.choice = {above};
    } else {
      std::vector<std::pair<int, double>> sum{{above, -1.0}};
      for (const int b : d.basics) {
        d.choice.push_back(f_.lp.column(name + "_" + word(b), 0.0, 1.0, true));
        ++f_.relation_binaries;
        sum.emplace_back(d.choice.back(), 1.0);
      }
      f_.lp.eq("pick_" + name, sum, 0.0);
    }
    const double delta = o_.strict_gap;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& [p, q] = pairs[k];
      bool lt = false, eq = false, gt = false;
      for (std::size_t r = 0; r < d.basics.size(); ++r) {
        lt = lt || sign_of[r][k] < 0;
        eq = eq || sign_of[r][k] == 0;
        gt = gt || sign_of[r][k] > 0;
      }
      // Σ_{sign} choice, as terms with coefficient `coef`.
      auto with = [&](std::vector<std::pair<int, double>>& t, int sign, double coef) {
        for (std::size_t r = 0; r < d.basics.size(); ++r) {
          if (sign_of[r][k] == sign) t.emplace_back(d.choice[r], coef);
        }
      };
      if (eq) {
        // The two rows of an equality pin p − q to one value only up to the
        // rounding of their right-hand sides (U − c less U is not exactly −c):
        // a few ulps apart they would leave no room at all, and CBC would cut
        // a feasible equality away (tests/regress/solver/milp-equal-point.json).
        // Each is loosened by a relative 1e-9; the exact schedule built from
        // the chosen relations (schedule()) decides feasibility afterwards.
        const auto slack = [](double m, double c) { return 1e-9 * std::max(1.0, std::abs(m) + std::abs(c)); };
        if (const double u = big_m(p.ub - q.lb); u > 0.0) {  // p − q − U·Σ> + U·above <= U
          std::vector<std::pair<int, double>> t;
          const double c = difference(p, q, t);
          with(t, 1, -u);
          t.emplace_back(above, u);
          f_.lp.le(fmt::format("{}_le{}", name, k), t, u - c + slack(u, c));
        }
        if (const double l = big_m(q.ub - p.lb); l > 0.0) {  // p − q + L'·Σ< − L'·above >= −L', L' = −L
          std::vector<std::pair<int, double>> t;
          const double c = difference(p, q, t);
          with(t, -1, l);
          t.emplace_back(above, -l);
          f_.lp.ge(fmt::format("{}_ge{}", name, k), t, -l - c - slack(l, c));
        }
      }
      if (lt) {
        if (const double m = big_m(p.ub - q.lb + delta); m > 0.0) {  // p − q + M·Σ< <= M − δ
          std::vector<std::pair<int, double>> t;
          const double c = difference(p, q, t);
          with(t, -1, m);
          f_.lp.le(fmt::format("{}_lt{}", name, k), t, m - delta - c);
        }
      }
      if (gt) {
        if (const double m = big_m(q.ub - p.lb + delta); m > 0.0) {  // p − q − M·Σ> >= δ − M
          std::vector<std::pair<int, double>> t;
          const double c = difference(p, q, t);
          with(t, 1, -m);
          f_.lp.ge(fmt::format("{}_gt{}", name, k), t, delta - m - c);
        }
      }
    }
    f_.disjunctions.push_back(std::move(d));
  }

  /// The time of milestone m of AND node v.
  Time milestone_time(int v, int m) const {
    const model::Milestone& ms = tn(v).milestones[at(m)];
    if (ms.at) return Time::constant(*ms.at);
    return {f_.milestone_col[at(v)][at(m)], 0.0, f_.lo[at(v)], std::max(f_.lo[at(v)], f_.hi[at(v)])};
  }

  void relations() {
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)] || f_.above[at(v)] < 0 || node(v).kind != NodeKind::And) continue;
      for (const model::IndexedConstraint& c : node(v).interval_constraints) {
        if (c.relation == temporal::allen::kUniversal) continue;
        Disjunction d;
        d.parent = v;
        d.first = c.first;
        d.second = c.second;
        std::vector<std::vector<int>> sign_of;
        for (int b = 0; b < 13; ++b) {
          if (!c.relation.has(b)) continue;
          d.basics.push_back(b);
          sign_of.emplace_back(signs_.allen[at(b)].begin(), signs_.allen[at(b)].end());
        }
        const std::vector<std::pair<Time, Time>> pairs{{start_of(c.first), start_of(c.second)},
                                                       {start_of(c.first), finish_of(c.second)},
                                                       {finish_of(c.first), start_of(c.second)},
                                                       {finish_of(c.first), finish_of(c.second)}};
        disjunction(std::move(d), pairs, sign_of, "rel_" + nid(c.first) + "_" + nid(c.second),
                    [](int b) { return kAllenWords[at(b)]; });
      }
      for (const model::IndexedPointConstraint& c : node(v).point_constraints) {
        if (c.relation == Relation::universal(temporal::kIntervalPoint)) continue;
        Disjunction d;
        d.parent = v;
        d.first = c.node;
        d.point = true;
        d.milestone = c.milestone;
        Time p = Time::constant(c.time);
        std::string point = safe(fmt::format("{}", c.time));
        if (c.milestone >= 0) {
          p = milestone_time(v, c.milestone);
          point = safe(tn(v).milestones[at(c.milestone)].id);
          if (p.col < 0) d.time = p.value;
        } else {
          d.time = c.time;
        }
        std::vector<std::vector<int>> sign_of;
        for (int b = 0; b < 5; ++b) {
          if (!c.relation.has(b)) continue;
          d.basics.push_back(b);
          sign_of.emplace_back(signs_.point[at(b)].begin(), signs_.point[at(b)].end());
        }
        const std::vector<std::pair<Time, Time>> pairs{{start_of(c.node), p}, {finish_of(c.node), p}};
        disjunction(std::move(d), pairs, sign_of, "pt_" + nid(c.node) + "_" + point, [](int b) { return kPointWords[at(b)]; });
      }
    }
  }

  /// A milestone lies within its AND node's interval (above the cut).
  void milestones() {
    for (const int v : ix_.preorder) {
      if (!f_.reachable[at(v)] || f_.above[at(v)] < 0 || node(v).kind != NodeKind::And) continue;
      for (std::size_t m = 0; m < tn(v).milestones.size(); ++m) {
        const Time t = milestone_time(v, static_cast<int>(m));
        const std::string id = safe(tn(v).milestones[m].id);
        implies_le("within_lo_" + id, f_.above[at(v)], start_of(v), t, 0.0);
        implies_le("within_hi_" + id, f_.above[at(v)], t, finish_of(v), 0.0);
      }
    }
  }

  /// The lowest common ancestor of two nodes.
  int lca(int a, int b) const {
    while (node(a).depth > node(b).depth) a = node(a).parent;
    while (node(b).depth > node(a).depth) b = node(b).parent;
    while (a != b) {
      a = node(a).parent;
      b = node(b).parent;
    }
    return a;
  }

  /// Reserve leaves one after another, the travel time apart.
  void reserves() {
    std::vector<std::pair<int, int>> kept;  // (node, award column)
    for (const int v : ix_.preorder) {
      for (const int a : f_.awards_on[at(v)]) {
        if (f_.awards[at(a)].bid < 0) kept.emplace_back(v, f_.awards[at(a)].col);
      }
    }
    std::sort(kept.begin(), kept.end());
    const double speed = in_.robots[at(ix_.auctioneer)].speed;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      for (std::size_t j = i + 1; j < kept.size(); ++j) {
        const int a = kept[i].first, b = kept[j].first;
        if (node(lca(a, b)).kind == NodeKind::Or) continue;  // never both in one solution tree
        ReservePair pr;
        pr.a = a;
        pr.b = b;
        pr.travel = model::distance(tn(a).location, tn(b).location) / speed;
        const std::string suffix = nid(a) + "_" + nid(b);
        pr.ab = f_.lp.column("order_" + suffix, 0.0, 1.0, true);
        pr.ba = f_.lp.column("order_" + nid(b) + "_" + nid(a), 0.0, 1.0, true);
        f_.order_binaries += 2;
        // Both kept ⇒ one of the orders.
        f_.lp.ge("orders_" + suffix, {{pr.ab, 1.0}, {pr.ba, 1.0}, {kept[i].second, -1.0}, {kept[j].second, -1.0}}, -1.0);
        implies_le("travel_" + suffix, pr.ab, finish_of(a), start_of(b), -pr.travel);
        implies_le("travel_" + nid(b) + "_" + nid(a), pr.ba, finish_of(b), start_of(a), -pr.travel);
        f_.reserve_pairs.push_back(pr);
      }
    }
  }
};

// ---------------------------------------------------------------------------
// CBC.

struct CbcRun {
  bool has_solution = false;
  bool optimal = false;
  bool infeasible = false;
  std::vector<double> x;
  double objective = kInf;
  double bound = 0.0;
  std::uint64_t nodes = 0;
  std::uint64_t iterations = 0;
  double seconds = 0.0;
  bool stopped = false;  ///< by a limit (the deadline before CBC started counts)
  std::string error;
};

int no_callback(CbcModel* /*model*/, int /*where*/) { return 0; }

/// Reads what CBC found into `run`.
CbcRun finish(CbcModel& model, const LpModel& lp, CbcRun& run, Clock::time_point t0) {
  run.seconds = seconds_since(t0);
  run.nodes = static_cast<std::uint64_t>(std::max(0, model.getNodeCount()));
  run.iterations = static_cast<std::uint64_t>(std::max(0, model.getIterationCount()));
  run.infeasible = model.isProvenInfeasible();
  run.optimal = model.isProvenOptimal();
  run.bound = model.getBestPossibleObjValue();
  run.stopped = model.isSecondsLimitReached() || model.isNodeLimitReached();
  if (model.bestSolution() != nullptr && !run.infeasible) {
    run.has_solution = true;
    run.x.assign(model.bestSolution(), model.bestSolution() + lp.cols().size());
    run.objective = model.getObjValue();
  }
  if (!run.optimal && !run.infeasible && !run.has_solution && !model.isSecondsLimitReached() && !model.isNodeLimitReached()) {
    // Stopped without a proof either way and not by a limit: say so rather than guess.
    run.error = fmt::format("CBC stopped without a result (status {}, secondary status {})", model.status(),
                            model.secondaryStatus());
  }
  return std::move(run);
}

/// Loads the model into Clp's interface (integer columns marked).
void load(const LpModel& lp, OsiClpSolverInterface& solver) {
  CoinPackedMatrix m(false, 0, 0);
  m.setDimensions(0, static_cast<int>(lp.cols().size()));
  std::vector<double> rlb, rub;
  for (const LpRow& r : lp.rows()) {
    std::vector<int> idx;
    std::vector<double> val;
    for (const auto& [c, v] : r.terms) {
      idx.push_back(c);
      val.push_back(v);
    }
    m.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
    rlb.push_back(r.lb == -kInf ? -COIN_DBL_MAX : r.lb);
    rub.push_back(r.ub == kInf ? COIN_DBL_MAX : r.ub);
  }
  std::vector<double> clb, cub, obj;
  for (const LpColumn& c : lp.cols()) {
    clb.push_back(c.lb);
    cub.push_back(c.ub);
    obj.push_back(c.obj);
  }
  solver.loadProblem(m, clb.data(), cub.data(), obj.data(), rlb.data(), rub.data());
  for (std::size_t j = 0; j < lp.cols().size(); ++j) {
    if (lp.cols()[j].integer) solver.setInteger(static_cast<int>(j));
  }
}

/// CBC on `lp` until `deadline` (wall clock, CBC's own clock set to elapsed
/// time: its default, CPU time, runs past the wall clock).
CbcRun run_cbc(const LpModel& lp, const MilpOptions& o, temporal::Deadline deadline) {
  CbcRun run;
  const auto t0 = Clock::now();
  OsiClpSolverInterface solver;
  load(lp, solver);
  // What is left once the model is loaded; none left: stopped unstarted.
  const double time_limit = deadline.none() ? 0.0 : deadline.seconds_left();
  if (!deadline.none() && !(time_limit > 0.0)) {
    run.stopped = true;
    run.seconds = seconds_since(t0);
    return run;
  }
  solver.messageHandler()->setLogLevel(o.log_level);
  // Strict rows put two times δ = 1e-5 apart in rows whose big-M is in the
  // hundreds: δ/M is near Clp's primal tolerance (1e-7) once rows are
  // scaled, and presolve/postsolve loses that much too. Unscaled rows, a
  // primal tolerance of 1e-9 and no presolve keep δ visible (without them
  // CBC 2.10 found solutions, discarded them "on closer inspection" and
  // declared feasible models infeasible: tests/regress/solver/cbc-*.json).
  solver.setHintParam(OsiDoScale, false, OsiHintDo);
  solver.setHintParam(OsiDoPresolveInInitial, false, OsiHintDo);
  solver.setHintParam(OsiDoPresolveInResolve, false, OsiHintDo);
  solver.setDblParam(OsiPrimalTolerance, kPrimalTolerance);
  CbcModel model(solver);
  model.setUseElapsedTime(true);
  model.setLogLevel(o.log_level);
  model.messageHandler()->setLogLevel(o.log_level);
  const double allowable_gap = std::max(1e-10, o.limits.tolerance / 2.0);
  if (o.plain_branch_and_bound) {
    model.setIntegerTolerance(1e-9);
    model.setAllowableGap(allowable_gap);
    model.setAllowableFractionGap(0.0);
    model.setAllowablePercentageGap(0.0);
    if (time_limit > 0.0) model.setMaximumSeconds(time_limit);
    if (o.limits.node_limit > 0) model.setMaximumNodes(static_cast<int>(std::min<std::uint64_t>(o.limits.node_limit, 1U << 30U)));
    model.initialSolve();
    model.branchAndBound();
    return finish(model, lp, run, t0);
  }
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  // A binary 1e-9 off integral moves a big-M row by at most M·1e-9, far
  // below δ; CBC's default (1e-6) could move it by more than δ.
  std::vector<std::string> args{"coba", "-log", std::to_string(o.log_level), "-slog", std::to_string(o.log_level),
                                "-integerTolerance", "1e-9", "-ratioGap", "0", "-allowableGap",
                                fmt::format("{}", allowable_gap), "-presolve", "off", "-scaling", "off",
                                "-primalTolerance", fmt::format("{}", kPrimalTolerance), "-timeMode", "elapsed"};
  if (time_limit > 0.0) {
    args.push_back("-seconds");
    args.push_back(fmt::format("{}", time_limit));
  }
  if (o.limits.node_limit > 0) {
    args.push_back("-maxNodes");
    args.push_back(std::to_string(o.limits.node_limit));
  }
  args.push_back("-solve");
  args.push_back("-quit");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const int rc = CbcMain1(static_cast<int>(argv.size()), argv.data(), model, no_callback, data);
  if (rc != 0 && model.bestSolution() == nullptr && !model.isProvenInfeasible()) {
    run.seconds = seconds_since(t0);
    run.error = fmt::format("CBC returned {} (status {}, secondary status {})", rc, model.status(), model.secondaryStatus());
    return run;
  }
  return finish(model, lp, run, t0);
}

// ---------------------------------------------------------------------------
// From CBC's solution to an allocation with an exact schedule.

struct Schedule {
  bool ok = false;
  model::Allocation allocation;
  double cost = 0.0;
  double gap = 0.0;
  std::string why;
};

bool set(const std::vector<double>& x, int col) { return col >= 0 && x[at(col)] > kHalf; }

class Scheduler {
 public:
  Scheduler(const IndexedInstance& ix, const Formulation& f, const SignTables& signs, const std::vector<double>& x)
      : ix_(ix), in_(*ix.source), f_(f), signs_(signs), x_(x) {}

  /// The earliest schedule of CBC's scenario, strict comparisons `gap`
  /// apart; `noise` loosens every bound (0: exact).
  Schedule run(double gap, double noise) {
    Schedule out;
    gap_ = gap;
    noise_ = noise;
    stn_ = {};
    stn_.nodes = 1;
    const std::size_t n = ix_.nodes.size();
    s_.assign(n, -1);
    e_.assign(n, -1);
    award_.assign(n, -1);
    ms_.assign(n, {});
    // The cut and the winners, as CBC set them.
    for (const int v : ix_.preorder) {
      if (!set(x_, f_.active[at(v)])) continue;
      int awards = 0;
      for (const int a : f_.awards_on[at(v)]) {
        if (set(x_, f_.awards[at(a)].col)) {
          award_[at(v)] = a;
          ++awards;
        }
      }
      const bool above = set(x_, f_.above[at(v)]);
      if (awards + (above ? 1 : 0) != 1) {
        out.why = fmt::format("node {} is active but not exactly one of awarded and above the cut", in_.tree.nodes[at(v)].id);
        return out;
      }
      s_[at(v)] = stn_.nodes++;
      e_[at(v)] = stn_.nodes++;
    }
    if (s_[at(ix_.root)] < 0) {
      out.why = "the root is not active";
      return out;
    }
    if (!robots_once(out.why)) return out;
    for (const int v : ix_.preorder) {
      if (s_[at(v)] < 0) continue;
      if (!node_constraints(v, out.why)) return out;
    }
    reserve_constraints();
    const temporal::StnResult r = temporal::solve_stn(stn_, 1.0);
    if (!r.consistent) {
      out.why = "the scenario CBC chose has no exact schedule";
      return out;
    }
    // Re-check every difference constraint on the times found.
    for (const temporal::DifferenceConstraint& c : stn_.constraints) {
      if (r.times[at(c.to)] - r.times[at(c.from)] > c.bound + kNoise) {
        out.why = "the schedule misses one of its own constraints";
        return out;
      }
    }
    // The allocation, awards in pre-order.
    model::Allocation& alloc = out.allocation;
    alloc.method = "coba milp (CBC)";
    double total = 0.0;
    for (const int v : ix_.preorder) {
      if (award_[at(v)] < 0) continue;
      const AwardVar& a = f_.awards[at(award_[at(v)])];
      model::Award award;
      award.node = in_.tree.nodes[at(v)].id;
      if (a.bid < 0) {
        award.winner = model::WinnerKind::Reserve;
      } else {
        const model::IndexedBid& b = ix_.bids[at(a.bid)];
        award.robot = in_.robots[at(b.robot)].id;
        if (b.executor >= 0) {
          award.winner = model::WinnerKind::Indirect;
          award.executor = in_.robots[at(b.executor)].id;
        }
      }
      award.start = r.times[at(s_[at(v)])];
      award.cost = a.cost;
      total += a.cost;
      alloc.awards.push_back(std::move(award));
    }
    for (const int v : ix_.preorder) {
      for (std::size_t m = 0; m < ms_[at(v)].size(); ++m) {
        if (ms_[at(v)][m] >= 0) alloc.milestones[in_.tree.nodes[at(v)].milestones[m].id] = r.times[at(ms_[at(v)][m])];
      }
    }
    alloc.total_cost = total;
    out.cost = total;
    out.gap = gap;
    out.ok = true;
    return out;
  }

 private:
  const IndexedInstance& ix_;
  const model::Instance& in_;
  const Formulation& f_;
  const SignTables& signs_;
  const std::vector<double>& x_;
  double gap_ = 0.0;
  double noise_ = 0.0;
  temporal::Stn stn_;
  std::vector<int> s_, e_, award_;
  std::vector<std::vector<int>> ms_;

  /// t_to − t_from <= bound (node 0 the origin).
  void le(int from, int to, double bound) { stn_.constraints.push_back({from, to, bound + noise_, false}); }
  /// t_a − t_b <= c, t_a and t_b STN nodes or, for node 0, the origin.
  void diff_le(int a, int b, double c) { le(b, a, c); }

  bool robots_once(std::string& why) const {
    std::vector<int> uses(in_.robots.size(), 0);
    for (const int a : award_) {
      if (a < 0 || f_.awards[at(a)].bid < 0) continue;
      const model::IndexedBid& b = ix_.bids[at(f_.awards[at(a)].bid)];
      ++uses[at(b.robot)];
      if (b.executor >= 0) ++uses[at(b.executor)];
    }
    for (std::size_t r = 0; r < uses.size(); ++r) {
      if (uses[r] > 1) {
        why = fmt::format("robot {} is used {} times", in_.robots[r].id, uses[r]);
        return false;
      }
    }
    return true;
  }

  /// An STN node for a time of the model: milestone or constant (origin + value).
  struct Point {
    int node = 0;
    double offset = 0.0;  ///< the time is t_node + offset
  };

  /// p − q <= c on points.
  void point_le(Point p, Point q, double c) { diff_le(p.node, q.node, c - p.offset + q.offset); }

  void apply_sign(Point p, Point q, int s) {
    if (s < 0) point_le(p, q, -gap_ - noise_);  // p <= q − δ (the noise is added back by le)
    else if (s > 0) point_le(q, p, -gap_ - noise_);
    else {
      point_le(p, q, 0.0);
      point_le(q, p, 0.0);
    }
  }

  bool node_constraints(int v, std::string& why) {
    const model::IndexedNode& nd = ix_.nodes[at(v)];
    const model::TaskNode& t = in_.tree.nodes[at(v)];
    const int s = s_[at(v)], e = e_[at(v)];
    // Windows of v itself (its ancestors' hold through the hulls).
    if (t.window.release) diff_le(0, s, -*t.window.release);
    if (t.window.deadline) diff_le(e, 0, *t.window.deadline);
    if (award_[at(v)] >= 0) {
      const AwardVar& a = f_.awards[at(award_[at(v)])];
      diff_le(e, s, a.duration);
      diff_le(s, e, -a.duration);
      diff_le(0, s, -a.earliest);
      return true;
    }
    // Above the cut.
    if (nd.kind == NodeKind::Or) {
      int chosen = -1;
      for (const int c : nd.children) {
        if (s_[at(c)] >= 0) chosen = c;
      }
      if (chosen < 0) {
        why = fmt::format("OR node {} above the cut has no active child", t.id);
        return false;
      }
      diff_le(s, s_[at(chosen)], 0.0);
      diff_le(s_[at(chosen)], s, 0.0);
      diff_le(e, e_[at(chosen)], 0.0);
      diff_le(e_[at(chosen)], e, 0.0);
      return true;
    }
    for (std::size_t k = 0; k < nd.children.size(); ++k) {
      const int c = nd.children[k];
      if (s_[at(c)] < 0) {
        why = fmt::format("AND node {} above the cut has an inactive child", t.id);
        return false;
      }
      diff_le(s, s_[at(c)], 0.0);
      diff_le(e_[at(c)], e, 0.0);
    }
    if (f_.exact[at(v)]) {
      int ws = -1, we = -1;
      for (std::size_t k = 0; k < nd.children.size(); ++k) {
        if (set(x_, f_.start_witness[at(v)][k])) ws = nd.children[k];
        if (set(x_, f_.finish_witness[at(v)][k])) we = nd.children[k];
      }
      if (ws < 0 || we < 0) {
        why = fmt::format("AND node {} above the cut has no hull witness", t.id);
        return false;
      }
      diff_le(s_[at(ws)], s, 0.0);
      diff_le(e, e_[at(we)], 0.0);
    }
    // Milestones: free ones get a node; all lie within v.
    ms_[at(v)].assign(t.milestones.size(), -1);
    std::vector<Point> mpoint(t.milestones.size());
    for (std::size_t m = 0; m < t.milestones.size(); ++m) {
      if (t.milestones[m].at) {
        mpoint[m] = {0, *t.milestones[m].at};
      } else {
        ms_[at(v)][m] = stn_.nodes++;
        mpoint[m] = {ms_[at(v)][m], 0.0};
      }
      point_le({s, 0.0}, mpoint[m], 0.0);
      point_le(mpoint[m], {e, 0.0}, 0.0);
    }
    // The relations CBC chose.
    for (const Disjunction& d : f_.disjunctions) {
      if (d.parent != v) continue;
      int chosen = -1;
      for (std::size_t k = 0; k < d.basics.size(); ++k) {
        if (set(x_, d.choice[k])) chosen = static_cast<int>(k);
      }
      if (chosen < 0) {
        why = fmt::format("a relation under {} has no basic relation chosen", t.id);
        return false;
      }
      const int b = d.basics[at(chosen)];
      const Point xs{s_[at(d.first)], 0.0}, xe{e_[at(d.first)], 0.0};
      if (d.point) {
        const Point p = d.milestone >= 0 ? mpoint[at(d.milestone)] : Point{0, d.time};
        apply_sign(xs, p, signs_.point[at(b)][0]);
        apply_sign(xe, p, signs_.point[at(b)][1]);
      } else {
        const Point ys{s_[at(d.second)], 0.0}, ye{e_[at(d.second)], 0.0};
        apply_sign(xs, ys, signs_.allen[at(b)][0]);
        apply_sign(xs, ye, signs_.allen[at(b)][1]);
        apply_sign(xe, ys, signs_.allen[at(b)][2]);
        apply_sign(xe, ye, signs_.allen[at(b)][3]);
      }
    }
    return true;
  }

  void reserve_constraints() {
    for (const ReservePair& p : f_.reserve_pairs) {
      const bool a_kept = award_[at(p.a)] >= 0 && f_.awards[at(award_[at(p.a)])].bid < 0;
      const bool b_kept = award_[at(p.b)] >= 0 && f_.awards[at(award_[at(p.b)])].bid < 0;
      if (!a_kept || !b_kept) continue;
      if (set(x_, p.ab)) diff_le(e_[at(p.a)], s_[at(p.b)], -p.travel);
      else diff_le(e_[at(p.b)], s_[at(p.a)], -p.travel);
    }
  }
};

/// Exact first; then with floating-point noise absorbed (sums of decimal
/// data can miss a tight bound by an ulp); then with δ/2 (CBC's tolerances
/// may leave a tight scenario a hair infeasible at δ).
Schedule schedule(const IndexedInstance& ix, const Formulation& f, const SignTables& signs, const std::vector<double>& x,
                  double delta) {
  Scheduler s(ix, f, signs, x);
  Schedule out = s.run(delta, 0.0);
  if (out.ok) return out;
  for (const double gap : {delta, delta / 2.0}) {
    Schedule loose = s.run(gap, kNoise);
    if (loose.ok) return loose;
  }
  return out;
}

// ---------------------------------------------------------------------------
// Candidate absent: no cut exists even ignoring robots and time.

struct Coverage {
  bool coverable = false;
  std::vector<std::string> blocking;  ///< leaves with no offer that block every cut
};

void blocking_leaves(const IndexedInstance& ix, const std::vector<bool>& cov, int v, std::vector<std::string>& out) {
  if (cov[at(v)]) return;
  const model::IndexedNode& nd = ix.nodes[at(v)];
  if (nd.kind == NodeKind::Leaf) {
    out.push_back(ix.source->tree.nodes[at(v)].id);
    return;
  }
  for (const int c : nd.children) blocking_leaves(ix, cov, c, out);
}

Coverage coverage(const IndexedInstance& ix) {
  std::vector<bool> cov(ix.nodes.size(), false);
  for (auto it = ix.preorder.rbegin(); it != ix.preorder.rend(); ++it) {
    const int v = *it;
    const model::IndexedNode& nd = ix.nodes[at(v)];
    bool own = nd.kind == NodeKind::Leaf && nd.reserve >= 0;
    for (const int b : nd.bids) own = own || clearable(ix, ix.bids[at(b)]);
    bool below = false;
    if (nd.kind == NodeKind::And) {
      below = std::all_of(nd.children.begin(), nd.children.end(), [&](int c) { return static_cast<bool>(cov[at(c)]); });
    } else if (nd.kind == NodeKind::Or) {
      below = std::any_of(nd.children.begin(), nd.children.end(), [&](int c) { return static_cast<bool>(cov[at(c)]); });
    }
    cov[at(v)] = own || below;
  }
  Coverage out;
  out.coverable = cov[at(ix.root)];
  if (!out.coverable) blocking_leaves(ix, cov, ix.root, out.blocking);
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

void fill_stats(MilpStats& st, const Formulation& f) {
  st.variables = static_cast<int>(f.lp.cols().size());
  st.binaries = static_cast<int>(std::count_if(f.lp.cols().begin(), f.lp.cols().end(), [](const LpColumn& c) { return c.integer; }));
  st.continuous = st.variables - st.binaries;
  st.constraints = static_cast<int>(f.lp.rows().size());
  st.nonzeros = 0;
  for (const LpRow& r : f.lp.rows()) st.nonzeros += static_cast<int>(r.terms.size());
  st.witness_binaries = f.witness_binaries;
  st.relation_binaries = f.relation_binaries;
  st.order_binaries = f.order_binaries;
  st.horizon = f.horizon;
  st.largest_big_m = f.largest_m;
}

/// CBC on `lp`; an infeasibility claim of the standard driver is confirmed
/// by plain branch and bound (no presolve, no preprocessing) before it is
/// believed. Counts the runs in `stats`.
CbcRun solve_confirmed(const LpModel& lp, const MilpOptions& o, temporal::Deadline deadline, MilpStats& stats) {
  CbcRun run = run_cbc(lp, o, deadline);
  auto count = [&](const CbcRun& r) {
    ++stats.cbc_solves;
    stats.cbc_nodes += r.nodes;
    stats.cbc_iterations += r.iterations;
    stats.cbc_seconds += r.seconds;
  };
  count(run);
  if (run.error.empty() && run.infeasible && !o.plain_branch_and_bound) {
    MilpOptions plain = o;
    plain.plain_branch_and_bound = true;
    CbcRun check = run_cbc(lp, plain, deadline);
    count(check);
    ++stats.infeasibility_checks;
    if (check.error.empty() && !check.infeasible) {
      ++stats.infeasibility_overruled;
      run = std::move(check);
    }
  }
  return run;
}

/// Why an infeasible instance is: robots (the model without time is
/// infeasible too) or time; unclassified if the deadline comes first.
void classify(const IndexedInstance& ix, const MilpOptions& o, const SignTables& signs, temporal::Deadline deadline,
              MilpResult& result) {
  ClearingResult& r = result.clearing;
  r.status = ClearingStatus::Unallocatable;
  r.has_allocation = false;
  r.cost = kInf;
  r.lower_bound = kInf;
  Formulation plain = Builder(ix, o, signs, false).build();
  // The time-free model is an assignment problem: no node limit, but the
  // same deadline.
  MilpOptions unlimited = o;
  unlimited.limits.node_limit = 0;
  const CbcRun run = solve_confirmed(plain.lp, unlimited, deadline, result.stats);
  if (run.error.empty() && !run.has_solution && !run.infeasible) {
    r.reason = UnallocatableReason::Unclassified;
    r.explanation =
        "no cut and winners meet the robots and the temporal constraints together; whether robots alone can staff a "
        "cut was not settled within the time limit";
    return;
  }
  if (!run.error.empty()) {
    result.error = run.error;
    r.status = ClearingStatus::Limit;
    r.lower_bound = 0.0;
    return;
  }
  if (!run.has_solution) {
    r.reason = UnallocatableReason::RobotConflict;
    r.explanation =
        "every cut that the bids can cover needs some robot twice (as winner, relay or executor): the model without "
        "temporal constraints is infeasible too";
    return;
  }
  std::vector<std::string> awards;
  for (const AwardVar& a : plain.awards) {
    if (!set(run.x, a.col)) continue;
    const std::string& node = ix.source->tree.nodes[at(a.node)].id;
    if (a.bid < 0) {
      awards.push_back(node + " (reserve)");
    } else {
      const model::IndexedBid& b = ix.bids[at(a.bid)];
      awards.push_back(node + " (" + ix.source->robots[at(b.robot)].id +
                       (b.executor >= 0 ? " for " + ix.source->robots[at(b.executor)].id : std::string()) + ")");
    }
  }
  r.reason = UnallocatableReason::Temporal;
  r.explanation = fmt::format(
      "robots can staff a cut (e.g. {}), but no cut and winners have a schedule that meets the windows, earliest "
      "starts, travel times and temporal constraints",
      join(awards));
}

}  // namespace

MilpResult solve_milp(const IndexedInstance& ix, const MilpOptions& options) {
  const auto t0 = Clock::now();
  // One deadline for the whole call: building, CBC, its confirmation and
  // the classification each get what is left.
  const temporal::Deadline deadline = temporal::Deadline::after(options.limits.time_limit_s, t0);
  MilpResult result;
  ClearingResult& r = result.clearing;
  if (const std::string bad = check_options(options); !bad.empty()) {
    result.error = bad;
    return result;
  }
  const SignTables signs = derive_signs();
  if (!signs.ok) {
    result.error = "the endpoint conditions of the basic relations could not be derived";
    return result;
  }
  const Coverage cov = coverage(ix);
  if (!cov.coverable) {
    r.status = ClearingStatus::Unallocatable;
    r.reason = UnallocatableReason::CandidateAbsent;
    r.absent_leaves = cov.blocking;
    r.cost = kInf;
    r.lower_bound = kInf;
    r.explanation = fmt::format("no cut avoids the leaves without a usable bid or reserve: {}", join(cov.blocking));
    result.stats.seconds = seconds_since(t0);
    return result;
  }
  const Formulation f = Builder(ix, options, signs, true).build();
  fill_stats(result.stats, f);
  CbcRun run = solve_confirmed(f.lp, options, deadline, result.stats);
  if (!run.error.empty()) {
    result.error = run.error;
    result.stats.seconds = seconds_since(t0);
    return result;
  }
  if (run.infeasible) {
    classify(ix, options, signs, deadline, result);
    result.stats.seconds = seconds_since(t0);
    return result;
  }
  r.status = run.optimal ? ClearingStatus::Optimal : ClearingStatus::Limit;
  r.lower_bound = run.bound;
  if (run.has_solution) {
    Schedule s = schedule(ix, f, signs, run.x, options.strict_gap);
    if (s.ok) {
      r.has_allocation = true;
      r.allocation = std::move(s.allocation);
      r.cost = s.cost;
      result.stats.schedule_gap = s.gap;
      if (r.status == ClearingStatus::Optimal) r.lower_bound = std::min(run.bound, s.cost);
    } else {
      r.status = ClearingStatus::Limit;
      r.explanation = "CBC's solution could not be made an exact schedule: " + s.why;
    }
  } else if (r.status == ClearingStatus::Optimal) {
    r.status = ClearingStatus::Limit;
    r.explanation = "CBC reported optimality without a solution";
  }
  if (r.status == ClearingStatus::Limit && r.explanation.empty()) {
    r.explanation = fmt::format("stopped by a limit after {} CBC nodes", run.nodes);
  }
  result.stats.seconds = seconds_since(t0);
  return result;
}

LpExport write_lp(const IndexedInstance& ix, const MilpOptions& options, std::ostream& out) {
  LpExport e;
  if (const std::string bad = check_options(options); !bad.empty()) {
    e.error = bad;
    return e;
  }
  const SignTables signs = derive_signs();
  if (!signs.ok) {
    e.error = "the endpoint conditions of the basic relations could not be derived";
    return e;
  }
  const Formulation f = Builder(ix, options, signs, true).build();
  const LpModel& lp = f.lp;
  if (lp.rows().empty()) {
    e.error = "the model has no rows (the root has no way to be covered)";
    return e;
  }
  OsiClpSolverInterface solver;
  load(lp, solver);
  std::vector<char> integrality;
  for (const LpColumn& c : lp.cols()) integrality.push_back(c.integer ? 1 : 0);
  CoinLpIO io;
  io.messageHandler()->setLogLevel(0);
  io.setLpDataWithoutRowAndColNames(*solver.getMatrixByRow(), solver.getColLower(), solver.getColUpper(),
                                    solver.getObjCoefficients(), integrality.data(), solver.getRowLower(),
                                    solver.getRowUpper());
  std::vector<const char*> rows, cols;
  for (const LpRow& r : lp.rows()) rows.push_back(r.name.c_str());
  rows.push_back("cost");
  for (const LpColumn& c : lp.cols()) cols.push_back(c.name.c_str());
  if (io.are_invalid_names(rows.data(), static_cast<int>(rows.size()), true) != 0 ||
      io.are_invalid_names(cols.data(), static_cast<int>(cols.size()), false) != 0) {
    e.error = "the model's names are not valid LP names";
    return e;
  }
  io.setLpDataRowAndColNames(rows.data(), cols.data());
  char* buffer = nullptr;
  std::size_t size = 0;
  FILE* mem = open_memstream(&buffer, &size);
  if (mem == nullptr) {
    e.error = "could not open a memory stream for the LP text";
    return e;
  }
  const int rc = io.writeLp(mem, 1e-12, 8, 15, true);
  std::fclose(mem);
  if (rc != 0 && buffer != nullptr) {
    std::free(buffer);
    buffer = nullptr;
  }
  if (buffer == nullptr) {
    e.error = "CoinLpIO could not write the model";
    return e;
  }
  out.write(buffer, static_cast<std::streamsize>(size));
  std::free(buffer);
  if (!out) {
    e.error = "writing the LP text failed";
    return e;
  }
  e.ok = true;
  e.rows = static_cast<int>(lp.rows().size());
  e.columns = static_cast<int>(lp.cols().size());
  return e;
}

}  // namespace coba::solver
