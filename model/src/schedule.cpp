#include "coba/model/schedule.hpp"

#include <array>
#include <fmt/format.h>
#include <optional>

#include "coba/model/tree_network.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::model {
namespace {

using temporal::Conjunction;
using temporal::DifferenceConstraint;
using temporal::Relation;

/// -1 (<), 0 (=), +1 (>).
using Order = int;

/// For each basic relation of a sort pair, the order of (x−, y−), (x−, y+),
/// (x+, y−), (x+, y+), read off an example from the endpoint semantics.
struct EndpointOrders {
  std::array<std::array<Order, 4>, 13> orders{};
};

EndpointOrders derive_orders(temporal::SortPair pair) {
  EndpointOrders out;
  const auto cmp = [](std::int64_t a, std::int64_t b) { return a < b ? -1 : (a > b ? 1 : 0); };
  for (std::int64_t xl = 0; xl < 5; ++xl) {
    for (std::int64_t xh = xl; xh < 5; ++xh) {
      for (std::int64_t yl = 0; yl < 5; ++yl) {
        for (std::int64_t yh = yl; yh < 5; ++yh) {
          const temporal::Endpoints x{xl, xh}, y{yl, yh};
          const int b = temporal::basic_between(pair, x, y);
          if (b < 0) continue;
          out.orders[static_cast<std::size_t>(b)] = {cmp(xl, yl), cmp(xl, yh), cmp(xh, yl), cmp(xh, yh)};
        }
      }
    }
  }
  return out;
}

const EndpointOrders& orders_for(temporal::SortPair pair) {
  static const EndpointOrders ii = derive_orders(temporal::kIntervalInterval);
  static const EndpointOrders ip = derive_orders(temporal::kIntervalPoint);
  return pair == temporal::kIntervalInterval ? ii : ip;
}

/// One constraint group, with what it means to the user. Fixed groups are
/// structure (durations, the hull) and never part of a core.
struct Item {
  std::string label;
  bool fixed = false;
  std::vector<DifferenceConstraint> always;
  std::vector<temporal::Disjunction> disjunctions;
};

/// A time point of the DTP: a node of the STN, plus a constant offset
/// (absolute times are the origin plus their value).
struct Term {
  int node = 0;
  double offset = 0.0;
};

/// t(a) − t(b) ≤ c (strict: <), as a difference constraint.
DifferenceConstraint le(Term a, Term b, double c, bool strict = false) {
  return {b.node, a.node, c - a.offset + b.offset, strict};
}

/// Constraints making `order` hold between terms a and b.
void order(Conjunction& out, Term a, Term b, Order o) {
  if (o < 0) {
    out.push_back(le(a, b, 0.0, true));
  } else if (o > 0) {
    out.push_back(le(b, a, 0.0, true));
  } else {
    out.push_back(le(a, b, 0.0));
    out.push_back(le(b, a, 0.0));
  }
}

class Compiler {
 public:
  /// `open`: nodes on the cut still to be covered (a partial allocation).
  Compiler(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards, std::vector<int> open = {})
      : ix_(ix), awards_(awards), open_(std::move(open)) {}

  /// Builds the items; empty string, or what is wrong with the cut.
  std::string build() {
    const std::size_t n = ix_.nodes.size();
    awarded_.assign(n, -1);
    for (std::size_t k = 0; k < awards_.size(); ++k) {
      const int v = awards_[k].node;
      if (v < 0 || static_cast<std::size_t>(v) >= n) return "award on an unknown node";
      if (awarded_[static_cast<std::size_t>(v)] >= 0) return fmt::format("two awards on {}", id(v));
      awarded_[static_cast<std::size_t>(v)] = static_cast<int>(k);
    }
    for (const int v : open_) {
      if (v < 0 || static_cast<std::size_t>(v) >= n) return "an unknown open node";
      if (awarded_[static_cast<std::size_t>(v)] != -1) return fmt::format("{} is open and awarded", id(v));
      awarded_[static_cast<std::size_t>(v)] = kOpen;
    }
    // Nodes above the cut: proper ancestors of awards; walk the solution tree.
    above_.assign(n, 0);
    chosen_.assign(n, -1);
    std::vector<int> on_cut;
    for (const ScheduledAward& a : awards_) on_cut.push_back(a.node);
    on_cut.insert(on_cut.end(), open_.begin(), open_.end());
    for (const int cut_node : on_cut) {
      int v = ix_.nodes[static_cast<std::size_t>(cut_node)].parent;
      int child = cut_node;
      while (v >= 0) {
        if (awarded_[static_cast<std::size_t>(v)] != -1) return fmt::format("{} is below the awarded {}", id(cut_node), id(v));
        above_[static_cast<std::size_t>(v)] = 1;
        if (ix_.nodes[static_cast<std::size_t>(v)].kind == NodeKind::Or) {
          int& c = chosen_[static_cast<std::size_t>(v)];
          if (c >= 0 && c != child) return fmt::format("OR node {} has awards under two children", id(v));
          c = child;
        }
        child = v;
        v = ix_.nodes[static_cast<std::size_t>(v)].parent;
      }
    }
    if (awarded_[static_cast<std::size_t>(ix_.root)] == -1 && above_[static_cast<std::size_t>(ix_.root)] == 0) {
      return "no award: the root is uncovered";
    }
    for (std::size_t v = 0; v < n; ++v) {
      if (above_[v] == 0) continue;
      const IndexedNode& node = ix_.nodes[v];
      if (node.kind == NodeKind::Leaf) return fmt::format("leaf {} has awards below it", id(static_cast<int>(v)));
      if (node.kind == NodeKind::And) {
        for (const int c : node.children) {
          if (awarded_[static_cast<std::size_t>(c)] == -1 && above_[static_cast<std::size_t>(c)] == 0) {
            return fmt::format("{} (a child of AND node {}) is uncovered", id(c), id(static_cast<int>(v)));
          }
        }
      }
    }
    // Time points: origin, start/end of every node on or above the cut, free milestones.
    start_.assign(n, -1);
    end_.assign(n, -1);
    int next = 1;
    for (const int v : ix_.preorder) {
      if (!on_or_above(v)) continue;
      start_[static_cast<std::size_t>(v)] = next++;
      end_[static_cast<std::size_t>(v)] = next++;
    }
    milestone_point_.clear();
    for (const int v : ix_.preorder) {
      if (above_[static_cast<std::size_t>(v)] == 0 || ix_.nodes[static_cast<std::size_t>(v)].kind != NodeKind::And) continue;
      const auto& ms = ix_.source->tree.nodes[static_cast<std::size_t>(v)].milestones;
      for (std::size_t m = 0; m < ms.size(); ++m) {
        if (ms[m].at) {
          milestone_point_[{v, static_cast<int>(m)}] = Term{0, *ms[m].at};
        } else {
          milestone_point_[{v, static_cast<int>(m)}] = Term{next, 0.0};
          free_milestones_.push_back({v, static_cast<int>(m), next});
          ++next;
        }
      }
    }
    nodes_ = next;
    durations();
    windows();
    hull();
    sibling_constraints();
    reserves();
    return {};
  }

  [[nodiscard]] temporal::Dtp dtp(const std::vector<char>& keep) const {
    temporal::Dtp d;
    d.nodes = nodes_;
    for (std::size_t k = 0; k < items_.size(); ++k) {
      if (!items_[k].fixed && keep[k] == 0) continue;
      d.always.insert(d.always.end(), items_[k].always.begin(), items_[k].always.end());
      d.disjunctions.insert(d.disjunctions.end(), items_[k].disjunctions.begin(), items_[k].disjunctions.end());
    }
    return d;
  }

  [[nodiscard]] const std::vector<Item>& items() const { return items_; }
  [[nodiscard]] int start_point(int v) const { return start_[static_cast<std::size_t>(v)]; }
  struct FreeMilestone {
    int node, index, point;
  };
  [[nodiscard]] const std::vector<FreeMilestone>& free_milestones() const { return free_milestones_; }

 private:
  static constexpr int kOpen = -2;  // awarded_ of an open node
  [[nodiscard]] bool on_or_above(int v) const {
    return above_[static_cast<std::size_t>(v)] != 0 || awarded_[static_cast<std::size_t>(v)] != -1;
  }
  [[nodiscard]] const std::string& id(int v) const { return ix_.source->tree.nodes[static_cast<std::size_t>(v)].id; }
  [[nodiscard]] Term s(int v) const { return {start_[static_cast<std::size_t>(v)], 0.0}; }
  [[nodiscard]] Term e(int v) const { return {end_[static_cast<std::size_t>(v)], 0.0}; }
  static Term origin(double t) { return {0, t}; }

  struct Winner {
    double duration, earliest_start;
    std::string who;
  };
  [[nodiscard]] Winner winner(const ScheduledAward& a) const {
    if (a.bid < 0) {
      const Reserve& r = ix_.source->auction.reserves[static_cast<std::size_t>(ix_.nodes[static_cast<std::size_t>(a.node)].reserve)];
      return {r.duration, r.earliest_start, "the auctioneer's reserve"};
    }
    const IndexedBid& b = ix_.bids[static_cast<std::size_t>(a.bid)];
    const auto& robots = ix_.source->robots;
    std::string who = robots[static_cast<std::size_t>(b.robot)].id;
    if (b.executor >= 0) who += " via " + robots[static_cast<std::size_t>(b.executor)].id;
    return {b.duration, b.earliest_start, who + "'s bid"};
  }

  /// Per node, the least duration and the earliest start that any usable bid
  /// or reserve on it or below it allows (+∞ / 0 where none).
  void open_bounds(std::vector<double>& least_duration, std::vector<double>& earliest) const {
    const std::size_t n = ix_.nodes.size();
    least_duration.assign(n, kInfinity);
    earliest.assign(n, kInfinity);
    for (auto v = ix_.preorder.rbegin(); v != ix_.preorder.rend(); ++v) {
      const auto u = static_cast<std::size_t>(*v);
      const IndexedNode& node = ix_.nodes[u];
      double d = kInfinity, t = kInfinity;
      for (const int b : node.bids) {
        const IndexedBid& bid = ix_.bids[static_cast<std::size_t>(b)];
        if (!bid.usable()) continue;
        d = std::min(d, bid.duration);
        t = std::min(t, bid.earliest_start);
      }
      if (node.reserve >= 0) {
        const Reserve& r = ix_.source->auction.reserves[static_cast<std::size_t>(node.reserve)];
        d = std::min(d, r.duration);
        t = std::min(t, r.earliest_start);
      }
      if (!node.children.empty()) {
        double below = node.kind == NodeKind::And ? 0.0 : kInfinity;
        for (const int c : node.children) {
          const double dc = least_duration[static_cast<std::size_t>(c)];
          below = node.kind == NodeKind::And ? std::max(below, dc) : std::min(below, dc);
          t = std::min(t, earliest[static_cast<std::size_t>(c)]);
        }
        d = std::min(d, below);
      }
      least_duration[u] = d;
      earliest[u] = t;
    }
  }

  void durations() {
    if (!open_.empty()) {
      std::vector<double> least_duration, earliest;
      open_bounds(least_duration, earliest);
      for (const int v : open_) {
        const double d = least_duration[static_cast<std::size_t>(v)];
        const double t = earliest[static_cast<std::size_t>(v)];
        Item item{fmt::format("{} (open) lasts at least {} and starts at or after {}", id(v), d, t), true, {}, {}};
        if (d > 0.0 && d < kInfinity) item.always.push_back(le(s(v), e(v), -d));
        if (t > 0.0 && t < kInfinity) item.always.push_back(le(origin(t), s(v), 0.0));
        items_.push_back(std::move(item));
      }
    }
    for (const ScheduledAward& a : awards_) {
      const Winner w = winner(a);
      items_.push_back({fmt::format("{} lasts {} ({})", id(a.node), w.duration, w.who), true,
                        {le(e(a.node), s(a.node), w.duration), le(s(a.node), e(a.node), -w.duration)}, {}});
      if (w.earliest_start > 0.0) {
        items_.push_back({fmt::format("{} cannot start before {} ({})", id(a.node), w.earliest_start, w.who), false,
                          {le(origin(w.earliest_start), s(a.node), 0.0)}, {}});
      }
    }
  }

  void windows() {
    for (const int v : ix_.preorder) {
      if (!on_or_above(v)) continue;
      const Window& w = ix_.source->tree.nodes[static_cast<std::size_t>(v)].window;
      if (w.release) {
        items_.push_back({fmt::format("{} starts at or after {} (its release)", id(v), *w.release), false,
                          {le(origin(*w.release), s(v), 0.0)}, {}});
      }
      if (w.deadline) {
        items_.push_back({fmt::format("{} ends by {} (its deadline)", id(v), *w.deadline), false,
                          {le(e(v), origin(*w.deadline), 0.0)}, {}});
      }
    }
  }

  void hull() {
    for (const int v : ix_.preorder) {
      if (above_[static_cast<std::size_t>(v)] == 0) continue;
      const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
      Item item{fmt::format("{} spans its children", id(v)), true, {}, {}};
      if (node.kind == NodeKind::Or) {
        const int c = chosen_[static_cast<std::size_t>(v)];
        item.always = {le(s(v), s(c), 0.0), le(s(c), s(v), 0.0), le(e(v), e(c), 0.0), le(e(c), e(v), 0.0)};
      } else {
        temporal::Disjunction first, last;
        for (const int c : node.children) {
          item.always.push_back(le(s(v), s(c), 0.0));
          item.always.push_back(le(e(c), e(v), 0.0));
          first.alternatives.push_back({le(s(c), s(v), 0.0)});
          last.alternatives.push_back({le(e(v), e(c), 0.0)});
        }
        if (node.children.size() == 1) {
          item.always.push_back(first.alternatives[0][0]);
          item.always.push_back(last.alternatives[0][0]);
        } else {
          item.disjunctions = {first, last};
        }
      }
      items_.push_back(std::move(item));
    }
  }

  void sibling_constraints() {
    for (const int v : ix_.preorder) {
      if (above_[static_cast<std::size_t>(v)] == 0 || ix_.nodes[static_cast<std::size_t>(v)].kind != NodeKind::And) continue;
      const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
      const TaskNode& tn = ix_.source->tree.nodes[static_cast<std::size_t>(v)];
      for (const IndexedConstraint& c : node.interval_constraints) {
        Item item{describe_relation(id(c.first), temporal::kIntervalInterval, c.relation, id(c.second)), false, {}, {}};
        item.disjunctions.push_back(relation_disjunction(temporal::kIntervalInterval, c.relation, s(c.first), e(c.first),
                                                         s(c.second), e(c.second)));
        items_.push_back(std::move(item));
      }
      for (const IndexedPointConstraint& c : node.point_constraints) {
        Term p;
        std::string point;
        if (c.milestone >= 0) {
          p = milestone_point_.at({v, c.milestone});
          point = tn.milestones[static_cast<std::size_t>(c.milestone)].id;
        } else {
          p = origin(c.time);
          point = fmt::format("time {}", c.time);
        }
        Item item{describe_relation(id(c.node), temporal::kIntervalPoint, c.relation, point), false, {}, {}};
        item.disjunctions.push_back(relation_disjunction(temporal::kIntervalPoint, c.relation, s(c.node), e(c.node), p, p));
        items_.push_back(std::move(item));
      }
      for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
        const Term p = milestone_point_.at({v, static_cast<int>(m)});
        items_.push_back({fmt::format("milestone {} lies within {}", tn.milestones[m].id, tn.id), tn.milestones[m].at.has_value() ? false : true,
                          {le(s(v), p, 0.0), le(p, e(v), 0.0)}, {}});
      }
    }
  }

  static temporal::Disjunction relation_disjunction(temporal::SortPair pair, Relation rel, Term x0, Term x1, Term y0, Term y1) {
    temporal::Disjunction d;
    const EndpointOrders& eo = orders_for(pair);
    for (int b = 0; b < temporal::basic_count(pair); ++b) {
      if (!rel.has(b)) continue;
      const auto& o = eo.orders[static_cast<std::size_t>(b)];
      Conjunction conj;
      order(conj, x0, y0, o[0]);
      order(conj, x0, y1, o[1]);
      order(conj, x1, y0, o[2]);
      order(conj, x1, y1, o[3]);
      d.alternatives.push_back(std::move(conj));
    }
    return d;
  }

  void reserves() {
    std::vector<int> kept;
    for (const ScheduledAward& a : awards_) {
      if (a.bid < 0) kept.push_back(a.node);
    }
    for (std::size_t i = 0; i < kept.size(); ++i) {
      for (std::size_t j = i + 1; j < kept.size(); ++j) {
        const int a = kept[i], b = kept[j];
        const double ab = reserve_travel(ix_, a, b), ba = reserve_travel(ix_, b, a);
        Item item{fmt::format("the auctioneer does {} and {} one after the other (travel {:.6g})", id(a), id(b), ab), false, {}, {}};
        item.disjunctions.push_back({{{le(e(a), s(b), -ab)}, {le(e(b), s(a), -ba)}}});
        items_.push_back(std::move(item));
      }
    }
  }

  const IndexedInstance& ix_;
  const std::vector<ScheduledAward>& awards_;
  const std::vector<int> open_;
  std::vector<int> awarded_, above_, chosen_, start_, end_;
  std::map<std::pair<int, int>, Term> milestone_point_;
  std::vector<FreeMilestone> free_milestones_;
  std::vector<Item> items_;
  int nodes_ = 1;
};

}  // namespace

double reserve_travel(const IndexedInstance& ix, int leaf_a, int leaf_b) {
  const Robot& auctioneer = ix.source->robots[static_cast<std::size_t>(ix.auctioneer)];
  const auto& nodes = ix.source->tree.nodes;
  return distance(nodes[static_cast<std::size_t>(leaf_a)].location, nodes[static_cast<std::size_t>(leaf_b)].location) /
         auctioneer.speed;
}

ScheduleResult schedule_awards(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards,
                               const ScheduleOptions& options) {
  ScheduleResult result;
  Compiler compiler(ix, awards);
  if (std::string bad = compiler.build(); !bad.empty()) {
    result.status = ScheduleResult::Status::InvalidCut;
    result.explanation = std::move(bad);
    return result;
  }
  std::vector<char> keep(compiler.items().size(), 1);
  const temporal::DtpResult solved = temporal::solve_dtp(compiler.dtp(keep), options.dtp);
  result.stats = solved.stats;
  if (solved.status == temporal::SolveStatus::Consistent) {
    result.status = ScheduleResult::Status::Consistent;
    result.gap = solved.gap;
    for (const ScheduledAward& a : awards) result.starts.push_back(solved.times[static_cast<std::size_t>(compiler.start_point(a.node))]);
    for (const auto& m : compiler.free_milestones()) {
      const auto& ms = ix.source->tree.nodes[static_cast<std::size_t>(m.node)].milestones;
      result.milestones[ms[static_cast<std::size_t>(m.index)].id] = solved.times[static_cast<std::size_t>(m.point)];
    }
    return result;
  }
  if (solved.status == temporal::SolveStatus::Unknown) {
    result.explanation = "the schedule search reached its node limit or deadline";
    return result;
  }
  result.status = ScheduleResult::Status::Inconsistent;
  if (!options.explain) {
    result.explanation = "no schedule meets every constraint";
    return result;
  }
  // Deletion: drop each constraint group in turn while the rest stays
  // infeasible. A group whose drop is undecided (a limit) stays; at the
  // deadline the rest stay: the kept groups cannot all hold either way.
  const auto& items = compiler.items();
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].fixed) continue;
    if (options.dtp.deadline.passed()) {
      result.core_minimal = false;
      break;
    }
    keep[k] = 0;
    const temporal::SolveStatus dropped = temporal::solve_dtp(compiler.dtp(keep), options.dtp).status;
    if (dropped != temporal::SolveStatus::Inconsistent) keep[k] = 1;
    if (dropped == temporal::SolveStatus::Unknown) result.core_minimal = false;
  }
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!items[k].fixed && keep[k] != 0) result.core.push_back(items[k].label);
  }
  std::vector<std::string> parts = result.core;
  // The structure the core leans on: durations of the nodes it names.
  std::string text;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (k > 0) text += k + 1 == parts.size() ? " and " : ", ";
    text += parts[k];
  }
  result.explanation = parts.empty() ? "the durations and the hull alone cannot be met"
                                     : text + (parts.size() == 1 ? " cannot hold" : " cannot all hold") +
                                           " with the winners' durations";
  if (!result.core_minimal) {
    result.explanation += " (the explanation was not completed within the limit: these may be more than needed)";
  }
  return result;
}

PartialScheduleResult check_partial_schedule(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards,
                                             const std::vector<int>& open, const ScheduleOptions& options) {
  PartialScheduleResult result;
  Compiler compiler(ix, awards, open);
  if (std::string bad = compiler.build(); !bad.empty()) {
    result.status = PartialScheduleResult::Status::InvalidCut;
    result.explanation = std::move(bad);
    return result;
  }
  const std::vector<char> keep(compiler.items().size(), 1);
  const temporal::DtpResult solved = temporal::solve_dtp(compiler.dtp(keep), options.dtp);
  result.stats = solved.stats;
  switch (solved.status) {
    case temporal::SolveStatus::Consistent: result.status = PartialScheduleResult::Status::Possible; break;
    case temporal::SolveStatus::Inconsistent: result.status = PartialScheduleResult::Status::Impossible; break;
    case temporal::SolveStatus::Unknown: result.status = PartialScheduleResult::Status::Unknown; break;
  }
  return result;
}

Allocation make_allocation(const IndexedInstance& ix, const std::vector<ScheduledAward>& awards,
                           const ScheduleResult& schedule, const std::string& method) {
  Allocation out;
  out.method = method;
  double total = 0.0;
  for (std::size_t k = 0; k < awards.size(); ++k) {
    const ScheduledAward& a = awards[k];
    Award award;
    award.node = ix.source->tree.nodes[static_cast<std::size_t>(a.node)].id;
    double cost = 0.0;
    if (a.bid < 0) {
      award.winner = WinnerKind::Reserve;
      cost = ix.source->auction.reserves[static_cast<std::size_t>(ix.nodes[static_cast<std::size_t>(a.node)].reserve)].cost;
    } else {
      const IndexedBid& b = ix.bids[static_cast<std::size_t>(a.bid)];
      award.robot = ix.source->robots[static_cast<std::size_t>(b.robot)].id;
      award.winner = WinnerKind::Direct;
      if (b.executor >= 0) {
        award.winner = WinnerKind::Indirect;
        award.executor = ix.source->robots[static_cast<std::size_t>(b.executor)].id;
      }
      cost = b.cost;
    }
    award.cost = cost;
    total += cost;
    award.start = k < schedule.starts.size() ? schedule.starts[k] : 0.0;
    out.awards.push_back(std::move(award));
  }
  out.milestones = schedule.milestones;
  out.total_cost = total;
  return out;
}

}  // namespace coba::model
