#include "coba/model/generate.hpp"

#include "allen_numbers.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "coba/model/cost_model.hpp"
#include "coba/model/validate.hpp"
#include "coba/temporal/random.hpp"

namespace coba::model {
namespace {

using temporal::Relation;
using temporal::Rng;

double round2(double v) { return std::round(v * 100.0) / 100.0; }

using detail::allen_between;

/// Interval-point basic relation (`> si di fi <`) of [a0, a1] to point p.
int interval_point_between(double a0, double a1, double p) {
  if (p < a0) return 0;
  if (p == a0) return 1;
  if (p < a1) return 2;
  if (p == a1) return 3;
  return 4;
}

/// The planted basic relation plus each other one kept with probability 1 − tightness.
Relation planted_set(Rng& rng, int planted, int count, double tightness) {
  Relation rel = Relation::basic(planted);
  for (int b = 0; b < count; ++b) {
    if (b != planted && !rng.chance(tightness)) rel |= Relation::basic(b);
  }
  return rel;
}

class Generator {
 public:
  explicit Generator(const GenerateOptions& options) : opt_(options), rng_(options.seed) {}

  Instance run() {
    inst_.name = fmt::format("gen-s{}", opt_.seed);
    for (int t = 0; t < opt_.types; ++t) {
      inst_.types.push_back({fmt::format("T{}", t + 1), round2(1.0 + 2.0 * rng_.uniform()), round2(0.8 + 0.4 * rng_.uniform())});
    }
    for (int s = 0; s < opt_.subnetworks; ++s) inst_.subnetworks.push_back(fmt::format("N{}", s + 1));
    for (int r = 0; r < opt_.robots; ++r) {
      Robot robot;
      robot.id = r == 0 ? "a0" : fmt::format("r{}", r);
      // Every type appears once before types repeat, so small teams stay varied.
      const int type = r < opt_.types ? (r + 1) % opt_.types : static_cast<int>(rng_.below(static_cast<std::uint64_t>(opt_.types)));
      robot.type = inst_.types[static_cast<std::size_t>(type)].id;
      robot.position = {round2(opt_.arena * rng_.uniform()), round2(opt_.arena * rng_.uniform())};
      robot.speed = inst_.types[static_cast<std::size_t>(type)].speed;
      const int sub = r < opt_.subnetworks ? r : static_cast<int>(rng_.below(static_cast<std::uint64_t>(opt_.subnetworks)));
      robot.subnetwork = inst_.subnetworks[static_cast<std::size_t>(sub)];
      inst_.robots.push_back(std::move(robot));
    }
    const auto n = static_cast<Eigen::Index>(opt_.robots);
    inst_.acquaintance = Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i != j && rng_.chance(opt_.acquaintance_density)) inst_.acquaintance(i, j) = round2(0.3 + 0.7 * rng_.uniform());
      }
    }
    inst_.auction.auctioneer = "a0";

    // The tree and its hidden schedule, top-down.
    const double span = round2(opt_.horizon * (0.5 + 0.5 * rng_.uniform()));
    const double start = round2(rng_.uniform() * (opt_.horizon - span));
    inst_.tree.root = "n0";
    build(start, start + span);
    inst_.tree.nodes.reserve(nodes_.size());
    for (auto& node : nodes_) inst_.tree.nodes.push_back(std::move(node.node));
    constrain();
    bids();
    return std::move(inst_);
  }

 private:
  struct Planted {
    TaskNode node;
    double start = 0.0, end = 0.0;  // hidden schedule
  };

  /// Builds the tree breadth first, so that max_nodes bounds the whole tree:
  /// a node is expanded only if its children still fit.
  void build(double lo, double hi) {
    struct Pending {
      int index, depth;
    };
    nodes_.push_back({});
    nodes_.back().node.id = "n0";
    nodes_.back().start = lo;
    nodes_.back().end = hi;
    std::vector<Pending> queue{{0, 0}};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const auto [index, depth] = queue[q];
      const double a0 = nodes_[static_cast<std::size_t>(index)].start, a1 = nodes_[static_cast<std::size_t>(index)].end;
      const int fan = opt_.min_branching +
                      static_cast<int>(rng_.below(static_cast<std::uint64_t>(opt_.max_branching - opt_.min_branching + 1)));
      if (depth >= opt_.depth || static_cast<int>(nodes_.size()) + fan > opt_.max_nodes) {
        make_leaf(index, a0, a1);
        continue;
      }
      const bool is_or = rng_.chance(opt_.or_share);
      nodes_[static_cast<std::size_t>(index)].node.kind = is_or ? NodeKind::Or : NodeKind::And;
      // OR: each alternative is a possible execution of the whole span. AND:
      // children inside it, one starting at its start and one ending at its end (the hull).
      std::vector<std::pair<double, double>> spans(static_cast<std::size_t>(fan), {a0, a1});
      if (!is_or) {
        // Children last at least min_len and stay inside [a0, a1].
        const double min_len = std::max(0.01, std::min(1.0, round2((a1 - a0) / 2.0)));
        for (auto& [a, b] : spans) {
          a = round2(a0 + (a1 - a0) * rng_.uniform());
          b = round2(a0 + (a1 - a0) * rng_.uniform());
          if (a > b) std::swap(a, b);
          if (b - a < min_len) {
            b = std::min(a1, a + min_len);
            a = b - min_len;
          }
        }
        spans.front().first = a0;
        spans.back().second = a1;
      }
      for (const auto& [a, b] : spans) {
        const int child = static_cast<int>(nodes_.size());
        nodes_.push_back({});
        nodes_.back().node.id = fmt::format("n{}", child);
        nodes_.back().start = a;
        nodes_.back().end = b;
        nodes_[static_cast<std::size_t>(index)].node.children.push_back(nodes_.back().node.id);
        queue.push_back({child, depth + 1});
      }
    }
  }

  void make_leaf(int index, double lo, double hi) {
    Planted& p = nodes_[static_cast<std::size_t>(index)];
    p.node.kind = NodeKind::Leaf;
    p.node.location = {round2(opt_.arena * rng_.uniform()), round2(opt_.arena * rng_.uniform())};
    p.node.duration = std::max(1.0, round2((hi - lo) * (0.3 + 0.4 * rng_.uniform())));
    const int capable = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(std::min(2, opt_.types))));
    const auto first = static_cast<int>(rng_.below(static_cast<std::uint64_t>(opt_.types)));
    for (int k = 0; k < capable; ++k) p.node.capable_types.push_back(inst_.types[static_cast<std::size_t>((first + k) % opt_.types)].id);
  }

  void constrain() {
    std::unordered_map<std::string, std::size_t> by_id;
    for (std::size_t k = 0; k < nodes_.size(); ++k) by_id[inst_.tree.nodes[k].id] = k;
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      TaskNode& node = inst_.tree.nodes[k];
      const Planted& p = nodes_[k];
      if (rng_.chance(opt_.window_share)) {
        const double slack = opt_.window_slack * opt_.horizon;
        node.window.release = std::max(0.0, round2(p.start - slack * rng_.uniform()));
        node.window.deadline = round2(p.end + slack * rng_.uniform());
        if (!rng_.chance(0.5)) {
          if (rng_.chance(0.5)) node.window.release.reset();
          else node.window.deadline.reset();
        }
      }
      if (node.kind != NodeKind::And) continue;
      for (std::size_t i = 0; i < node.children.size(); ++i) {
        for (std::size_t j = i + 1; j < node.children.size(); ++j) {
          if (!rng_.chance(opt_.constraint_density)) continue;
          const Planted& a = nodes_[by_id.at(node.children[i])];
          const Planted& b = nodes_[by_id.at(node.children[j])];
          const int planted = allen_between(a.start, a.end, b.start, b.end);
          node.interval_constraints.push_back(
              {node.children[i], node.children[j], planted_set(rng_, planted, temporal::allen::kCount, opt_.tightness)});
        }
      }
      if (rng_.chance(opt_.point_constraint_share)) {
        const std::size_t c = rng_.below(node.children.size());
        const Planted& child = nodes_[by_id.at(node.children[c])];
        const double t = round2(p.start + (p.end - p.start) * rng_.uniform());
        PointConstraint pc;
        pc.node = node.children[c];
        if (rng_.chance(0.5)) {
          const std::string id = node.id + "_m";
          node.milestones.push_back({id, rng_.chance(0.5) ? std::optional<double>(t) : std::nullopt});
          pc.milestone = id;
        } else {
          pc.time = t;
        }
        pc.relation = planted_set(rng_, interval_point_between(child.start, child.end, t), 5, opt_.tightness);
        node.point_constraints.push_back(std::move(pc));
      }
    }
  }

  void bids() {
    CostModelOptions cm;
    cm.inner_bids = opt_.inner_bid_share > 0.0;
    cm.indirect_bids = opt_.indirect_share > 0.0;
    std::vector<Bid> all = model_bids(inst_, cm);
    std::unordered_map<std::string, bool> absent;
    for (const TaskNode& node : inst_.tree.nodes) {
      if (node.kind == NodeKind::Leaf) absent[node.id] = rng_.chance(opt_.absent_share);
    }
    std::unordered_map<std::string, NodeKind> kind;
    for (const TaskNode& node : inst_.tree.nodes) kind[node.id] = node.kind;
    for (Bid& b : all) {
      double keep = opt_.bid_density;
      if (b.indirect()) keep = opt_.indirect_share;
      else if (kind.at(b.node) != NodeKind::Leaf) keep = opt_.inner_bid_share;
      else if (absent.at(b.node)) keep = 0.0;
      if (!rng_.chance(keep)) continue;
      b.cost = round2(b.cost * (1.0 - opt_.cost_noise + 2.0 * opt_.cost_noise * rng_.uniform()));
      inst_.bids.push_back(std::move(b));
    }
    // An indirect bid stands only where its relay has no direct bid left on the node.
    std::vector<Bid> kept;
    for (const Bid& b : inst_.bids) {
      if (b.indirect()) {
        const bool has_direct = std::any_of(inst_.bids.begin(), inst_.bids.end(), [&](const Bid& d) {
          return !d.indirect() && d.robot == b.robot && d.node == b.node;
        });
        if (has_direct) continue;
      }
      kept.push_back(b);
    }
    inst_.bids = std::move(kept);
    for (Reserve& r : model_reserves(inst_)) {
      if (absent.at(r.node) || !rng_.chance(opt_.reserve_share)) continue;
      r.cost = round2(r.cost * opt_.reserve_markup);
      inst_.auction.reserves.push_back(std::move(r));
    }
    // Last, and only when asked for: every earlier draw stays the same.
    if (opt_.auctioneer_relay_share > 0.0 && cm.indirect_bids) {
      cm.auctioneer_relays = true;
      for (Bid& b : model_bids(inst_, cm)) {
        if (b.robot != inst_.auction.auctioneer || !rng_.chance(opt_.auctioneer_relay_share)) continue;
        b.cost = round2(b.cost * (1.0 - opt_.cost_noise + 2.0 * opt_.cost_noise * rng_.uniform()));
        inst_.bids.push_back(std::move(b));
      }
    }
  }

  const GenerateOptions& opt_;
  Rng rng_;
  Instance inst_;
  std::vector<Planted> nodes_;
};

}  // namespace

std::string check_options(const GenerateOptions& o) {
  const auto share = [](double v) { return v >= 0.0 && v <= 1.0; };
  // Sizes first, each against its limit, before anything is allocated.
  const auto size = [](const char* name, int value, int lo, int hi) -> std::string {
    if (value >= lo && value <= hi) return {};
    return fmt::format("{} must be in [{}, {}]{}, found {}", name, lo, hi, value > hi ? " (the generator's limit)" : "", value);
  };
  for (const std::string& bad : {size("robots", o.robots, 1, kMaxGeneratedRobots), size("types", o.types, 1, kMaxGeneratedTypes),
                                 size("depth", o.depth, 0, kMaxGeneratedDepth), size("max nodes", o.max_nodes, 1, kMaxGeneratedNodes),
                                 size("max branching", o.max_branching, 1, kMaxGeneratedBranching)}) {
    if (!bad.empty()) return bad;
  }
  if (std::int64_t{o.robots} * o.max_nodes > kMaxGeneratedRobotsTimesNodes) {
    return fmt::format("robots × max nodes must be at most {} (the generator's limit), found {} × {}", kMaxGeneratedRobotsTimesNodes, o.robots,
                       o.max_nodes);
  }
  if (o.subnetworks < 1 || o.subnetworks > o.robots) return "subnetworks must be in [1, robots]";
  if (o.min_branching < 1 || o.max_branching < o.min_branching) return "need 1 <= min branching <= max branching";
  for (const double v : {o.or_share, o.constraint_density, o.tightness, o.point_constraint_share, o.window_share,
                         o.acquaintance_density, o.bid_density, o.absent_share, o.indirect_share, o.inner_bid_share,
                         o.auctioneer_relay_share, o.reserve_share, o.cost_noise}) {
    if (!share(v)) return "shares, densities, tightness and noise must be in [0, 1]";
  }
  if (!(o.window_slack >= 0.0)) return "window slack must be >= 0";
  if (!(o.reserve_markup >= 0.0)) return "reserve markup must be >= 0";
  if (!(o.arena > 0.0) || !(o.horizon > 0.0)) return "arena and horizon must be > 0";
  return {};
}

Instance generate_instance(const GenerateOptions& options) { return Generator(options).run(); }

}  // namespace coba::model
