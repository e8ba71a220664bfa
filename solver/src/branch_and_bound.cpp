#include "coba/solver/branch_and_bound.hpp"
#include "coba/io/number.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "coba/model/schedule.hpp"
#include "coba/temporal/deadline.hpp"

namespace coba::solver {
namespace {

using model::IndexedBid;
using model::IndexedInstance;
using model::IndexedNode;
using model::kInfinity;
using model::NodeKind;
using model::ScheduledAward;

class Search {
 public:
  /// `staffing_only`: look for the first covering that robots can staff,
  /// ignoring time (to tell a robot conflict from a temporal one).
  Search(const IndexedInstance& ix, const ClearingOptions& options, BranchAndBoundStats& stats, BranchTracer* tracer,
         bool staffing_only = false)
      : ix_(ix), opt_(options), stats_(stats), tracer_(tracer), staffing_only_(staffing_only),
        used_(ix.source->robots.size(), 0), memo_(ix.nodes.size(), -1.0) {}

  ClearingResult run() {
    const auto begin = std::chrono::steady_clock::now();
    deadline_ = temporal::Deadline::after(opt_.time_limit_s, begin).or_when(opt_.stop);
    open_ = {ix_.root};
    stats_.root_bound = bound();
    stats_.nodes = 1;
    visit(0);
    ClearingResult r = result();  // its explanation counts against the limit too
    stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return r;
  }

 private:
  /// Cheapest cover of node v with the robots still free (∞ if none).
  double cover(int v) {
    double& m = memo_[static_cast<std::size_t>(v)];
    if (m >= 0.0) return m;
    const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
    double best = kInfinity;
    for (const int b : node.bids) {
      const IndexedBid& bid = ix_.bids[static_cast<std::size_t>(b)];
      if (bid.usable() && free(bid)) best = std::min(best, bid.cost);
    }
    if (node.reserve >= 0) best = std::min(best, reserve_cost(v));
    if (node.kind == NodeKind::And) {
      double sum = 0.0;
      for (const int c : node.children) sum += cover(c);
      best = std::min(best, sum);
    } else if (node.kind == NodeKind::Or) {
      for (const int c : node.children) best = std::min(best, cover(c));
    }
    return m = best;
  }

  [[nodiscard]] double reserve_cost(int v) const {
    return ix_.source->auction.reserves[static_cast<std::size_t>(ix_.nodes[static_cast<std::size_t>(v)].reserve)].cost;
  }
  [[nodiscard]] bool free(const IndexedBid& b) const {
    return used_[static_cast<std::size_t>(b.robot)] == 0 && (b.executor < 0 || used_[static_cast<std::size_t>(b.executor)] == 0);
  }

  /// Fewest robots that can cover node v with the robots still free (a reserve
  /// needs none, a direct award one, an indirect award two); a large number if
  /// v cannot be covered. Robots in `reach` are those some such cover could use.
  int robots_needed(int v, std::vector<char>& reach) {
    constexpr int kNever = 1 << 20;
    const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
    int best = node.reserve >= 0 ? 0 : kNever;
    for (const int b : node.bids) {
      const IndexedBid& bid = ix_.bids[static_cast<std::size_t>(b)];
      if (!bid.usable() || !free(bid)) continue;
      reach[static_cast<std::size_t>(bid.robot)] = 1;
      if (bid.executor >= 0) reach[static_cast<std::size_t>(bid.executor)] = 1;
      best = std::min(best, bid.executor >= 0 ? 2 : 1);
    }
    if (node.kind == NodeKind::And) {
      int sum = 0;
      for (const int c : node.children) sum = std::min(kNever, sum + robots_needed(c, reach));
      best = std::min(best, sum);
    } else if (node.kind == NodeKind::Or) {
      for (const int c : node.children) best = std::min(best, robots_needed(c, reach));
    }
    return best;
  }

  /// How many robots the open nodes need at least, and how many free ones
  /// could serve them; needed > available: no completion can staff them.
  struct RobotCount {
    long needed = 0;
    long available = 0;
  };
  RobotCount count_robots() {
    std::vector<char> reach(used_.size(), 0);
    RobotCount c;
    for (const int v : open_) c.needed += robots_needed(v, reach);
    c.available = std::count(reach.begin(), reach.end(), char{1});
    return c;
  }

  double bound() {
    std::fill(memo_.begin(), memo_.end(), -1.0);
    double sum = cost_;
    for (const int v : open_) sum += cover(v);
    return sum;
  }

  struct Option {
    Decision decision;
    double key = 0.0;  // the option's own cheapest cost, for ordering
  };

  /// The options of open node v that the free robots allow, cheapest first.
  std::vector<Option> options(int v) {
    std::vector<Option> out;
    const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
    for (const int b : node.bids) {
      const IndexedBid& bid = ix_.bids[static_cast<std::size_t>(b)];
      if (!bid.usable()) continue;
      if (!free(bid)) {
        ++stats_.conflict_prunes;
        continue;
      }
      out.push_back({{Decision::Kind::Award, v, b, -1}, bid.cost});
    }
    if (node.reserve >= 0) out.push_back({{Decision::Kind::Reserve, v, -1, -1}, reserve_cost(v)});
    if (node.kind == NodeKind::And) {
      double sum = 0.0;
      for (const int c : node.children) sum += cover(c);
      out.push_back({{Decision::Kind::Expand, v, -1, -1}, sum});
    } else if (node.kind == NodeKind::Or) {
      for (const int c : node.children) out.push_back({{Decision::Kind::Choose, v, -1, c}, cover(c)});
    }
    std::stable_sort(out.begin(), out.end(), [](const Option& a, const Option& b) { return a.key < b.key; });
    return out;
  }

  [[nodiscard]] bool out_of_budget() const {
    if (opt_.node_limit > 0 && stats_.nodes >= opt_.node_limit) return true;
    return deadline_.passed();
  }

  /// `refined`: the decision that led here changed the cut's shape (the root,
  /// an expansion, an OR choice). The relaxed schedule check costs a DTP
  /// solve (milliseconds on a 60-node tree), so it runs only there and only
  /// on the first kPartialCheckDepth levels, where a refutation prunes most.
  void visit(std::uint64_t id, bool refined = true, int depth = 0) {
    const double b = bound();
    if (open_.empty()) {
      complete(id);
      return;
    }
    if (b >= best_cost_ - opt_.tolerance || b == kInfinity) {
      ++stats_.bound_prunes;
      if (tracer_ != nullptr) tracer_->closed_by_bound(id, b);
      return;
    }
    if (const RobotCount robots = count_robots(); robots.needed > robots.available) {
      ++stats_.robot_prunes;
      if (tracer_ != nullptr) tracer_->closed_by_conflict(id, robots.needed, robots.available);
      return;
    }
    // The certificate has no closure for the relaxation yet: a traced search
    // does without it (larger, still complete).
    if (tracer_ == nullptr && !staffing_only_ && refined && depth <= kPartialCheckDepth && temporally_impossible()) {
      ++stats_.partial_temporal_prunes;
      return;
    }
    // Branch on the open node with the fewest options (forced ones first).
    std::size_t pick = 0;
    std::vector<Option> opts;
    for (std::size_t k = 0; k < open_.size(); ++k) {
      std::vector<Option> o = options(open_[k]);
      if (k == 0 || o.size() < opts.size()) {
        pick = k;
        opts = std::move(o);
      }
    }
    const int v = open_[pick];
    if (tracer_ != nullptr) tracer_->branch(id, v);
    open_.erase(open_.begin() + static_cast<std::ptrdiff_t>(pick));
    for (const Option& o : opts) {
      if (out_of_budget()) {
        limit_hit_ = true;
        unexplored_bound_ = std::min(unexplored_bound_, b);
        break;
      }
      const std::uint64_t child = stats_.nodes++;
      if (tracer_ != nullptr) tracer_->child(child, id, o.decision);
      apply(o.decision, +1);
      visit(child, o.decision.kind == Decision::Kind::Expand || o.decision.kind == Decision::Kind::Choose, depth + 1);
      apply(o.decision, -1);
      if (limit_hit_) {
        unexplored_bound_ = std::min(unexplored_bound_, b);
        break;
      }
    }
    open_.insert(open_.begin() + static_cast<std::ptrdiff_t>(pick), v);
  }

  /// Applies (+1) or undoes (-1) a decision on the open node already removed.
  void apply(const Decision& d, int sign) {
    const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(d.node)];
    switch (d.kind) {
      case Decision::Kind::Award: {
        const IndexedBid& bid = ix_.bids[static_cast<std::size_t>(d.bid)];
        const char mark = sign > 0 ? 1 : 0;
        used_[static_cast<std::size_t>(bid.robot)] = mark;
        if (bid.executor >= 0) used_[static_cast<std::size_t>(bid.executor)] = mark;
        cost_ += sign * bid.cost;
        if (sign > 0) awards_.push_back({d.node, d.bid});
        else awards_.pop_back();
        break;
      }
      case Decision::Kind::Reserve:
        cost_ += sign * reserve_cost(d.node);
        if (sign > 0) awards_.push_back({d.node, -1});
        else awards_.pop_back();
        break;
      case Decision::Kind::Expand:
        if (sign > 0) open_.insert(open_.end(), node.children.begin(), node.children.end());
        else open_.resize(open_.size() - node.children.size());
        break;
      case Decision::Kind::Choose:
        if (sign > 0) open_.push_back(d.child);
        else open_.pop_back();
        break;
    }
    if (awards_.empty()) cost_ = 0.0;  // no drift from adding and subtracting
  }

  /// Schedule searches stop at the search's deadline; `node_limit` 0: none.
  [[nodiscard]] model::ScheduleOptions schedule_options(std::uint64_t node_limit) const {
    model::ScheduleOptions o;
    o.dtp.node_limit = node_limit;
    o.dtp.deadline = deadline_;
    return o;
  }

  /// True when no completion of the current partial allocation has a
  /// schedule (model::check_partial_schedule, a relaxation). Bounded: an
  /// undecided relaxation prunes nothing.
  bool temporally_impossible() {
    ++stats_.partial_schedules;
    const model::PartialScheduleResult r =
        model::check_partial_schedule(ix_, awards_, open_, schedule_options(kPartialScheduleNodeLimit));
    stats_.schedule_nodes += r.stats.nodes;
    return r.status == model::PartialScheduleResult::Status::Impossible;
  }
  static constexpr std::uint64_t kPartialScheduleNodeLimit = 500;
  static constexpr int kPartialCheckDepth = 6;

  void complete(std::uint64_t id) {
    any_covering_ = true;
    if (staffing_only_) {  // found one: stop
      first_infeasible_ = awards_;
      limit_hit_ = true;
      return;
    }
    cost_ = exact_cost();
    if (cost_ >= best_cost_ - opt_.tolerance) {
      ++stats_.bound_prunes;
      if (tracer_ != nullptr) tracer_->closed_by_bound(id, cost_);
      return;
    }
    ++stats_.schedules;
    model::ScheduleResult s = model::schedule_awards(ix_, awards_, schedule_options(0));
    stats_.schedule_nodes += s.stats.nodes;
    if (s.status == model::ScheduleResult::Status::Unknown) {  // out of time: undecided, not infeasible
      limit_hit_ = true;
      unexplored_bound_ = std::min(unexplored_bound_, cost_);
      return;
    }
    const bool feasible = s.status == model::ScheduleResult::Status::Consistent;
    if (tracer_ != nullptr) tracer_->complete(id, cost_, feasible);
    if (!feasible) {
      ++stats_.temporal_prunes;
      if (first_infeasible_.empty()) first_infeasible_ = awards_;
      return;
    }
    ++stats_.incumbents;
    best_cost_ = cost_;
    best_awards_ = awards_;
    best_schedule_ = std::move(s);
  }

  /// The awards' costs summed in award order (the running sum may drift).
  [[nodiscard]] double exact_cost() const {
    double sum = 0.0;
    for (const ScheduledAward& a : awards_) sum += a.bid < 0 ? reserve_cost(a.node) : ix_.bids[static_cast<std::size_t>(a.bid)].cost;
    return sum;
  }

  ClearingResult result() {
    ClearingResult r;
    if (!best_awards_.empty()) {
      r.has_allocation = true;
      r.allocation = model::make_allocation(ix_, best_awards_, best_schedule_, "coba branch-and-bound");
      r.cost = best_cost_;
    }
    if (limit_hit_) {
      r.status = ClearingStatus::Limit;
      r.lower_bound = std::min(best_cost_, unexplored_bound_);
      r.explanation = "stopped by a limit";
      return r;
    }
    if (r.has_allocation) {
      r.status = ClearingStatus::Optimal;
      r.lower_bound = r.cost;
      return r;
    }
    r.status = ClearingStatus::Unallocatable;
    r.lower_bound = kInfinity;
    std::fill(used_.begin(), used_.end(), 0);
    std::fill(memo_.begin(), memo_.end(), -1.0);
    if (cover(ix_.root) == kInfinity) {
      r.reason = UnallocatableReason::CandidateAbsent;
      absent(ix_.root, r.absent_leaves);
      std::string list;
      for (const std::string& l : r.absent_leaves) list += (list.empty() ? "" : ", ") + l;
      r.explanation = fmt::format("candidate absent: no usable bid or reserve can cover {}", list);
    } else if (const Staffing staffing = any_covering_ ? Staffing::Found : staffable_covering();
               staffing == Staffing::Unknown) {
      r.reason = UnallocatableReason::Unclassified;
      r.explanation =
          "no covering of the tree both robots can staff and time allows; whether one that robots can staff exists "
          "was not settled within the limit";
    } else if (staffing == Staffing::Found) {
      r.reason = UnallocatableReason::Temporal;
      // The explanation (one schedule search per constraint) stops at the
      // search's deadline like everything else.
      model::ScheduleOptions so = schedule_options(0);
      so.explain = true;
      const model::ScheduleResult s = model::schedule_awards(ix_, first_infeasible_, so);
      const std::string why = s.status == model::ScheduleResult::Status::Inconsistent
                                  ? s.explanation
                                  : "not explained within the time limit (no schedule, as proven by the search)";
      r.explanation = "every covering the robots can staff is temporally infeasible; the first tried: " + why;
    } else {
      r.reason = UnallocatableReason::RobotConflict;
      r.explanation = "every covering of the tree needs some robot twice";
    }
    return r;
  }

  enum class Staffing { None, Found, Unknown };

  /// After the relaxed schedule check pruned partial allocations, whether some
  /// covering that robots can staff exists (then the instance is temporally,
  /// not robot-, infeasible); it becomes first_infeasible_. Unknown: the
  /// limits (the same deadline, a node limit of its own) stopped the look.
  Staffing staffable_covering() {
    if (stats_.partial_temporal_prunes == 0) return Staffing::None;
    BranchAndBoundStats sub_stats;
    Search staffing(ix_, opt_, sub_stats, nullptr, true);
    staffing.open_ = {ix_.root};
    staffing.deadline_ = deadline_;
    staffing.visit(0);
    if (!staffing.any_covering_) return staffing.limit_hit_ ? Staffing::Unknown : Staffing::None;
    first_infeasible_ = staffing.first_infeasible_;
    return Staffing::Found;
  }

  /// Leaves that leave the tree uncoverable (with every robot free).
  void absent(int v, std::vector<std::string>& out) {
    const IndexedNode& node = ix_.nodes[static_cast<std::size_t>(v)];
    if (node.kind == NodeKind::Leaf) {
      out.push_back(ix_.source->tree.nodes[static_cast<std::size_t>(v)].id);
      return;
    }
    for (const int c : node.children) {
      if (cover(c) == kInfinity) absent(c, out);
    }
  }

  const IndexedInstance& ix_;
  const ClearingOptions& opt_;
  BranchAndBoundStats& stats_;
  BranchTracer* tracer_;
  bool staffing_only_ = false;
  std::vector<char> used_;
  std::vector<double> memo_;
  std::vector<int> open_;
  std::vector<ScheduledAward> awards_;
  double cost_ = 0.0;
  double best_cost_ = kInfinity;
  std::vector<ScheduledAward> best_awards_;
  model::ScheduleResult best_schedule_;
  std::vector<ScheduledAward> first_infeasible_;
  bool any_covering_ = false;
  bool limit_hit_ = false;
  double unexplored_bound_ = kInfinity;
  temporal::Deadline deadline_;
};

}  // namespace

std::string format_stats(const BranchAndBoundStats& s) {
  return fmt::format(
      "nodes: {}\nbound_prunes: {}\nconflict_prunes: {}\nrobot_prunes: {}\ntemporal_prunes: {}\n"
      "partial_temporal_prunes: {}\nschedules: {}\npartial_schedules: {}\nschedule_nodes: {}\nincumbents: {}\n"
      "root_bound: {}\nseconds: {}\n",
      s.nodes, s.bound_prunes, s.conflict_prunes, s.robot_prunes, s.temporal_prunes, s.partial_temporal_prunes,
      s.schedules, s.partial_schedules, s.schedule_nodes, s.incumbents, io::human_number(s.root_bound),
      io::human_number(s.seconds));
}

ClearingResult solve_branch_and_bound(const IndexedInstance& ix, const ClearingOptions& options,
                                      BranchAndBoundStats* stats, BranchTracer* tracer) {
  BranchAndBoundStats local;
  BranchAndBoundStats& s = stats != nullptr ? *stats : local;
  s = {};
  return Search(ix, options, s, tracer).run();
}

}  // namespace coba::solver
