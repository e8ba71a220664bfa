#include "coba/verify/check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "coba/io/number.hpp"
#include "coba/model/indexed.hpp"
#include "coba/temporal/relation.hpp"
#include "coba/verify/relations.hpp"

namespace coba::verify {
namespace {

using model::IndexedInstance;
using model::NodeKind;
using model::WinnerKind;
using temporal::kIntervalInterval;
using temporal::kIntervalPoint;
using temporal::Relation;

std::size_t at(int index) { return static_cast<std::size_t>(index); }

struct Span {
  double start = 0.0;
  double end = 0.0;
};

/// An award resolved against the instance. Invariants: node, robot, executor
/// are indices or -1 (unknown or not applicable); winner_known ⇔ the winning
/// bid or reserve exists, and then cost, duration and earliest_start are its
/// numbers; span set ⇔ winner_known (which requires a finite start).
struct Resolved {
  int node = -1;
  int robot = -1;
  int executor = -1;
  bool well_formed = false;  ///< winner fields match the kind, start finite
  bool winner_known = false;
  double cost = 0.0;
  double duration = 0.0;
  double earliest_start = 0.0;
  std::optional<Span> span;
};

/// Where a node stands relative to the cut.
enum class Place {
  Outside,  ///< below an awarded node, or not in the solution tree
  Cut,      ///< awarded, every ancestor above the cut
  Above,    ///< not awarded, every ancestor above the cut
};

/// Numbers in messages: the shortest form that tells apart values farther apart than the default tolerance.
std::string num(double x) { return io::human_number(x); }
std::string span_text(const Span& s) { return fmt::format("[{}, {}]", num(s.start), num(s.end)); }

std::string braces(Relation rel, temporal::SortPair pair) { return "{" + temporal::relation_names(rel, pair) + "}"; }

std::string join(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += separator;
    out += item;
  }
  return out;
}

class Checker {
 public:
  Checker(const model::Instance& instance, const model::Allocation& allocation, const CheckOptions& options)
      : in_(instance), alloc_(allocation), ix_(model::index_instance(instance)), eps_(options.epsilon) {
    report_.epsilon = eps_;
  }

  Report run() {
    resolve_awards();
    check_duplicates();
    place_nodes();
    compute_spans();
    record_intervals();
    check_awards();
    check_robot_use();
    check_windows();
    check_allen();
    check_milestones_and_points();
    check_reserve_sequence();
    check_total_cost();
    return std::move(report_);
  }

 private:
  const model::Instance& in_;
  const model::Allocation& alloc_;
  const IndexedInstance ix_;
  const double eps_;
  Report report_;
  std::vector<Resolved> resolved_;           // per award
  std::vector<std::vector<int>> awards_on_;  // per node: award indices, in order
  std::vector<Place> place_;                 // per node
  std::vector<int> chosen_;                  // per OR node above the cut: its chosen child, or -1
  std::vector<std::optional<Span>> span_;    // per node on or above the cut
  std::vector<bool> partial_;                // per node above the cut

  const model::TaskNode& node(int v) const { return in_.tree.nodes[at(v)]; }
  const std::string& node_id(int v) const { return node(v).id; }
  const std::string& robot_id(int r) const { return in_.robots[at(r)].id; }
  const std::string& auctioneer_id() const { return robot_id(ix_.auctioneer); }

  /// Records a violation; the caller sets its `awards`.
  Violation& add(std::string_view rule, std::vector<std::string> nodes, std::vector<std::string> robots,
                 std::string message, std::string hint, std::vector<double> points = {}) {
    report_.violations.push_back({std::string(rule),
                                  std::move(nodes),
                                  std::move(robots),
                                  {},
                                  std::move(points),
                                  std::move(message),
                                  std::move(hint)});
    return report_.violations.back();
  }

  /// The first award on each listed node that has one: the award giving an
  /// awarded node its interval.
  std::vector<int> first_awards(const std::vector<int>& nodes) const {
    std::vector<int> out;
    for (const int v : nodes) {
      if (!awards_on_[at(v)].empty()) out.push_back(awards_on_[at(v)].front());
    }
    return out;
  }

  /// The robots an award involves: winner (and executor), or the auctioneer.
  std::vector<std::string> robots_of(const model::Award& a) const {
    switch (a.winner) {
      case WinnerKind::Direct: return {a.robot};
      case WinnerKind::Indirect: return {a.robot, a.executor};
      case WinnerKind::Reserve: return {auctioneer_id()};
    }
    return {};
  }

  /// "A" / "C (r2 for r7)" / "B (reserve)": how messages name an award.
  std::string award_text(int k) const {
    const model::Award& a = alloc_.awards[at(k)];
    switch (a.winner) {
      case WinnerKind::Direct: return fmt::format("{} (won by {})", a.node, a.robot);
      case WinnerKind::Indirect: return fmt::format("{} (won by {} for {})", a.node, a.robot, a.executor);
      case WinnerKind::Reserve: return fmt::format("{} (reserve)", a.node);
    }
    return a.node;
  }

  /// The robots of the award giving node v its interval (none for a node above the cut).
  std::vector<std::string> robots_on(int v) const {
    if (!awarded(v)) return {};
    return robots_of(alloc_.awards[at(awards_on_[at(v)].front())]);
  }

  /// The instance's reserve on node v, or -1. Unlike the index's (which drops a
  /// reserve the auctioneer's type cannot do, as clearing must), it is every
  /// reserve listed: awarding one on a leaf of the wrong type is `wrong-type`.
  [[nodiscard]] int reserve_on(int v) const {
    for (std::size_t k = 0; k < in_.auction.reserves.size(); ++k) {
      if (in_.auction.reserves[k].node == node_id(v)) return static_cast<int>(k);
    }
    return -1;
  }

  std::string bids_on_text(int v) const {
    std::vector<std::string> offers;
    for (const int b : ix_.nodes[at(v)].bids) {
      const model::IndexedBid& bid = ix_.bids[at(b)];
      offers.push_back(bid.executor < 0
                           ? fmt::format("{} (direct)", robot_id(bid.robot))
                           : fmt::format("{} for {} (indirect)", robot_id(bid.robot), robot_id(bid.executor)));
    }
    if (reserve_on(v) >= 0) offers.emplace_back("the auctioneer's reserve");
    if (offers.empty()) return fmt::format("{} has no bid and no reserve", node_id(v));
    return fmt::format("the offers on {}: {}", node_id(v), join(offers));
  }

  // --- awards -------------------------------------------------------------

  void resolve_awards() {
    resolved_.resize(alloc_.awards.size());
    awards_on_.assign(in_.tree.nodes.size(), {});
    for (std::size_t k = 0; k < alloc_.awards.size(); ++k) {
      const model::Award& a = alloc_.awards[k];
      Resolved& r = resolved_[k];
      if (const auto it = ix_.ids.node.find(a.node); it != ix_.ids.node.end()) {
        r.node = it->second;
        awards_on_[at(r.node)].push_back(static_cast<int>(k));
      } else {
        add(rule::kUnknownNode, {a.node}, robots_of(a),
            fmt::format("award #{} names node \"{}\", which the instance does not have", k, a.node),
            "award nodes of the instance's tree")
            .awards = {static_cast<int>(k)};
      }
      r.well_formed = check_award_shape(static_cast<int>(k));
      if (!r.well_formed) continue;
      r.robot = lookup_robot(a.robot, static_cast<int>(k), "winner");
      r.executor = lookup_robot(a.executor, static_cast<int>(k), "executor");
      if (r.node < 0) continue;
      if (a.winner != WinnerKind::Reserve && (r.robot < 0 || (a.winner == WinnerKind::Indirect && r.executor < 0)))
        continue;
      find_winner(static_cast<int>(k));
    }
  }

  bool check_award_shape(int k) {
    const model::Award& a = alloc_.awards[at(k)];
    std::string problem;
    switch (a.winner) {
      case WinnerKind::Direct:
        if (a.robot.empty())
          problem = "a direct award names no robot";
        else if (!a.executor.empty())
          problem = fmt::format("a direct award names an executor (\"{}\")", a.executor);
        break;
      case WinnerKind::Indirect:
        if (a.robot.empty() || a.executor.empty())
          problem = "an indirect award needs both the relay robot and its executor";
        break;
      case WinnerKind::Reserve:
        if (!a.robot.empty() || !a.executor.empty()) problem = "a reserve award names no robot or executor";
        break;
    }
    if (problem.empty() && !std::isfinite(a.start)) problem = fmt::format("its start {} is not finite", num(a.start));
    if (problem.empty()) return true;
    add(rule::kMalformedAward, {a.node}, {}, fmt::format("award #{} on {}: {}", k, a.node, problem),
        "a winner is a robot (direct), a robot and its executor (indirect) or the reserve, with a finite start")
        .awards = {k};
    return false;
  }

  int lookup_robot(const std::string& id, int k, std::string_view role) {
    if (id.empty()) return -1;
    if (const auto it = ix_.ids.robot.find(id); it != ix_.ids.robot.end()) return it->second;
    const model::Award& a = alloc_.awards[at(k)];
    add(rule::kUnknownRobot, {a.node}, {id},
        fmt::format("award #{} on {} names {} \"{}\", which the instance does not have", k, a.node, role, id),
        "name robots of the instance")
        .awards = {k};
    return -1;
  }

  void find_winner(int k) {
    const model::Award& a = alloc_.awards[at(k)];
    Resolved& r = resolved_[at(k)];
    const model::IndexedNode& n = ix_.nodes[at(r.node)];
    if (a.winner == WinnerKind::Reserve) {
      if (const int reserve = reserve_on(r.node); reserve >= 0) {
        const model::Reserve& res = in_.auction.reserves[at(reserve)];
        r.winner_known = true;
        r.cost = res.cost;
        r.duration = res.duration;
        r.earliest_start = res.earliest_start;
      } else {
        add(rule::kNoSuchBid, {a.node}, {auctioneer_id()}, fmt::format("the auctioneer has no reserve for {}", a.node),
            bids_on_text(r.node))
            .awards = {k};
      }
    } else {
      const int wanted_executor = a.winner == WinnerKind::Indirect ? r.executor : -1;
      for (const int b : n.bids) {
        const model::IndexedBid& bid = ix_.bids[at(b)];
        if (bid.robot != r.robot || bid.executor != wanted_executor) continue;
        r.winner_known = true;
        r.cost = bid.cost;
        r.duration = bid.duration;
        r.earliest_start = bid.earliest_start;
      }
      if (!r.winner_known) {
        const std::string what =
            a.winner == WinnerKind::Direct
                ? fmt::format("{} has no direct bid on {}", a.robot, a.node)
                : fmt::format("{} has no indirect bid on {} for executor {}", a.robot, a.node, a.executor);
        std::string hint = bids_on_text(r.node);
        if (r.robot == ix_.auctioneer)
          hint = "the auctioneer does not bid: award its own work with \"reserve\": true; " + hint;
        add(rule::kNoSuchBid, {a.node}, robots_of(a), what, hint).awards = {k};
      }
    }
    if (r.winner_known) r.span = Span{a.start, a.start + r.duration};
  }

  void check_duplicates() {
    for (std::size_t v = 0; v < awards_on_.size(); ++v) {
      const std::vector<int>& ks = awards_on_[v];
      if (ks.size() < 2) continue;
      std::vector<std::string> names, robots;
      for (const int k : ks) {
        names.push_back(award_text(k));
        for (std::string& r : robots_of(alloc_.awards[at(k)])) robots.push_back(std::move(r));
      }
      add(rule::kDuplicateAward, {in_.tree.nodes[v].id}, robots,
          fmt::format("{} has {} awards: {}", in_.tree.nodes[v].id, ks.size(), join(names)),
          "award each node at most once; the first award is the one checked further")
          .awards = ks;
    }
  }

  // --- the cut ------------------------------------------------------------

  bool awarded(int v) const { return !awards_on_[at(v)].empty(); }

  void place_nodes() {
    const std::size_t n = in_.tree.nodes.size();
    // covered[v]: some award in v's subtree (bottom-up over the pre-order).
    std::vector<bool> covered(n, false);
    for (auto it = ix_.preorder.rbegin(); it != ix_.preorder.rend(); ++it) {
      bool c = awarded(*it);
      for (const int child : ix_.nodes[at(*it)].children) c = c || covered[at(child)];
      covered[at(*it)] = c;
    }
    // Two awards on one path: each award reports its nearest awarded ancestor.
    for (const int v : ix_.preorder) {
      if (!awarded(v)) continue;
      for (int u = ix_.nodes[at(v)].parent; u >= 0; u = ix_.nodes[at(u)].parent) {
        if (!awarded(u)) continue;
        std::vector<std::string> robots = robots_on(u);
        for (std::string& r : robots_on(v)) robots.push_back(std::move(r));
        add(rule::kCutTwoAwardsOnPath, {node_id(u), node_id(v)}, robots,
            fmt::format("{} is awarded and so is {} below it", node_id(u), node_id(v)),
            fmt::format("an award on {} covers its whole subtree: award {} or nodes below it, not both", node_id(u),
                        node_id(u)))
            .awards = first_awards({u, v});
        break;
      }
    }
    // Walk down from the root through the nodes above the cut.
    place_.assign(n, Place::Outside);
    chosen_.assign(n, -1);
    std::vector<int> stack{ix_.root};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (awarded(v)) {
        place_[at(v)] = Place::Cut;
        continue;
      }
      place_[at(v)] = Place::Above;
      const model::IndexedNode& nd = ix_.nodes[at(v)];
      if (nd.kind == NodeKind::Leaf) {
        add(rule::kCutUncovered, {node_id(v)}, {},
            fmt::format("leaf {} is not awarded, and no ancestor of it is", node_id(v)),
            fmt::format("award {} or one of its ancestors", node_id(v)));
        continue;
      }
      std::vector<int> next;
      if (nd.kind == NodeKind::And) {
        next = nd.children;
      } else {
        for (const int c : nd.children) {
          if (covered[at(c)]) next.push_back(c);
        }
        if (next.empty()) {
          std::vector<std::string> children;
          for (const int c : nd.children) children.push_back(node_id(c));
          add(rule::kCutUncovered, {node_id(v)}, {},
              fmt::format("OR node {} has no award under any of its children ({})", node_id(v), join(children)),
              fmt::format("award one child of {} or nodes under one child", node_id(v)));
        } else {
          chosen_[at(v)] = next.front();
        }
        if (next.size() >= 2) {
          std::vector<std::string> nodes{node_id(v)};
          for (const int c : next) nodes.push_back(node_id(c));
          add(rule::kCutOrTwoBranches, nodes, {},
              fmt::format("OR node {} has awards under {} of its children: {}", node_id(v), next.size(),
                          join({nodes.begin() + 1, nodes.end()})),
              fmt::format("an OR node takes one branch: keep the awards under one child of {} (its interval is taken "
                          "from the first, {})",
                          node_id(v), node_id(next.front())))
              .awards = first_awards(next);
        }
      }
      for (auto it = next.rbegin(); it != next.rend(); ++it) stack.push_back(*it);
    }
  }

  // --- intervals ----------------------------------------------------------

  void compute_spans() {
    const std::size_t n = in_.tree.nodes.size();
    span_.assign(n, std::nullopt);
    partial_.assign(n, false);
    for (auto it = ix_.preorder.rbegin(); it != ix_.preorder.rend(); ++it) {
      const int v = *it;
      if (place_[at(v)] == Place::Cut) {
        span_[at(v)] = resolved_[at(awards_on_[at(v)].front())].span;
        continue;
      }
      if (place_[at(v)] != Place::Above) continue;
      const model::IndexedNode& nd = ix_.nodes[at(v)];
      if (nd.kind == NodeKind::Or) {
        if (chosen_[at(v)] < 0) continue;
        span_[at(v)] = span_[at(chosen_[at(v)])];
        partial_[at(v)] = partial_[at(chosen_[at(v)])];
      } else if (nd.kind == NodeKind::And) {
        std::optional<Span> hull;
        bool partial = false;
        for (const int c : nd.children) {
          const std::optional<Span>& s = span_[at(c)];
          if (!s) {
            partial = true;
            continue;
          }
          partial = partial || partial_[at(c)];
          hull = hull ? Span{std::min(hull->start, s->start), std::max(hull->end, s->end)} : *s;
        }
        span_[at(v)] = hull;
        partial_[at(v)] = partial;
      }
    }
  }

  /// The span of v when it is completely known (for relations and milestones).
  const Span* complete_span(int v) const {
    if (!span_[at(v)] || partial_[at(v)]) return nullptr;
    return &*span_[at(v)];
  }

  void record_intervals() {
    for (const int v : ix_.preorder) {
      if (place_[at(v)] == Place::Above && span_[at(v)]) {
        report_.intervals.push_back(
            {node_id(v), span_[at(v)]->start, span_[at(v)]->end, false, -1, true, partial_[at(v)]});
      }
      for (const int k : awards_on_[at(v)]) {
        const Resolved& r = resolved_[at(k)];
        if (!r.span) continue;
        const bool checked = place_[at(v)] == Place::Cut && k == awards_on_[at(v)].front();
        report_.intervals.push_back({node_id(v), r.span->start, r.span->end, true, k, checked, false});
      }
    }
  }

  // --- per award ----------------------------------------------------------

  void check_awards() {
    for (std::size_t k = 0; k < alloc_.awards.size(); ++k) {
      const model::Award& a = alloc_.awards[k];
      const Resolved& r = resolved_[k];
      if (!r.winner_known) continue;
      const std::string what = a.winner == WinnerKind::Reserve ? "reserve" : "bid";
      if (a.winner == WinnerKind::Indirect) check_indirect(static_cast<int>(k));
      check_type(static_cast<int>(k));
      if (compare(a.start, r.earliest_start, eps_) < 0) {
        add(rule::kEarlyStart, {a.node}, robots_of(a),
            fmt::format("{} starts at {}, before its {}'s earliest start {}", award_text(static_cast<int>(k)),
                        num(a.start), what, num(r.earliest_start)),
            fmt::format("start {} at {} or later", a.node, num(r.earliest_start)), {r.earliest_start})
            .awards = {static_cast<int>(k)};
      }
      if (a.cost && compare(*a.cost, r.cost, eps_) != 0) {
        add(rule::kCost, {a.node}, robots_of(a),
            fmt::format("{} reports cost {}, its winning {} costs {}", award_text(static_cast<int>(k)), num(*a.cost),
                        what, num(r.cost)),
            fmt::format("report the winning {}'s cost {}", what, num(r.cost)))
            .awards = {static_cast<int>(k)};
      }
      if (a.end && compare(*a.end, r.span->end, eps_) != 0) {
        add(rule::kEnd, {a.node}, robots_of(a),
            fmt::format("{} reports end {}, but start {} + duration {} = {}", award_text(static_cast<int>(k)),
                        num(*a.end), num(a.start), num(r.duration), num(r.span->end)),
            fmt::format("the winning {} fixes the duration {}: report end {}", what, num(r.duration), num(r.span->end)))
            .awards = {static_cast<int>(k)};
      }
    }
  }

  void check_indirect(int k) {
    const model::Award& a = alloc_.awards[at(k)];
    const Resolved& r = resolved_[at(k)];
    // SPEC §3, recomputed here rather than trusted from the index: the bid is
    // dropped when its executor is in the auction's sub-network and bid directly.
    if (ix_.robot_subnetwork[at(r.executor)] == ix_.auction_subnetwork) {
      for (const int b : ix_.nodes[at(r.node)].bids) {
        const model::IndexedBid& bid = ix_.bids[at(b)];
        if (bid.robot != r.executor || bid.executor >= 0) continue;
        add(rule::kInvalidIndirectBid, {a.node}, {a.robot, a.executor},
            fmt::format("{}'s indirect bid on {} for {} is invalid: {} is in the auction's sub-network {} and bid "
                        "directly on {} (cost {})",
                        a.robot, a.node, a.executor, a.executor, in_.subnetworks[at(ix_.auction_subnetwork)], a.node,
                        num(bid.cost)),
            fmt::format("award {} to {}'s direct bid instead", a.node, a.executor))
            .awards = {k};
        break;
      }
    }
    const double degree = in_.acquaintance(r.robot, r.executor);
    if (compare(degree, 0.0, eps_) <= 0) {
      add(rule::kAcquaintanceZero, {a.node}, {a.robot, a.executor},
          fmt::format("relay {} has acquaintance degree {} for executor {} (award on {})", a.robot, num(degree),
                      a.executor, a.node),
          fmt::format("{} cannot relay to {} (eq. 2 divides by the degree squared): choose another bid", a.robot,
                      a.executor))
          .awards = {k};
    }
  }

  void check_type(int k) {
    const model::Award& a = alloc_.awards[at(k)];
    const Resolved& r = resolved_[at(k)];
    if (ix_.nodes[at(r.node)].kind != NodeKind::Leaf) return;  // an inner node: the winner's own decomposition
    const int executing = a.winner == WinnerKind::Direct     ? r.robot
                          : a.winner == WinnerKind::Indirect ? r.executor
                                                             : ix_.auctioneer;
    if (model::capable(ix_, executing, r.node)) return;
    const model::Robot& robot = in_.robots[at(executing)];
    add(rule::kWrongType, {a.node}, {robot.id},
        fmt::format("leaf {} is executed by {} of type {}, which {} does not list (capable: {})", a.node, robot.id,
                    robot.type, a.node, join(node(r.node).capable_types)),
        fmt::format("award {} to a robot of type {}", a.node, join(node(r.node).capable_types, " or ")))
        .awards = {k};
  }

  void check_robot_use() {
    // robot index -> the roles it plays, one entry per award.
    std::map<int, std::vector<std::pair<int, std::string>>> uses;
    for (std::size_t k = 0; k < alloc_.awards.size(); ++k) {
      const model::Award& a = alloc_.awards[k];
      const Resolved& r = resolved_[k];
      if (!r.well_formed) continue;
      const int award = static_cast<int>(k);
      if (a.winner == WinnerKind::Direct && r.robot >= 0) {
        uses[r.robot].emplace_back(award, fmt::format("direct winner of {}", a.node));
      } else if (a.winner == WinnerKind::Indirect) {
        if (r.robot >= 0)
          uses[r.robot].emplace_back(award, fmt::format("relay of {} (executor {})", a.node, a.executor));
        if (r.executor >= 0 && r.executor != r.robot) {
          uses[r.executor].emplace_back(award, fmt::format("executor of {} (relay {})", a.node, a.robot));
        }
      }
    }
    for (const auto& [robot, roles] : uses) {
      if (roles.size() < 2) continue;
      std::vector<std::string> nodes, texts;
      std::vector<int> awards;
      for (const auto& [k, text] : roles) {
        nodes.push_back(alloc_.awards[at(k)].node);
        texts.push_back(text);
        awards.push_back(k);
      }
      add(rule::kRobotUsedTwice, nodes, {robot_id(robot)},
          fmt::format("{} is used by {} awards: {}", robot_id(robot), roles.size(), join(texts)),
          "a robot is the winner, relay or executor of at most one award per round: give all but one of these to "
          "other bidders")
          .awards = awards;
    }
  }

  // --- time ---------------------------------------------------------------

  void check_windows() {
    for (const int v : ix_.preorder) {
      if (place_[at(v)] == Place::Outside || !span_[at(v)]) continue;
      const model::Window& w = node(v).window;
      const Span& s = *span_[at(v)];
      const bool partial = partial_[at(v)];
      const std::string name =
          fmt::format("{} {}{}", node_id(v), span_text(s), partial ? " (at least: a child's interval is unknown)" : "");
      const bool is_award = place_[at(v)] == Place::Cut;
      if (w.release && compare(s.start, *w.release, eps_) < 0) {
        add(rule::kWindow, {node_id(v)}, robots_on(v),
            fmt::format("{} starts before its release {}", name, num(*w.release)),
            is_award ? fmt::format("start {} at {} or later", node_id(v), num(*w.release))
                     : fmt::format("start every child of {} at {} or later", node_id(v), num(*w.release)),
            {*w.release})
            .awards = first_awards({v});
      }
      if (w.deadline && compare(s.end, *w.deadline, eps_) > 0) {
        add(rule::kWindow, {node_id(v)}, robots_on(v),
            fmt::format("{} ends after its deadline {}", name, num(*w.deadline)),
            is_award ? fmt::format("start {} by {} to end by {}", node_id(v), num(*w.deadline - (s.end - s.start)),
                                   num(*w.deadline))
                     : fmt::format("end every child of {} by {}", node_id(v), num(*w.deadline)),
            {*w.deadline})
            .awards = first_awards({v});
      }
    }
  }

  /// A hint for an Allen violation: the usual sequencing cases get numbers.
  std::string allen_hint(const std::string& x, const Span& xs, const std::string& y, const Span& ys,
                         Relation required) const {
    namespace allen = temporal::allen;
    const Relation before = Relation::basic(allen::kBefore) | Relation::basic(allen::kMeets);
    const Relation after = Relation::basic(allen::kAfter) | Relation::basic(allen::kMetBy);
    // "later" first starts `later` when `earlier` has ended.
    auto sequence = [&](const std::string& earlier, double end, const std::string& later, bool strictly, bool exactly) {
      if (strictly && exactly) return fmt::format("start {} at or after {}'s end {}", later, earlier, num(end));
      if (strictly) return fmt::format("start {} after {}'s end {}", later, earlier, num(end));
      return fmt::format("start {} exactly at {}'s end {}", later, earlier, num(end));
    };
    if (before.contains(required)) {
      return sequence(x, xs.end, y, required.has(allen::kBefore), required.has(allen::kMeets));
    }
    if (after.contains(required)) {
      return sequence(y, ys.end, x, required.has(allen::kAfter), required.has(allen::kMetBy));
    }
    return fmt::format("move {} or {} so that {} relates to {} by one of {}", x, y, x, y,
                       braces(required, kIntervalInterval));
  }

  void check_allen() {
    for (const int v : ix_.preorder) {
      if (place_[at(v)] != Place::Above || ix_.nodes[at(v)].kind != NodeKind::And) continue;
      for (const model::IndexedConstraint& c : ix_.nodes[at(v)].interval_constraints) {
        const Span* x = complete_span(c.first);
        const Span* y = complete_span(c.second);
        if (x == nullptr || y == nullptr) continue;
        const int actual = allen_relation(x->start, x->end, y->start, y->end, eps_);
        if (c.relation.has(actual)) continue;
        const std::string& xn = node_id(c.first);
        const std::string& yn = node_id(c.second);
        std::vector<std::string> robots = robots_on(c.first);
        for (std::string& r : robots_on(c.second)) robots.push_back(std::move(r));
        add(rule::kAllen, {xn, yn}, robots,
            fmt::format("{} {} and {} {}: required {}, actual {}", xn, span_text(*x), yn, span_text(*y),
                        braces(c.relation, kIntervalInterval), temporal::basic_name(kIntervalInterval, actual)),
            allen_hint(xn, *x, yn, *y, c.relation))
            .awards = first_awards({c.first, c.second});
      }
    }
  }

  bool point_holds(const Span& s, double p, Relation required) const {
    return required.has(interval_point_relation(s.start, s.end, p, eps_));
  }

  bool within(const Span& s, double p) const { return compare(p, s.start, eps_) >= 0 && compare(p, s.end, eps_) <= 0; }

  /// Some time satisfying every (span, relation) and, when `bound` is set,
  /// lying within it. Each condition compares p with an endpoint e, and its
  /// truth changes only at e - eps or e + eps; between consecutive such
  /// breakpoints (and beyond the extremes) it is constant. So testing every
  /// breakpoint, every midpoint between consecutive ones and one point past
  /// each end decides the question exactly.
  std::optional<double> find_point(const std::vector<std::pair<Span, Relation>>& conditions, const Span* bound) const {
    std::vector<double> endpoints;
    for (const auto& [s, rel] : conditions) {
      endpoints.push_back(s.start);
      endpoints.push_back(s.end);
    }
    if (bound != nullptr) {
      endpoints.push_back(bound->start);
      endpoints.push_back(bound->end);
    }
    std::vector<double> breaks;
    for (const double e : endpoints) {
      breaks.push_back(e - eps_);
      breaks.push_back(e + eps_);
    }
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    // The endpoints themselves first: they make the most readable witnesses.
    std::vector<double> candidates = endpoints;
    candidates.insert(candidates.end(), breaks.begin(), breaks.end());
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) candidates.push_back((breaks[i] + breaks[i + 1]) / 2);
    if (breaks.empty()) {
      candidates.push_back(0.0);
    } else {
      candidates.push_back(breaks.front() - 1.0 - std::abs(breaks.front()));
      candidates.push_back(breaks.back() + 1.0 + std::abs(breaks.back()));
    }
    for (const double p : candidates) {
      if (bound != nullptr && !within(*bound, p)) continue;
      const bool ok = std::all_of(conditions.begin(), conditions.end(), [&](const std::pair<Span, Relation>& c) {
        return point_holds(c.first, p, c.second);
      });
      if (ok) return p;
    }
    return std::nullopt;
  }

  /// "start at or contain": what an interval-point relation set asks of the interval.
  static std::string point_phrases(Relation required) {
    constexpr std::array<std::string_view, 5> phrases{"start after", "start at", "contain", "end at", "end before"};
    std::vector<std::string> parts;
    for (int b = 0; b < 5; ++b) {
      if (required.has(b)) parts.emplace_back(phrases[at(b)]);
    }
    return join(parts, " or ");
  }

  void add_point_violation(const model::IndexedPointConstraint& c, const Span& s, double p,
                           const std::string& point_name) {
    const int actual = interval_point_relation(s.start, s.end, p, eps_);
    const std::string& n = node_id(c.node);
    add(rule::kIntervalPoint, {n}, robots_on(c.node),
        fmt::format("{} {} and {}: required {}, actual {}", n, span_text(s), point_name,
                    braces(c.relation, kIntervalPoint), temporal::basic_name(kIntervalPoint, actual)),
        fmt::format("{} must {} {}", n, point_phrases(c.relation), point_name), {p})
        .awards = first_awards({c.node});
  }

  void check_milestones_and_points() {
    for (const auto& [id, t] : alloc_.milestones) {
      if (ix_.ids.milestone_owner.count(id) == 0) {
        add(rule::kUnknownMilestone, {}, {},
            fmt::format("the allocation gives a time ({}) for \"{}\", which is no milestone of the instance", num(t),
                        id),
            "give times only for milestones of AND nodes");
      } else if (!std::isfinite(t)) {
        add(rule::kMilestone, {node_id(ix_.ids.milestone_owner.at(id))}, {},
            fmt::format("the allocation gives milestone {} the time {}, which is not finite", id, num(t)),
            "give a finite time or none");
      }
    }
    for (const int v : ix_.preorder) {
      if (place_[at(v)] != Place::Above || ix_.nodes[at(v)].kind != NodeKind::And) continue;
      const model::TaskNode& tn = node(v);
      const Span* own = complete_span(v);
      // Milestone times: fixed, given, or (free) to be found.
      std::vector<std::optional<double>> times(tn.milestones.size());
      for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
        const model::Milestone& ms = tn.milestones[m];
        const auto given = alloc_.milestones.find(ms.id);
        const bool has_given = given != alloc_.milestones.end() && std::isfinite(given->second);
        if (ms.at) {
          times[m] = *ms.at;
          if (has_given && compare(given->second, *ms.at, eps_) != 0) {
            add(rule::kMilestone, {tn.id}, {},
                fmt::format("milestone {} of {} is fixed at {}, the allocation gives {}", ms.id, tn.id, num(*ms.at),
                            num(given->second)),
                fmt::format("give {} or leave {} out", num(*ms.at), ms.id), {given->second});
          }
        } else if (has_given) {
          times[m] = given->second;
        }
        if (!times[m]) continue;
        report_.milestones.push_back(
            {ms.id, tn.id, *times[m], ms.at ? MilestoneSource::Fixed : MilestoneSource::Given});
        if (own != nullptr && !within(*own, *times[m])) {
          add(rule::kMilestone, {tn.id}, {},
              fmt::format("milestone {} ({}, {}) lies outside {} {}", ms.id, num(*times[m]), ms.at ? "fixed" : "given",
                          tn.id, span_text(*own)),
              fmt::format("a milestone lies within its AND node's interval: {} must span {}", tn.id, num(*times[m])),
              {*times[m]});
        }
      }
      // Constraints on a known time, one by one.
      for (const model::IndexedPointConstraint& c : ix_.nodes[at(v)].point_constraints) {
        const Span* s = complete_span(c.node);
        if (s == nullptr) continue;
        if (c.milestone < 0) {
          if (!point_holds(*s, c.time, c.relation))
            add_point_violation(c, *s, c.time, fmt::format("time {}", num(c.time)));
        } else if (const std::optional<double>& t = times[at(c.milestone)]; t && !point_holds(*s, *t, c.relation)) {
          add_point_violation(c, *s, *t, fmt::format("milestone {} ({})", tn.milestones[at(c.milestone)].id, num(*t)));
        }
      }
      // Free milestones: some time must satisfy all their constraints at once.
      for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
        if (times[m]) continue;
        check_free_milestone(v, static_cast<int>(m), own);
      }
    }
  }

  void check_free_milestone(int v, int m, const Span* own) {
    const model::TaskNode& tn = node(v);
    const std::string& id = tn.milestones[at(m)].id;
    std::vector<std::pair<Span, Relation>> conditions;
    std::vector<std::string> texts, nodes, robots;
    std::vector<int> constrained;
    for (const model::IndexedPointConstraint& c : ix_.nodes[at(v)].point_constraints) {
      if (c.milestone != m) continue;
      const Span* s = complete_span(c.node);
      if (s == nullptr) continue;
      conditions.emplace_back(*s, c.relation);
      constrained.push_back(c.node);
      texts.push_back(fmt::format("{} {} {}", node_id(c.node), span_text(*s), braces(c.relation, kIntervalPoint)));
      nodes.push_back(node_id(c.node));
      for (std::string& r : robots_on(c.node)) robots.push_back(std::move(r));
    }
    const std::optional<double> found = find_point(conditions, own);
    if (found) {
      // A time found without the AND node's own interval is only a partial answer: not reported as the milestone's.
      if (own != nullptr) report_.milestones.push_back({id, tn.id, *found, MilestoneSource::Found});
      return;
    }
    nodes.push_back(tn.id);
    const std::string where = own != nullptr ? fmt::format(" within {} {}", tn.id, span_text(*own)) : std::string();
    add(rule::kIntervalPoint, nodes, robots,
        fmt::format("free milestone {} of {}: no time satisfies {}{}", id, tn.id,
                    texts.empty() ? std::string("its constraints") : join(texts, " and "), where),
        fmt::format("move these awards so that one time {} fits all of them", id))
        .awards = first_awards(constrained);
  }

  void check_reserve_sequence() {
    std::vector<int> reserves;
    for (std::size_t k = 0; k < alloc_.awards.size(); ++k) {
      if (alloc_.awards[k].winner == WinnerKind::Reserve && resolved_[k].span) reserves.push_back(static_cast<int>(k));
    }
    std::sort(reserves.begin(), reserves.end(), [&](int a, int b) {
      return resolved_[at(a)].span->start < resolved_[at(b)].span->start ||
             (resolved_[at(a)].span->start == resolved_[at(b)].span->start && a < b);
    });
    const model::Robot& auctioneer = in_.robots[at(ix_.auctioneer)];
    for (std::size_t i = 0; i < reserves.size(); ++i) {
      for (std::size_t j = i + 1; j < reserves.size(); ++j) {
        const Resolved& first = resolved_[at(reserves[i])];
        const Resolved& second = resolved_[at(reserves[j])];
        const Span& a = *first.span;
        const Span& b = *second.span;
        const double dist = model::distance(node(first.node).location, node(second.node).location);
        const double travel = dist / auctioneer.speed;
        // One after the other in either order, the travel time apart.
        if (compare(a.end + travel, b.start, eps_) <= 0 || compare(b.end + travel, a.start, eps_) <= 0) continue;
        const std::string& an = node_id(first.node);
        const std::string& bn = node_id(second.node);
        const double gap = b.start - a.end;
        const std::string apart =
            gap < 0 ? fmt::format("overlap by {}", num(-gap)) : fmt::format("are {} apart", num(gap));
        add(rule::kReserveOverlap, {an, bn}, {auctioneer.id},
            fmt::format(
                "the auctioneer {} keeps {} {} and {} {}, which {}; travelling from {} to {} takes {} (distance {} at "
                "speed {})",
                auctioneer.id, an, span_text(a), bn, span_text(b), apart, an, bn, num(travel), num(dist),
                num(auctioneer.speed)),
            fmt::format("start {} at {} or later, or award one of them to a robot", bn, num(a.end + travel)))
            .awards = {reserves[i], reserves[j]};
      }
    }
  }

  void check_total_cost() {
    double total = 0.0;
    for (const Resolved& r : resolved_) {
      if (!r.winner_known) return;  // computed_total_cost stays empty: no-such-bid etc. already say why
      total += r.cost;
    }
    report_.computed_total_cost = total;
    if (alloc_.total_cost && compare(*alloc_.total_cost, total, eps_) != 0) {
      add(rule::kCost, {}, {},
          fmt::format("total_cost {} differs from the winners' costs, which sum to {}", num(*alloc_.total_cost),
                      num(total)),
          fmt::format("report total_cost {}", num(total)));
    }
  }
};

}  // namespace

std::string Violation::describe() const {
  return hint.empty() ? fmt::format("{}: {}", rule, message) : fmt::format("{}: {} (hint: {})", rule, message, hint);
}

const NodeInterval* Report::interval_of(std::string_view node) const {
  for (const NodeInterval& i : intervals) {
    if (i.checked && i.node == node) return &i;
  }
  return nullptr;
}

Report check_allocation(const model::Instance& instance, const model::Allocation& allocation,
                        const CheckOptions& options) {
  return Checker(instance, allocation, options).run();
}

}  // namespace coba::verify
