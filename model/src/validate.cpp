#include "coba/model/validate.hpp"

#include "json_pointer.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

namespace coba::model {
namespace {

using detail::at;

class Validator {
 public:
  explicit Validator(const Instance& instance) : inst_(instance) {}

  std::vector<Problem> run() {
    name();
    types();
    subnetworks();
    robots();
    acquaintance();
    tree();
    decompositions();
    bids();
    auction();
    cost_sum();
    return std::move(problems_);
  }

 private:
  void report(std::string path, std::string message) { problems_.push_back({std::move(path), std::move(message)}); }

  void finite(double v, const std::string& path) {
    if (!std::isfinite(v)) report(path, "expected a finite number");
  }
  void positive(double v, const std::string& path, const char* what) {
    if (!std::isfinite(v)) report(path, "expected a finite number");
    else if (!(v > 0.0)) report(path, fmt::format("{} must be > 0, found {}", what, v));
  }
  void non_negative(double v, const std::string& path, const char* what) {
    if (!std::isfinite(v)) report(path, "expected a finite number");
    else if (v < 0.0) report(path, fmt::format("{} must be >= 0, found {}", what, v));
  }

  /// Ids are single tokens of the line formats (certificates, proofs): no
  /// byte below 0x21 (whitespace, control characters) and no 0x7f; UTF-8
  /// (bytes above 0x7f) is fine. Reports what is wrong; false if the id is
  /// empty (nothing to register: references to it are unknown).
  bool token(const std::string& id, const std::string& path, const char* what) {
    if (id.empty()) {
      report(path, fmt::format("{} must not be empty", what));
      return false;
    }
    for (std::size_t i = 0; i < id.size(); ++i) {
      const auto c = static_cast<unsigned char>(id[i]);
      if (c < 0x21 || c == 0x7f) {
        report(path, fmt::format("{} must not contain whitespace or control characters, found byte 0x{:02x} at {} in "
                                 "\"{}\"", what, c, i, escaped(id)));
        break;
      }
    }
    return true;
  }
  /// Control characters as \xNN, so that a message stays one line.
  static std::string escaped(const std::string& s) {
    std::string out;
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
      else out += ch;
    }
    return out;
  }

  /// The name is free text (spaces allowed) but one line.
  void name() {
    for (std::size_t i = 0; i < inst_.name.size(); ++i) {
      const auto c = static_cast<unsigned char>(inst_.name[i]);
      if (c < 0x20 || c == 0x7f) {
        report("/name", fmt::format("the instance name must not contain control characters, found byte 0x{:02x} at {}",
                                    c, i));
        return;
      }
    }
  }

  void types() {
    for (std::size_t k = 0; k < inst_.types.size(); ++k) {
      const RobotType& t = inst_.types[k];
      const std::string p = at("/types", k);
      if (token(t.id, at(p, "id"), "a robot type id") && !type_.emplace(t.id, static_cast<int>(k)).second) {
        report(at(p, "id"), fmt::format("duplicate robot type id \"{}\"", t.id));
      }
      positive(t.speed, at(p, "speed"), "speed");
      positive(t.work_factor, at(p, "work_factor"), "work_factor");
    }
  }

  void subnetworks() {
    for (std::size_t k = 0; k < inst_.subnetworks.size(); ++k) {
      const std::string& s = inst_.subnetworks[k];
      if (token(s, at("/subnetworks", k), "a sub-network id") && !subnetwork_.emplace(s, static_cast<int>(k)).second) {
        report(at("/subnetworks", k), fmt::format("duplicate sub-network id \"{}\"", s));
      }
    }
  }

  void robots() {
    if (inst_.robots.empty()) report("/robots", "an instance needs at least one robot (the auctioneer)");
    for (std::size_t k = 0; k < inst_.robots.size(); ++k) {
      const Robot& r = inst_.robots[k];
      const std::string p = at("/robots", k);
      if (!token(r.id, at(p, "id"), "a robot id")) {
        // reported
      } else if (r.id == "reserve") {
        report(at(p, "id"), "\"reserve\" is not a robot id (allocations use it for the auctioneer's reserve)");
      } else if (!robot_.emplace(r.id, static_cast<int>(k)).second) {
        report(at(p, "id"), fmt::format("duplicate robot id \"{}\"", r.id));
      }
      if (type_.count(r.type) == 0) report(at(p, "type"), fmt::format("unknown robot type \"{}\"", r.type));
      finite(r.position.x, at(at(p, "position"), std::size_t{0}));
      finite(r.position.y, at(at(p, "position"), std::size_t{1}));
      positive(r.speed, at(p, "speed"), "speed");
      if (subnetwork_.count(r.subnetwork) == 0) {
        report(at(p, "subnetwork"), fmt::format("unknown sub-network \"{}\"", r.subnetwork));
      }
    }
  }

  void acquaintance() {
    const auto n = static_cast<Eigen::Index>(inst_.robots.size());
    const Eigen::MatrixXd& a = inst_.acquaintance;
    if (a.rows() != n || a.cols() != n) {
      report("/robots", fmt::format("the acquaintance matrix is {}x{}, expected {}x{} (one row per robot)", a.rows(),
                                    a.cols(), n, n));
      return;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      const Robot& ri = inst_.robots[static_cast<std::size_t>(i)];
      for (Eigen::Index j = 0; j < n; ++j) {
        const double v = a(i, j);
        const std::string p = at(at(at("/robots", static_cast<std::size_t>(i)), "acquaintances"),
                                 inst_.robots[static_cast<std::size_t>(j)].id);
        if (i == j) {
          if (v != 1.0) report(p, fmt::format("a robot's acquaintance with itself is 1 (a_ii = 1), found {}", v));
        } else if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
          report(p, fmt::format("an acquaintance degree is in [0, 1], found {} ({} of {})", v, ri.id,
                                inst_.robots[static_cast<std::size_t>(j)].id));
        }
      }
    }
  }

  void window(const Window& w, const std::string& p) {
    if (w.release) finite(*w.release, at(p, "release"));
    if (w.deadline) finite(*w.deadline, at(p, "deadline"));
    if (w.release && w.deadline && *w.release > *w.deadline) {
      report(p, fmt::format("release {} is after deadline {}", *w.release, *w.deadline));
    }
  }

  void tree() {
    const auto& nodes = inst_.tree.nodes;
    if (nodes.empty()) report("/tree/nodes", "a task tree needs at least one node");
    // Ids: nodes and milestones share one name space.
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const TaskNode& n = nodes[k];
      const std::string p = at("/tree/nodes", k);
      if (token(n.id, at(p, "id"), "a node id") && !node_.emplace(n.id, static_cast<int>(k)).second) {
        report(at(p, "id"), fmt::format("duplicate node id \"{}\"", n.id));
      }
    }
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      for (std::size_t m = 0; m < nodes[k].milestones.size(); ++m) {
        const Milestone& ms = nodes[k].milestones[m];
        const std::string p = at(at(at("/tree/nodes", k), "milestones"), m);
        if (!token(ms.id, at(p, "id"), "a milestone id")) {
          // reported
        } else if (node_.count(ms.id) != 0) report(at(p, "id"), fmt::format("milestone id \"{}\" is also a node id", ms.id));
        else if (!milestone_.emplace(ms.id, static_cast<int>(k)).second) {
          report(at(p, "id"), fmt::format("duplicate milestone id \"{}\"", ms.id));
        }
        if (ms.at) finite(*ms.at, at(p, "at"));
      }
    }
    // Structure: parents, the root, cycles, reachability.
    std::vector<int> parent(nodes.size(), -1);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const TaskNode& n = nodes[k];
      const std::string p = at("/tree/nodes", k);
      if (n.kind == NodeKind::Leaf && !n.children.empty()) {
        report(at(p, "children"), fmt::format("leaf \"{}\" has children (only AND and OR nodes do)", n.id));
      }
      if (n.kind != NodeKind::Leaf && n.children.empty()) {
        report(at(p, "children"), fmt::format("{} node \"{}\" needs at least one child", to_string(n.kind), n.id));
      }
      std::set<std::string> seen;
      for (std::size_t c = 0; c < n.children.size(); ++c) {
        const std::string cp = at(at(p, "children"), c);
        const auto it = node_.find(n.children[c]);
        if (it == node_.end()) {
          report(cp, fmt::format("unknown node id \"{}\"", n.children[c]));
          continue;
        }
        if (!seen.insert(n.children[c]).second) {
          report(cp, fmt::format("\"{}\" is listed twice as a child of \"{}\"", n.children[c], n.id));
          continue;
        }
        const auto child = static_cast<std::size_t>(it->second);
        if (child == k) {
          report(cp, fmt::format("node \"{}\" is its own child (a cycle)", n.id));
        } else if (parent[child] >= 0) {
          report(cp, fmt::format("node \"{}\" is already a child of \"{}\" (a tree node has one parent)", n.children[c],
                                 nodes[static_cast<std::size_t>(parent[child])].id));
        } else {
          parent[child] = static_cast<int>(k);
        }
      }
    }
    const auto root = node_.find(inst_.tree.root);
    if (root == node_.end()) {
      report("/tree/root", fmt::format("unknown node id \"{}\"", inst_.tree.root));
    } else if (parent[static_cast<std::size_t>(root->second)] >= 0) {
      report("/tree/root", fmt::format("the root \"{}\" is a child of \"{}\"", inst_.tree.root,
                                       nodes[static_cast<std::size_t>(parent[static_cast<std::size_t>(root->second)])].id));
    } else {
      // Each node has at most one parent, so a node not reachable from the root
      // either sits on a cycle or hangs from another root.
      std::vector<char> reached(nodes.size(), 0);
      std::vector<int> stack{root->second};
      reached[static_cast<std::size_t>(root->second)] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (const std::string& c : nodes[static_cast<std::size_t>(v)].children) {
          const auto it = node_.find(c);
          if (it == node_.end() || reached[static_cast<std::size_t>(it->second)] != 0) continue;
          if (parent[static_cast<std::size_t>(it->second)] != v) continue;
          reached[static_cast<std::size_t>(it->second)] = 1;
          stack.push_back(it->second);
        }
      }
      std::vector<char> reported(nodes.size(), 0);
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        if (reached[k] != 0 || reported[k] != 0) continue;
        // Walk up the parents: a repeat is a cycle, the top is a second root.
        std::vector<std::size_t> chain;
        std::vector<char> on_chain(nodes.size(), 0);
        std::size_t v = k;
        while (parent[v] >= 0 && on_chain[v] == 0) {
          on_chain[v] = 1;
          chain.push_back(v);
          v = static_cast<std::size_t>(parent[v]);
        }
        if (on_chain[v] != 0) {
          std::string cycle = nodes[v].id;
          std::size_t u = static_cast<std::size_t>(parent[v]);
          while (u != v) {
            cycle = nodes[u].id + " -> " + cycle;
            reported[u] = 1;
            u = static_cast<std::size_t>(parent[u]);
          }
          cycle = nodes[v].id + " -> " + cycle;
          if (reported[v] == 0) report(at("/tree/nodes", v), fmt::format("the tree has a cycle: {}", cycle));
          reported[v] = 1;
        } else if (reported[v] == 0) {
          report(at("/tree/nodes", v),
                 fmt::format("node \"{}\" is not reachable from the root \"{}\"", nodes[v].id, inst_.tree.root));
          reported[v] = 1;
        }
        for (const std::size_t c : chain) reported[c] = 1;
      }
    }
    for (std::size_t k = 0; k < nodes.size(); ++k) node(k);
  }

  bool is_child(const TaskNode& n, const std::string& id) const {
    for (const std::string& c : n.children) {
      if (c == id) return true;
    }
    return false;
  }

  void node(std::size_t k) {
    const TaskNode& n = inst_.tree.nodes[k];
    const std::string p = at("/tree/nodes", k);
    window(n.window, at(p, "window"));
    if (n.kind == NodeKind::Leaf) {
      finite(n.location.x, at(at(p, "location"), std::size_t{0}));
      finite(n.location.y, at(at(p, "location"), std::size_t{1}));
      positive(n.duration, at(p, "duration"), "a leaf's duration");
      if (n.capable_types.empty()) report(at(p, "capable"), fmt::format("leaf \"{}\" lists no capable robot type", n.id));
      for (std::size_t c = 0; c < n.capable_types.size(); ++c) {
        if (type_.count(n.capable_types[c]) == 0) {
          report(at(at(p, "capable"), c), fmt::format("unknown robot type \"{}\"", n.capable_types[c]));
        }
      }
    }
    if (n.kind != NodeKind::And) {
      const char* why = n.kind == NodeKind::Or ? "the children of an OR node are alternatives, never executed together"
                                               : "a leaf has no children to constrain";
      if (!n.milestones.empty()) report(at(p, "milestones"), fmt::format("milestones belong to AND nodes: {}", why));
      if (!n.interval_constraints.empty()) {
        report(at(p, "constraints"), fmt::format("constraints are only allowed under AND nodes: {}", why));
      }
      if (!n.point_constraints.empty()) {
        report(at(p, "point_constraints"), fmt::format("constraints are only allowed under AND nodes: {}", why));
      }
      return;
    }
    for (std::size_t c = 0; c < n.interval_constraints.size(); ++c) {
      const IntervalConstraint& ic = n.interval_constraints[c];
      const std::string cp = at(at(p, "constraints"), c);
      sibling(n, ic.first, at(cp, "first"));
      sibling(n, ic.second, at(cp, "second"));
      if (ic.first == ic.second) report(cp, fmt::format("a constraint relates two distinct siblings, found \"{}\" twice", ic.first));
      if (ic.relation.empty()) report(at(cp, "relation"), "the empty relation can never hold");
      if ((ic.relation.bits & ~temporal::allen::kUniversal.bits) != 0) report(at(cp, "relation"), "not an Allen relation set");
    }
    for (std::size_t c = 0; c < n.point_constraints.size(); ++c) {
      const PointConstraint& pc = n.point_constraints[c];
      const std::string cp = at(at(p, "point_constraints"), c);
      sibling(n, pc.node, at(cp, "node"));
      if (pc.milestone.has_value() == pc.time.has_value()) {
        report(cp, "a point constraint names exactly one of a milestone and an absolute time");
      }
      if (pc.milestone) {
        const auto it = milestone_.find(*pc.milestone);
        if (it == milestone_.end()) {
          report(at(cp, "milestone"), fmt::format("unknown milestone \"{}\"", *pc.milestone));
        } else if (static_cast<std::size_t>(it->second) != k) {
          report(at(cp, "milestone"), fmt::format("milestone \"{}\" belongs to node \"{}\", not to \"{}\"", *pc.milestone,
                                                  inst_.tree.nodes[static_cast<std::size_t>(it->second)].id, n.id));
        }
      }
      if (pc.time) finite(*pc.time, at(cp, "time"));
      if (pc.relation.empty()) report(at(cp, "relation"), "the empty relation can never hold");
      if ((pc.relation.bits & ~temporal::Relation::universal(temporal::kIntervalPoint).bits) != 0) {
        report(at(cp, "relation"), "not an interval-point relation set");
      }
    }
  }

  void sibling(const TaskNode& n, const std::string& id, const std::string& p) {
    if (node_.count(id) == 0) report(p, fmt::format("unknown node id \"{}\"", id));
    else if (!is_child(n, id)) {
      report(p, fmt::format("\"{}\" is not a child of \"{}\": constraints relate siblings under one AND node", id, n.id));
    }
  }

  /// The robots' own decompositions (eq. 1's c^dec); paths as the file lists
  /// them, under their robot.
  void decompositions() {
    std::unordered_map<std::string, std::size_t> listed;  // per robot id, so far
    for (const Decomposition& d : inst_.decompositions) {
      const auto robot = robot_.find(d.robot);
      if (robot == robot_.end()) {
        report("/robots", fmt::format("a decomposition of \"{}\" belongs to unknown robot \"{}\"", d.node, d.robot));
        continue;
      }
      const std::string p =
          at(at(at("/robots", static_cast<std::size_t>(robot->second)), "decompositions"), listed[d.robot]++);
      const auto node = node_.find(d.node);
      if (node == node_.end()) {
        report(at(p, "node"), fmt::format("unknown node id \"{}\"", d.node));
      } else if (inst_.tree.nodes[static_cast<std::size_t>(node->second)].kind == NodeKind::Leaf) {
        report(at(p, "node"), fmt::format("\"{}\" is a leaf: a robot decomposes only AND and OR nodes (a leaf is a "
                                          "basic action, bid on directly)", d.node));
      }
      if (d.leaves.empty()) report(at(p, "leaves"), "a decomposition needs at least one leaf");
      for (std::size_t l = 0; l < d.leaves.size(); ++l) {
        const std::string lp = at(at(p, "leaves"), l);
        finite(d.leaves[l].location.x, at(at(lp, "location"), std::size_t{0}));
        finite(d.leaves[l].location.y, at(at(lp, "location"), std::size_t{1}));
        positive(d.leaves[l].duration, at(lp, "duration"), "a decomposition leaf's duration");
      }
    }
  }

  void bids() {
    std::map<std::tuple<std::string, std::string, std::string>, std::size_t> seen;
    std::set<std::pair<std::string, std::string>> direct;
    for (const Bid& b : inst_.bids) {
      if (!b.indirect()) direct.insert({b.robot, b.node});
    }
    std::set<std::string> reserved;
    for (const Reserve& r : inst_.auction.reserves) reserved.insert(r.node);
    const auto auctioneer = robot_.find(inst_.auction.auctioneer);
    for (std::size_t k = 0; k < inst_.bids.size(); ++k) {
      const Bid& b = inst_.bids[k];
      const std::string p = at("/bids", k);
      const auto robot = robot_.find(b.robot);
      if (robot == robot_.end()) {
        report(at(p, "robot"), fmt::format("unknown robot id \"{}\"", b.robot));
      } else {
        if (b.robot == inst_.auction.auctioneer) {
          // Its own work is its reserve; it may still relay (eq. 2, a_ii = 1).
          if (!b.indirect()) {
            report(at(p, "robot"), fmt::format("the auctioneer \"{}\" does not bid directly: its own work is its reserve "
                                               "(it may bid indirectly, through an acquaintance)", b.robot));
          } else if (reserved.count(b.node) != 0) {
            report(p, fmt::format("the auctioneer \"{}\" keeps a reserve on \"{}\", so it may not also bid indirectly on it "
                                  "(eq. 2 is made only when the direct cost is infinite)", b.robot, b.node));
          }
        } else if (auctioneer != robot_.end()) {
          const Robot& r = inst_.robots[static_cast<std::size_t>(robot->second)];
          const Robot& a = inst_.robots[static_cast<std::size_t>(auctioneer->second)];
          if (r.subnetwork != a.subnetwork) {
            report(at(p, "robot"), fmt::format("robot \"{}\" is in sub-network \"{}\", not in the auction's \"{}\": it "
                                               "cannot hear the announcement (bid indirectly through a robot that can)",
                                               b.robot, r.subnetwork, a.subnetwork));
          }
        }
      }
      if (node_.count(b.node) == 0) report(at(p, "node"), fmt::format("unknown node id \"{}\"", b.node));
      non_negative(b.cost, at(p, "cost"), "a bid's cost");
      positive(b.duration, at(p, "duration"), "a bid's duration");
      non_negative(b.earliest_start, at(p, "earliest_start"), "a bid's earliest start");
      if (b.indirect()) {
        if (robot_.count(b.executor) == 0) report(at(p, "executor"), fmt::format("unknown robot id \"{}\"", b.executor));
        else if (b.executor == b.robot) report(at(p, "executor"), "a robot does not bid indirectly on its own behalf");
        if (direct.count({b.robot, b.node}) != 0) {
          report(p, fmt::format("robot \"{}\" bids directly on \"{}\", so it may not also bid indirectly (eq. 2 is made "
                                "only when the direct cost is infinite)", b.robot, b.node));
        }
      }
      const auto key = std::make_tuple(b.robot, b.node, b.executor);
      const auto [it, fresh] = seen.emplace(key, k);
      if (!fresh) {
        report(p, fmt::format("duplicate bid: /bids/{} is already robot \"{}\"{} on \"{}\"", it->second, b.robot,
                              b.indirect() ? " via \"" + b.executor + "\"" : std::string(), b.node));
      }
    }
  }

  void auction() {
    if (robot_.count(inst_.auction.auctioneer) == 0) {
      report("/auction/auctioneer", fmt::format("unknown robot id \"{}\"", inst_.auction.auctioneer));
    }
    std::map<std::string, std::size_t> seen;
    for (std::size_t k = 0; k < inst_.auction.reserves.size(); ++k) {
      const Reserve& r = inst_.auction.reserves[k];
      const std::string p = at("/auction/reserve", k);
      const auto node = node_.find(r.node);
      if (node == node_.end()) {
        report(at(p, "node"), fmt::format("unknown node id \"{}\"", r.node));
      } else if (inst_.tree.nodes[static_cast<std::size_t>(node->second)].kind != NodeKind::Leaf) {
        report(at(p, "node"), fmt::format("\"{}\" is not a leaf: the auctioneer keeps only leaves at reserve", r.node));
      }
      if (const auto [it, fresh] = seen.emplace(r.node, k); !fresh) {
        report(at(p, "node"), fmt::format("a second reserve for \"{}\" (first at /auction/reserve/{})", r.node, it->second));
      }
      non_negative(r.cost, at(p, "cost"), "a reserve cost");
      positive(r.duration, at(p, "duration"), "a reserve duration");
      non_negative(r.earliest_start, at(p, "earliest_start"), "a reserve's earliest start");
    }
  }

  /// Every total an allocation can report must be a number: the bid costs
  /// and reserve costs, summed in file order (bids, then reserves), stay
  /// finite. Reported at the first cost where the running sum overflows.
  void cost_sum() {
    double sum = 0.0;
    auto add = [&](double cost, const std::string& path) {
      if (!std::isfinite(cost)) return true;  // reported on its own
      sum += cost;
      if (std::isfinite(sum)) return true;
      report(path, fmt::format("the bid and reserve costs summed up to here exceed the largest number ({:g}): every "
                               "total cost must be finite",
                               std::numeric_limits<double>::max()));
      return false;
    };
    for (std::size_t k = 0; k < inst_.bids.size(); ++k) {
      if (!add(inst_.bids[k].cost, at(at("/bids", k), "cost"))) return;
    }
    for (std::size_t k = 0; k < inst_.auction.reserves.size(); ++k) {
      if (!add(inst_.auction.reserves[k].cost, at(at("/auction/reserve", k), "cost"))) return;
    }
  }

  const Instance& inst_;
  std::vector<Problem> problems_;
  std::unordered_map<std::string, int> type_, subnetwork_, robot_, node_, milestone_;
};

}  // namespace

std::string Problem::describe() const { return (path.empty() ? std::string("/") : path) + ": " + message; }

std::vector<Problem> validate(const Instance& instance) { return Validator(instance).run(); }

}  // namespace coba::model
