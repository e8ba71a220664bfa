#include "coba/proofs/clearing_checker.hpp"

#include "coba/io/input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/validate.hpp"
#include "coba/proofs/endpoint_algebra.hpp"
#include "coba/verify/check.hpp"

namespace coba::proofs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// More node lines than this make the certificate unreadable (keeps memory bounded).
constexpr std::uint64_t kMaxTreeNodes = 50'000'000;

std::size_t at(int i) { return static_cast<std::size_t>(i); }
std::size_t at(std::int64_t i) { return static_cast<std::size_t>(i); }
std::string num(double x) { return fmt::format("{}", x); }

// ============================================================================
// Reading
// ============================================================================

// A syntax error: the stream cannot be read as a certificate.
struct SyntaxError {
  std::uint64_t line;
  std::string what;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The meaningful lines of a stream: blank lines and lines starting with `%` are skipped.
class Lines {
 public:
  explicit Lines(std::istream& in) : in_(in) {}

  /// Advances to the next meaningful line; false at the end of the stream.
  bool next() {
    while (std::getline(in_, text_)) {
      ++line_;
      tokens_.clear();
      std::size_t k = 0;
      while (k < text_.size()) {
        while (k < text_.size() && is_space(text_[k])) ++k;
        const std::size_t begin = k;
        while (k < text_.size() && !is_space(text_[k])) ++k;
        if (k > begin) tokens_.emplace_back(text_.data() + begin, k - begin);
      }
      if (tokens_.empty() || tokens_.front().front() == '%') continue;
      return true;
    }
    if (in_.bad()) throw SyntaxError{line_, "read error"};
    tokens_.clear();
    return false;
  }

  [[nodiscard]] const std::vector<std::string_view>& tokens() const { return tokens_; }
  [[nodiscard]] std::string_view token(std::size_t k) const { return tokens_[k]; }
  [[nodiscard]] std::size_t size() const { return tokens_.size(); }
  [[nodiscard]] std::uint64_t line() const { return line_; }
  /// The rest of the line after the first token (for `instance <name>`).
  [[nodiscard]] std::string rest() const {
    const std::size_t start = static_cast<std::size_t>(tokens_.front().data() - text_.data()) + tokens_.front().size();
    std::string out = text_.substr(start);
    while (!out.empty() && is_space(out.front())) out.erase(out.begin());
    while (!out.empty() && is_space(out.back())) out.pop_back();
    return out;
  }
  [[noreturn]] void error(std::string what) const { throw SyntaxError{line_, std::move(what)}; }

 private:
  std::istream& in_;
  std::string text_;
  std::vector<std::string_view> tokens_;
  std::uint64_t line_ = 0;
};

/// A number: decimal or `inf`/`-inf`; never NaN.
std::optional<double> parse_number(std::string_view s) {
  if (s == "inf" || s == "+inf" || s == "infinity") return kInf;
  if (s == "-inf" || s == "-infinity") return -kInf;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || std::isnan(v)) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> parse_id(std::string_view s) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// ============================================================================
// The instance, as this checker sees it (its own tables, its own bid rules)
// ============================================================================

enum class Kind : std::uint8_t { And, Or, Leaf };

/// Invariants: indices valid; bids_on[v] lists indices into instance.bids on node v;
/// reserve_of[v] indexes instance.auction.reserves or is -1; postorder lists every node,
/// children before parents.
struct Tables {
  const model::Instance& in;
  std::unordered_map<std::string, int> node_of, robot_of;
  std::vector<Kind> kind;
  std::vector<int> parent;
  std::vector<std::vector<int>> children;
  std::vector<std::vector<int>> bids_on;
  std::vector<int> reserve_of;
  std::vector<int> postorder;
  int root = -1;
  int auctioneer = -1;
  // Per bid: its robots (executor -1 for a direct bid) and, when unusable, why.
  std::vector<int> bid_robot, bid_executor;
  std::vector<std::string> unusable_why;  ///< empty: usable

  explicit Tables(const model::Instance& instance) : in(instance) {
    const auto& nodes = in.tree.nodes;
    for (std::size_t k = 0; k < nodes.size(); ++k) node_of.emplace(nodes[k].id, static_cast<int>(k));
    for (std::size_t k = 0; k < in.robots.size(); ++k) robot_of.emplace(in.robots[k].id, static_cast<int>(k));
    kind.resize(nodes.size());
    parent.assign(nodes.size(), -1);
    children.resize(nodes.size());
    bids_on.resize(nodes.size());
    reserve_of.assign(nodes.size(), -1);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      kind[k] = nodes[k].kind == model::NodeKind::And ? Kind::And
                : nodes[k].kind == model::NodeKind::Or ? Kind::Or
                                                        : Kind::Leaf;
      for (const std::string& c : nodes[k].children) {
        const int child = node_of.at(c);
        children[k].push_back(child);
        parent[at(child)] = static_cast<int>(k);
      }
    }
    root = node_of.at(in.tree.root);
    auctioneer = robot_of.at(in.auction.auctioneer);
    // Post-order, iteratively: every child before its parent.
    std::vector<std::pair<int, std::size_t>> stack{{root, 0}};
    while (!stack.empty()) {
      auto& [v, k] = stack.back();
      if (k < children[at(v)].size()) {
        const int c = children[at(v)][k++];
        stack.emplace_back(c, 0);
      } else {
        postorder.push_back(v);
        stack.pop_back();
      }
    }
    // A reserve on a leaf the auctioneer's type does not list is no option.
    const std::string& auctioneer_type = in.robots[at(auctioneer)].type;
    for (std::size_t k = 0; k < in.auction.reserves.size(); ++k) {
      const int leaf = node_of.at(in.auction.reserves[k].node);
      const auto& capable = nodes[at(leaf)].capable_types;
      if (std::find(capable.begin(), capable.end(), auctioneer_type) != capable.end()) reserve_of[at(leaf)] = static_cast<int>(k);
    }
    const std::string& auction_subnetwork = in.robots[at(auctioneer)].subnetwork;
    for (std::size_t k = 0; k < in.bids.size(); ++k) {
      const model::Bid& b = in.bids[k];
      const int v = node_of.at(b.node);
      bids_on[at(v)].push_back(static_cast<int>(k));
      bid_robot.push_back(robot_of.at(b.robot));
      bid_executor.push_back(b.executor.empty() ? -1 : robot_of.at(b.executor));
    }
    unusable_why.resize(in.bids.size());
    for (std::size_t k = 0; k < in.bids.size(); ++k) {
      const model::Bid& b = in.bids[k];
      const int v = node_of.at(b.node);
      const int executor = bid_executor[k];
      // SPEC §3: an indirect bid whose executor is in the auction's sub-network and bid
      // directly on the same node is dropped.
      if (executor >= 0 && in.robots[at(executor)].subnetwork == auction_subnetwork) {
        for (const int o : bids_on[at(v)]) {
          if (bid_robot[at(o)] == executor && bid_executor[at(o)] < 0) {
            unusable_why[k] = fmt::format("the indirect bid of {} on {} for {} is dropped (SPEC §3): {} is in the "
                                          "auction's sub-network {} and bid directly on {}",
                                          b.robot, b.node, b.executor, b.executor, auction_subnetwork, b.node);
          }
        }
      }
      // Eq. 2 divides by a_rs²: no indirect bid stands on an acquaintance of degree 0.
      if (unusable_why[k].empty() && executor >= 0 && !(in.acquaintance(bid_robot[k], executor) > 0.0)) {
        unusable_why[k] = fmt::format("the indirect bid of {} on {} for {} stands on acquaintance degree {} of {} "
                                      "for {} (eq. 2 divides by its square)",
                                      b.robot, b.node, b.executor, num(in.acquaintance(bid_robot[k], executor)),
                                      b.robot, b.executor);
      }
      // A leaf needs an executing robot of a capable type.
      if (unusable_why[k].empty() && kind[at(v)] == Kind::Leaf) {
        const model::Robot& exec = in.robots[at(executor >= 0 ? executor : bid_robot[k])];
        const auto& capable = nodes[at(v)].capable_types;
        if (std::find(capable.begin(), capable.end(), exec.type) == capable.end()) {
          unusable_why[k] = fmt::format("{} executing leaf {} is of type {}, which {} does not list", exec.id, b.node,
                                        exec.type, b.node);
        }
      }
    }
  }

  [[nodiscard]] const std::string& node_id(int v) const { return in.tree.nodes[at(v)].id; }
  [[nodiscard]] const std::string& robot_id(int r) const { return in.robots[at(r)].id; }
  [[nodiscard]] double reserve_cost(int v) const { return in.auction.reserves[at(reserve_of[at(v)])].cost; }
  /// The bid of `robot` (direct when executor < 0, else on behalf of executor) on v, or -1.
  [[nodiscard]] int find_bid(int v, int robot, int executor) const {
    for (const int b : bids_on[at(v)]) {
      if (bid_robot[at(b)] == robot && bid_executor[at(b)] == executor) return b;
    }
    return -1;
  }
};

// ============================================================================
// Endpoint meaning of the basic relations, derived from endpoint_algebra's semantics
// ============================================================================

/// For each Allen basic relation of X to Y, how x⁻ compares with y⁻, x⁻ with y⁺, x⁺ with
/// y⁻ and x⁺ with y⁺ (-1 <, 0 =, +1 >); for each interval-point basic relation of X to p,
/// how x⁻ and x⁺ compare with p. Invariant when consistent: each basic relation is
/// realised and by one sign vector only (so it *is* that conjunction of comparisons).
struct EndpointOrders {
  std::array<std::array<int, 4>, 13> allen{};
  std::array<std::array<int, 2>, 5> point{};
  bool consistent = true;
};

int sign(std::int64_t a, std::int64_t b) { return a < b ? -1 : a > b ? 1 : 0; }

const EndpointOrders& endpoint_orders() {
  static const EndpointOrders orders = [] {
    EndpointOrders o;
    std::array<bool, 13> seen_allen{};
    std::array<bool, 5> seen_point{};
    for (std::int64_t a = 0; a <= 4; ++a) {
      for (std::int64_t b = a + 1; b <= 4; ++b) {
        for (std::int64_t c = 0; c <= 4; ++c) {
          for (std::int64_t d = c + 1; d <= 4; ++d) {
            const int r = basic_of(Sort::interval, {a, b}, Sort::interval, {c, d});
            if (r < 0 || r >= 13) {
              o.consistent = false;
              continue;
            }
            const std::array<int, 4> s{sign(a, c), sign(a, d), sign(b, c), sign(b, d)};
            if (seen_allen[at(r)] && o.allen[at(r)] != s) o.consistent = false;
            seen_allen[at(r)] = true;
            o.allen[at(r)] = s;
          }
        }
        for (std::int64_t p = 0; p <= 4; ++p) {
          const int r = basic_of(Sort::interval, {a, b}, Sort::point, {p, p});
          if (r < 0 || r >= 5) {
            o.consistent = false;
            continue;
          }
          const std::array<int, 2> s{sign(a, p), sign(b, p)};
          if (seen_point[at(r)] && o.point[at(r)] != s) o.consistent = false;
          seen_point[at(r)] = true;
          o.point[at(r)] = s;
        }
      }
    }
    for (const bool s : seen_allen) o.consistent = o.consistent && s;
    for (const bool s : seen_point) o.consistent = o.consistent && s;
    return o;
  }();
  return orders;
}

// ============================================================================
// Difference constraints, decided by Bellman-Ford
// ============================================================================

/// x_to − x_from ≤ w, or < w when strict.
struct Edge {
  int from = 0;
  int to = 0;
  double w = 0.0;
  bool strict = false;
};

enum class Verdict { Feasible, Infeasible, Unknown };

/// A system of difference constraints over variables 0..vars-1 with tolerance tau: it is
/// infeasible when some cycle weighs less than −tau, or at most +tau and passes a strict
/// constraint. Invariant: every edge's variables are < vars.
class DifferenceSystem {
 public:
  DifferenceSystem(int vars, double tau) : vars_(vars), tau_(tau) {}

  [[nodiscard]] int vars() const { return vars_; }
  [[nodiscard]] std::size_t size() const { return edges_.size(); }
  void truncate(std::size_t n) { edges_.resize(n); }
  void add(const Edge& e) { edges_.push_back(e); }

  /// (x_a + oa) ≤ (x_b + ob), or < when strict.
  static Edge less(int a, double oa, int b, double ob, bool strict) { return {b, a, ob - oa, strict}; }

  /// Bellman-Ford from a virtual source at distance 0 to every variable, on weights
  /// (w, number of strict edges) compared lexicographically — a strict edge weighs w
  /// minus an infinitesimal. Feasible: no edge relaxes any more, and `potential` (if
  /// given) is a solution of the non-strict relaxation (within tau per constraint).
  /// Infeasible: a cycle of the predecessor graph was found and weighed, and it breaks
  /// the rule above. Unknown: still relaxing, but the cycle found does not (tolerance
  /// effects); the caller must not count that as a proof of infeasibility.
  Verdict solve(std::vector<double>* potential = nullptr) const {
    const std::size_t n = at(vars_);
    std::vector<double> w(n, 0.0);
    std::vector<std::int64_t> k(n, 0);
    std::vector<int> pred(n, -1);
    int changed = -1;
    for (std::size_t round = 0; round <= n; ++round) {
      changed = -1;
      for (std::size_t e = 0; e < edges_.size(); ++e) {
        const Edge& ed = edges_[e];
        const double cw = w[at(ed.from)] + ed.w;
        const std::int64_t ck = k[at(ed.from)] + (ed.strict ? 1 : 0);
        double& tw = w[at(ed.to)];
        if (cw < tw - tau_ || (cw <= tw + tau_ && ck > k[at(ed.to)])) {
          tw = cw;
          k[at(ed.to)] = ck;
          pred[at(ed.to)] = static_cast<int>(e);
          changed = ed.to;
        }
      }
      if (changed < 0) {
        if (potential != nullptr) *potential = std::move(w);
        return Verdict::Feasible;
      }
    }
    // Walk back n steps from the last relaxed variable: that lands on a cycle.
    int x = changed;
    for (std::size_t step = 0; step < n; ++step) {
      if (pred[at(x)] < 0) return Verdict::Unknown;
      x = edges_[at(pred[at(x)])].from;
    }
    double weight = 0.0;
    int strict = 0;
    int y = x;
    for (std::size_t step = 0; step <= n; ++step) {
      if (pred[at(y)] < 0) return Verdict::Unknown;
      const Edge& ed = edges_[at(pred[at(y)])];
      weight += ed.w;
      strict += ed.strict ? 1 : 0;
      y = ed.from;
      if (y == x) {
        const bool bad = weight < -tau_ || (weight <= tau_ && strict > 0);
        return bad ? Verdict::Infeasible : Verdict::Unknown;
      }
    }
    return Verdict::Unknown;
  }

 private:
  int vars_;
  double tau_;
  std::vector<Edge> edges_;
};

// ============================================================================
// The state along a path of the search tree
// ============================================================================

/// One award on the path: `bid` indexes instance.bids, or -1 for the reserve of leaf node.
struct PathAward {
  int node = 0;
  int bid = -1;
  std::uint64_t line = 0;
};

/// Invariants: open_count == number of set flags of open; used_by[r] is the certificate
/// line of the award using robot r (0: free); expanded[v] for AND nodes expanded on the
/// path; chosen[v] the child chosen for OR node v on the path, or -1.
struct PathState {
  std::vector<char> open;
  int open_count = 0;
  std::vector<std::uint64_t> used_by;
  std::vector<PathAward> awards;
  std::vector<char> expanded;
  std::vector<int> chosen;
};

// ============================================================================
// The schedule question of a complete covering: is there any schedule?
// ============================================================================

class ScheduleCheck {
 public:
  ScheduleCheck(const Tables& t, const PathState& s, double tau) : t_(t), s_(s), tau_(tau) {}

  struct Result {
    bool schedule_exists = true;  ///< false only with every scenario refuted
    bool undecided = false;       ///< some scenario could be neither refuted nor solved
    std::string witness;          ///< a schedule, when one exists
    std::uint64_t systems = 0;
  };

  Result run() {
    build();
    Result r;
    if (malformed_) {
      r.undecided = true;
      r.witness = "the awards do not form a cut";
      return r;
    }
    DifferenceSystem sys(vars_, tau_);
    for (const Edge& e : base_) sys.add(e);
    // Fewest alternatives first: small choices prune the enumeration early.
    std::stable_sort(choices_.begin(), choices_.end(),
                     [](const Choice& a, const Choice& b) { return a.alternatives.size() < b.alternatives.size(); });
    picked_.assign(choices_.size(), 0);
    r.schedule_exists = search(sys, 0, r);
    return r;
  }

 private:
  struct Alternative {
    std::vector<Edge> edges;
    std::string text;
  };
  struct Choice {
    std::vector<Alternative> alternatives;
  };
  /// The interval variables of a node on or above the cut (an OR node shares its chosen child's).
  struct Span {
    int start = -1;
    int end = -1;
  };

  const Tables& t_;
  const PathState& s_;
  double tau_;
  int vars_ = 1;  // variable 0 is the time origin
  std::vector<Span> span_;
  std::vector<int> award_of_;  // per node: index into s_.awards, or -1
  std::vector<Edge> base_;
  std::vector<Choice> choices_;
  std::vector<std::size_t> picked_;
  bool malformed_ = false;

  static constexpr int kZero = 0;

  void le(int a, double oa, int b, double ob, bool strict, std::vector<Edge>& out) const {
    out.push_back(DifferenceSystem::less(a, oa, b, ob, strict));
  }
  void eq(int a, double oa, int b, double ob, std::vector<Edge>& out) const {
    le(a, oa, b, ob, false, out);
    le(b, ob, a, oa, false, out);
  }
  /// (a + oa) compared with (b + ob) as `sgn` says: -1 <, 0 =, +1 >.
  void compare(int a, double oa, int sgn, int b, double ob, std::vector<Edge>& out) const {
    if (sgn < 0) le(a, oa, b, ob, true, out);
    else if (sgn > 0) le(b, ob, a, oa, true, out);
    else eq(a, oa, b, ob, out);
  }

  void build() {
    const std::size_t n = t_.in.tree.nodes.size();
    span_.assign(n, {});
    award_of_.assign(n, -1);
    for (std::size_t k = 0; k < s_.awards.size(); ++k) award_of_[at(s_.awards[k].node)] = static_cast<int>(k);
    // Nodes on or above the cut, top-down; spans of OR nodes are resolved bottom-up.
    std::vector<int> order;
    std::vector<int> stack{t_.root};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      order.push_back(v);
      if (award_of_[at(v)] >= 0) continue;
      if (t_.kind[at(v)] == Kind::And && s_.expanded[at(v)] != 0) {
        for (const int c : t_.children[at(v)]) stack.push_back(c);
      } else if (t_.kind[at(v)] == Kind::Or && s_.chosen[at(v)] >= 0) {
        stack.push_back(s_.chosen[at(v)]);
      }
      // Anything else cannot happen on a complete path (every path decision is an option).
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const int v = *it;
      if (award_of_[at(v)] >= 0 || (t_.kind[at(v)] == Kind::And && s_.expanded[at(v)] != 0)) {
        span_[at(v)] = {vars_, vars_ + 1};
        vars_ += 2;
      } else if (t_.kind[at(v)] == Kind::Or && s_.chosen[at(v)] >= 0) {
        span_[at(v)] = span_[at(s_.chosen[at(v)])];
      }
    }
    for (const int v : order) {
      const Span sp = span_[at(v)];
      if (sp.start < 0) {
        malformed_ = true;  // cannot happen on a complete path: every decision on it is an option
        return;
      }
      const model::TaskNode& tn = t_.in.tree.nodes[at(v)];
      // Windows of every node on or above the cut.
      if (tn.window.release) le(kZero, *tn.window.release, sp.start, 0.0, false, base_);
      if (tn.window.deadline) le(sp.end, 0.0, kZero, *tn.window.deadline, false, base_);
      if (const int k = award_of_[at(v)]; k >= 0) {
        award_constraints(s_.awards[at(k)], sp);
      } else if (t_.kind[at(v)] == Kind::And) {
        and_constraints(v, sp);
      }
    }
    reserve_choices();
  }

  void award_constraints(const PathAward& a, Span sp) {
    double duration = 0.0, earliest = 0.0;
    if (a.bid >= 0) {
      const model::Bid& b = t_.in.bids[at(a.bid)];
      duration = b.duration;
      earliest = b.earliest_start;
    } else {
      const model::Reserve& r = t_.in.auction.reserves[at(t_.reserve_of[at(a.node)])];
      duration = r.duration;
      earliest = r.earliest_start;
    }
    eq(sp.end, 0.0, sp.start, duration, base_);
    le(kZero, earliest, sp.start, 0.0, false, base_);
  }

  void and_constraints(int v, Span sp) {
    const model::TaskNode& tn = t_.in.tree.nodes[at(v)];
    const std::string& name = tn.id;
    // The hull: within every child, and starting with one child and ending with one.
    Choice starts, ends;
    for (const int c : t_.children[at(v)]) {
      const Span cs = span_[at(c)];
      le(sp.start, 0.0, cs.start, 0.0, false, base_);
      le(cs.end, 0.0, sp.end, 0.0, false, base_);
      Alternative s, e;
      le(cs.start, 0.0, sp.start, 0.0, false, s.edges);
      s.text = fmt::format("{} starts with {}", name, t_.node_id(c));
      le(sp.end, 0.0, cs.end, 0.0, false, e.edges);
      e.text = fmt::format("{} ends with {}", name, t_.node_id(c));
      starts.alternatives.push_back(std::move(s));
      ends.alternatives.push_back(std::move(e));
    }
    choices_.push_back(std::move(starts));
    choices_.push_back(std::move(ends));
    const EndpointOrders& eo = endpoint_orders();
    // Allen constraints between siblings: one basic relation each.
    for (const model::IntervalConstraint& c : tn.interval_constraints) {
      const Span x = span_[at(t_.node_of.at(c.first))];
      const Span y = span_[at(t_.node_of.at(c.second))];
      Choice choice;
      for (int b = 0; b < 13; ++b) {
        if (!c.relation.has(b)) continue;
        Alternative alt;
        const auto& sg = eo.allen[at(b)];
        compare(x.start, 0.0, sg[0], y.start, 0.0, alt.edges);
        compare(x.start, 0.0, sg[1], y.end, 0.0, alt.edges);
        compare(x.end, 0.0, sg[2], y.start, 0.0, alt.edges);
        compare(x.end, 0.0, sg[3], y.end, 0.0, alt.edges);
        alt.text = fmt::format("{} {} {}", c.first, basic_names(Sort::interval, Sort::interval)[at(b)], c.second);
        choice.alternatives.push_back(std::move(alt));
      }
      choices_.push_back(std::move(choice));
    }
    // Milestones: within the node's interval; fixed ones at their time.
    std::vector<int> milestone_var(tn.milestones.size(), -1);
    for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
      const int var = vars_++;
      milestone_var[m] = var;
      le(sp.start, 0.0, var, 0.0, false, base_);
      le(var, 0.0, sp.end, 0.0, false, base_);
      if (tn.milestones[m].at) eq(var, 0.0, kZero, *tn.milestones[m].at, base_);
    }
    // Interval-point constraints: one basic relation each.
    for (const model::PointConstraint& c : tn.point_constraints) {
      const Span x = span_[at(t_.node_of.at(c.node))];
      int pvar = kZero;
      double poff = c.time.value_or(0.0);
      std::string pname = num(poff);
      if (c.milestone) {
        for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
          if (tn.milestones[m].id == *c.milestone) pvar = milestone_var[m];
        }
        poff = 0.0;
        pname = *c.milestone;
      }
      Choice choice;
      for (int b = 0; b < 5; ++b) {
        if (!c.relation.has(b)) continue;
        Alternative alt;
        const auto& sg = eo.point[at(b)];
        compare(x.start, 0.0, sg[0], pvar, poff, alt.edges);
        compare(x.end, 0.0, sg[1], pvar, poff, alt.edges);
        alt.text = fmt::format("{} {} {}", c.node, basic_names(Sort::interval, Sort::point)[at(b)], pname);
        choice.alternatives.push_back(std::move(alt));
      }
      choices_.push_back(std::move(choice));
    }
  }

  /// The auctioneer keeps its reserve leaves one after another, the travel time apart.
  void reserve_choices() {
    const model::Robot& auctioneer = t_.in.robots[at(t_.auctioneer)];
    std::vector<int> reserves;
    for (std::size_t k = 0; k < s_.awards.size(); ++k) {
      if (s_.awards[k].bid < 0) reserves.push_back(static_cast<int>(k));
    }
    for (std::size_t i = 0; i < reserves.size(); ++i) {
      for (std::size_t j = i + 1; j < reserves.size(); ++j) {
        const int a = s_.awards[at(reserves[i])].node;
        const int b = s_.awards[at(reserves[j])].node;
        const model::Point2 la = t_.in.tree.nodes[at(a)].location;
        const model::Point2 lb = t_.in.tree.nodes[at(b)].location;
        const double travel = std::hypot(la.x - lb.x, la.y - lb.y) / auctioneer.speed;
        Choice choice;
        Alternative ab, ba;
        le(span_[at(a)].end, travel, span_[at(b)].start, 0.0, false, ab.edges);
        ab.text = fmt::format("reserve {} before {}", t_.node_id(a), t_.node_id(b));
        le(span_[at(b)].end, travel, span_[at(a)].start, 0.0, false, ba.edges);
        ba.text = fmt::format("reserve {} before {}", t_.node_id(b), t_.node_id(a));
        choice.alternatives.push_back(std::move(ab));
        choice.alternatives.push_back(std::move(ba));
        choices_.push_back(std::move(choice));
      }
    }
  }

  /// True when some completion of the scenario chosen so far has a schedule (or cannot be
  /// refuted); the systems of every partial scenario are solved, so a refuted one prunes
  /// all its completions (adding constraints never restores feasibility).
  bool search(DifferenceSystem& sys, std::size_t level, Result& r) {
    ++r.systems;
    std::vector<double> potential;
    const Verdict v = sys.solve(&potential);
    if (v == Verdict::Infeasible) return false;
    if (level == choices_.size()) {
      if (v == Verdict::Unknown) {
        r.undecided = true;
        r.witness = "a scenario that Bellman-Ford could neither refute nor solve: " + scenario_text();
      } else {
        r.witness = witness_text(potential);
      }
      return true;
    }
    const std::size_t mark = sys.size();
    for (std::size_t a = 0; a < choices_[level].alternatives.size(); ++a) {
      picked_[level] = a;
      for (const Edge& e : choices_[level].alternatives[a].edges) sys.add(e);
      if (search(sys, level + 1, r)) return true;
      sys.truncate(mark);
    }
    return false;
  }

  [[nodiscard]] std::string scenario_text() const {
    std::string out;
    for (std::size_t l = 0; l < choices_.size(); ++l) {
      const std::string& text = choices_[l].alternatives[picked_[l]].text;
      if (text.empty()) continue;
      out += (out.empty() ? "" : ", ") + text;
    }
    return out.empty() ? std::string("no choices") : out;
  }

  [[nodiscard]] std::string witness_text(const std::vector<double>& x) const {
    std::string starts;
    for (const PathAward& a : s_.awards) {
      const Span sp = span_[at(a.node)];
      starts += fmt::format("{}{} [{}, {}]", starts.empty() ? "" : ", ", t_.node_id(a.node),
                            num(x[at(sp.start)] - x[kZero]), num(x[at(sp.end)] - x[kZero]));
    }
    return fmt::format("{} (scenario: {})", starts, scenario_text());
  }
};

// ============================================================================
// The certificate
// ============================================================================

enum class DecisionKind : std::uint8_t { Root, Award, Reserve, Expand, Choose };
enum class Closure : std::uint8_t { None, Branch, Bound, Conflict, Complete };

/// A search node as read. Invariants: parent < own index (parents are defined first),
/// -1 only for the root (index 0); decision ids are instance indices (robot, executor -1
/// when absent; child for Choose); children linked first_child → next_sibling in file order.
struct TreeNode {
  std::uint64_t id = 0;
  std::int64_t parent = -1;
  std::uint64_t line = 0;
  DecisionKind kind = DecisionKind::Root;
  int node = -1;
  int robot = -1;
  int executor = -1;
  int child = -1;
  Closure closure = Closure::None;
  std::uint64_t closure_line = 0;
  int branch_on = -1;
  double value = 0.0;
  std::uint64_t needed = 0;     // for a conflict closure: robots the open nodes need
  std::uint64_t available = 0;  // and the free robots that could serve them
  bool feasible = false;
  std::int64_t first_child = -1;
  std::int64_t last_child = -1;
  std::int64_t next_sibling = -1;
};

const char* closure_name(Closure c) {
  switch (c) {
    case Closure::Branch: return "branch";
    case Closure::Bound: return "bound";
    case Closure::Conflict: return "conflict";
    case Closure::Complete: return "complete";
    case Closure::None: break;
  }
  return "nothing";
}

/// A semantic failure: the certificate is readable but wrong.
struct Failure {
  std::uint64_t line;
  std::string what;
};

class Checker {
 public:
  /// The largest certificate tolerance accepted, relative to max(1, |claim|).
  static constexpr double kMaxRelativeTolerance = 1e-4;

  Checker(const model::Instance& instance, double epsilon, ClearingCheckReport& report)
      : t_(instance), eps_(epsilon), report_(report) {}

  /// Reads the whole stream (syntax errors throw SyntaxError; semantic problems found
  /// while reading are kept as the first failure), then checks the semantics.
  void run(std::istream& in) {
    read(in);
    if (!failure_) check_structure();
    if (!failure_ && claim_optimal_) check_incumbent();
    if (!failure_) check_tree();
    if (failure_) {
      report_.valid = false;
      report_.failure_line = failure_->line;
      report_.failure = fmt::format("line {}: {}", failure_->line, failure_->what);
    } else {
      report_.valid = true;
    }
  }

 private:
  Tables t_;
  double eps_;
  ClearingCheckReport& report_;
  std::optional<Failure> failure_;
  bool claim_optimal_ = false;
  double claimed_ = kInf;
  double tol_ = 0.0;
  std::uint64_t claim_line_ = 0;
  std::uint64_t incumbent_line_ = 0;
  model::Allocation incumbent_;
  std::vector<std::uint64_t> award_lines_;
  std::vector<TreeNode> nodes_;
  std::unordered_map<std::uint64_t, std::int64_t> index_of_;

  void fail(std::uint64_t line, std::string what) {
    if (!failure_) failure_ = Failure{line, std::move(what)};
  }

  // --- reading ------------------------------------------------------------

  static double number(const Lines& l, std::size_t k, const char* what) {
    const std::optional<double> v = parse_number(l.token(k));
    if (!v) l.error(fmt::format("expected {}, found \"{}\"", what, l.token(k)));
    return *v;
  }

  static void arity(const Lines& l, std::initializer_list<std::size_t> allowed, const char* form) {
    if (std::find(allowed.begin(), allowed.end(), l.size()) == allowed.end()) l.error(fmt::format("expected `{}`", form));
  }

  static bool next(Lines& l, const char* expected) {
    if (!l.next()) throw SyntaxError{l.line() + 1, fmt::format("the certificate ends; expected {}", expected)};
    return true;
  }

  void read(std::istream& in) {
    Lines l(in);
    if (!l.next()) throw SyntaxError{1, "empty: expected `coba-clearing-certificate 1`"};
    if (l.size() != 2 || l.token(0) != "coba-clearing-certificate" || l.token(1) != "1") {
      l.error("expected `coba-clearing-certificate 1`");
    }
    next(l, "`claim`");
    if (l.token(0) == "instance") next(l, "`claim`");  // informational: the instance's name
    if (l.token(0) != "claim") l.error("expected `claim optimal <cost>` or `claim unallocatable`");
    claim_line_ = l.line();
    if (l.size() == 3 && l.token(1) == "optimal") {
      claim_optimal_ = true;
      claimed_ = number(l, 2, "a cost");
      report_.claim = "optimal";
      report_.cost = claimed_;
      if (!std::isfinite(claimed_)) fail(l.line(), fmt::format("claim optimal {}: an optimum is a finite cost", num(claimed_)));
    } else if (l.size() == 2 && l.token(1) == "unallocatable") {
      report_.claim = "unallocatable";
    } else {
      l.error("expected `claim optimal <cost>` or `claim unallocatable`");
    }
    next(l, "`tolerance <tol>`");
    if (l.token(0) != "tolerance" || l.size() != 2) l.error("expected `tolerance <tol>`");
    tol_ = number(l, 1, "a tolerance");
    report_.tolerance = tol_;
    if (!std::isfinite(tol_) || tol_ < 0) {
      fail(l.line(), fmt::format("tolerance {}: expected a finite number >= 0", num(tol_)));
    } else if (const double cap = kMaxRelativeTolerance * std::max(1.0, claim_optimal_ ? std::abs(claimed_) : 0.0);
               tol_ > cap) {
      // Every bound is compared with the claim less the tolerance: a large one
      // would let a bound below the optimum pass.
      fail(l.line(), fmt::format("tolerance {}: at most {} is accepted here ({} relative to the claim)", num(tol_),
                                 num(cap), num(kMaxRelativeTolerance)));
    }
    next(l, "`tree`");
    if (l.token(0) == "incumbent") {
      if (!claim_optimal_) l.error("an incumbent only comes with `claim optimal`");
      if (l.size() != 1) l.error("expected `incumbent`");
      incumbent_line_ = l.line();
      read_incumbent(l);
      next(l, "`tree`");
    } else if (claim_optimal_) {
      l.error("expected `incumbent`: `claim optimal` needs the incumbent");
    }
    if (l.token(0) != "tree" || l.size() != 1) l.error("expected `tree`");
    read_tree(l);
    if (l.next()) l.error("nothing may follow `end`");
  }

  void read_incumbent(Lines& l) {
    for (;;) {
      next(l, "`end-incumbent`");
      const std::string_view head = l.token(0);
      if (head == "end-incumbent") {
        if (l.size() != 1) l.error("expected `end-incumbent`");
        return;
      }
      if (head == "milestone") {
        arity(l, {3}, "milestone <id> <time>");
        incumbent_.milestones[std::string(l.token(1))] = number(l, 2, "a time");
        continue;
      }
      if (head != "award") l.error("expected `award`, `milestone` or `end-incumbent`");
      if (l.size() < 2) l.error("expected `award <node> ...`");
      model::Award a;
      a.node = std::string(l.token(1));
      if (l.size() == 6 && l.token(2) == "robot" && l.token(4) == "start") {
        a.winner = model::WinnerKind::Direct;
        a.robot = std::string(l.token(3));
        a.start = number(l, 5, "a start time");
      } else if (l.size() == 8 && l.token(2) == "robot" && l.token(4) == "executor" && l.token(6) == "start") {
        a.winner = model::WinnerKind::Indirect;
        a.robot = std::string(l.token(3));
        a.executor = std::string(l.token(5));
        a.start = number(l, 7, "a start time");
      } else if (l.size() == 5 && l.token(2) == "reserve" && l.token(3) == "start") {
        a.winner = model::WinnerKind::Reserve;
        a.start = number(l, 4, "a start time");
      } else {
        l.error("expected `award <node> robot <r> start <t>`, `award <node> robot <r> executor <s> start <t>` or "
                "`award <node> reserve start <t>`");
      }
      incumbent_.awards.push_back(std::move(a));
      award_lines_.push_back(l.line());
    }
  }

  int node_ref(const Lines& l, std::size_t k) {
    const std::string id(l.token(k));
    const auto it = t_.node_of.find(id);
    if (it == t_.node_of.end()) {
      fail(l.line(), fmt::format("unknown node \"{}\": the instance has no such node", id));
      return -1;
    }
    return it->second;
  }

  int robot_ref(const Lines& l, std::size_t k) {
    const std::string id(l.token(k));
    const auto it = t_.robot_of.find(id);
    if (it == t_.robot_of.end()) {
      fail(l.line(), fmt::format("unknown robot \"{}\": the instance has no such robot", id));
      return -1;
    }
    return it->second;
  }

  /// The node that line `l`'s token k names, defined on an earlier line; -1 (and a failure) if none.
  std::int64_t tree_ref(const Lines& l, std::size_t k) {
    const std::optional<std::uint64_t> id = parse_id(l.token(k));
    if (!id) l.error(fmt::format("expected a node id, found \"{}\"", l.token(k)));
    const auto it = index_of_.find(*id);
    if (it == index_of_.end()) {
      fail(l.line(), fmt::format("node {} is not defined on an earlier line", *id));
      return -1;
    }
    return it->second;
  }

  void read_tree(Lines& l) {
    for (;;) {
      next(l, "`end`");
      const std::string_view head = l.token(0);
      if (head == "end") {
        if (l.size() != 1) l.error("expected `end`");
        return;
      }
      if (head == "n") {
        read_node(l);
      } else if (head == "branch") {
        arity(l, {3}, "branch <id> <node>");
        const std::int64_t i = tree_ref(l, 1);
        const int v = node_ref(l, 2);
        if (TreeNode* n = close(l, i, Closure::Branch)) n->branch_on = v;
      } else if (head == "bound") {
        arity(l, {3}, "bound <id> <value>");
        const std::int64_t i = tree_ref(l, 1);
        const double v = number(l, 2, "a bound (a number or inf)");
        if (TreeNode* n = close(l, i, Closure::Bound)) n->value = v;
      } else if (head == "conflict") {
        arity(l, {4}, "conflict <id> <needed> <available>");
        const std::int64_t i = tree_ref(l, 1);
        const std::optional<std::uint64_t> needed = parse_id(l.token(2));
        const std::optional<std::uint64_t> available = parse_id(l.token(3));
        if (!needed || !available) l.error("expected `conflict <id> <needed> <available>` with two counts");
        if (TreeNode* n = close(l, i, Closure::Conflict)) {
          n->needed = *needed;
          n->available = *available;
        }
      } else if (head == "complete") {
        arity(l, {4}, "complete <id> <cost> feasible|infeasible");
        const std::int64_t i = tree_ref(l, 1);
        const double c = number(l, 2, "a cost");
        if (l.token(3) != "feasible" && l.token(3) != "infeasible") {
          l.error(fmt::format("expected `feasible` or `infeasible`, found \"{}\"", l.token(3)));
        }
        if (TreeNode* n = close(l, i, Closure::Complete)) {
          n->value = c;
          n->feasible = l.token(3) == "feasible";
        }
      } else {
        l.error("expected `n`, `branch`, `bound`, `conflict`, `complete` or `end`");
      }
    }
  }

  /// Node i closed by `c` on this line; nullptr (and a failure) when i is closed already.
  TreeNode* close(const Lines& l, std::int64_t i, Closure c) {
    if (i < 0) return nullptr;
    TreeNode& n = nodes_[at(i)];
    if (n.closure != Closure::None) {
      fail(l.line(), fmt::format("node {} is already closed by `{}` on line {}: every node has exactly one of "
                                 "branch, bound, complete",
                                 n.id, closure_name(n.closure), n.closure_line));
      return nullptr;
    }
    n.closure = c;
    n.closure_line = l.line();
    return &n;
  }

  void read_node(Lines& l) {
    if (l.size() < 4) l.error("expected `n <id> <parent> <decision>`");
    const std::optional<std::uint64_t> id = parse_id(l.token(1));
    if (!id) l.error(fmt::format("expected a node id, found \"{}\"", l.token(1)));
    TreeNode n;
    n.id = *id;
    n.line = l.line();
    const std::string_view what = l.token(3);
    if (what == "root") {
      arity(l, {4}, "n 0 - root");
      n.kind = DecisionKind::Root;
    } else if (what == "award") {
      arity(l, {6, 7}, "n <id> <parent> award <node> <robot> [<executor>]");
      n.kind = DecisionKind::Award;
      n.node = node_ref(l, 4);
      n.robot = robot_ref(l, 5);
      if (l.size() == 7) n.executor = robot_ref(l, 6);
    } else if (what == "reserve" || what == "expand") {
      arity(l, {5}, what == "reserve" ? "n <id> <parent> reserve <node>" : "n <id> <parent> expand <node>");
      n.kind = what == "reserve" ? DecisionKind::Reserve : DecisionKind::Expand;
      n.node = node_ref(l, 4);
    } else if (what == "choose") {
      arity(l, {6}, "n <id> <parent> choose <node> <child>");
      n.kind = DecisionKind::Choose;
      n.node = node_ref(l, 4);
      n.child = node_ref(l, 5);
    } else {
      l.error(fmt::format("expected a decision (`root`, `award`, `reserve`, `expand`, `choose`), found \"{}\"", what));
    }
    const bool root = n.kind == DecisionKind::Root;
    if (l.token(2) == "-") {
      if (!root) fail(l.line(), fmt::format("node {} has no parent but is not the root", n.id));
    } else {
      if (!parse_id(l.token(2))) l.error(fmt::format("expected a parent id or `-`, found \"{}\"", l.token(2)));
      if (root) fail(l.line(), "the root has no parent: `n 0 - root`");
      n.parent = tree_ref(l, 2);
    }
    if (root && (n.id != 0 || !nodes_.empty())) fail(l.line(), "the root is node 0, on the first node line");
    if (!root && nodes_.empty()) fail(l.line(), "the first node line is the root: `n 0 - root`");
    if (index_of_.count(n.id) != 0) {
      fail(l.line(), fmt::format("node {} is already defined on line {}", n.id, nodes_[at(index_of_.at(n.id))].line));
      return;
    }
    if (failure_) return;  // keep reading for syntax only
    if (nodes_.size() >= kMaxTreeNodes) l.error(fmt::format("more than {} node lines", kMaxTreeNodes));
    const std::int64_t self = static_cast<std::int64_t>(nodes_.size());
    if (n.parent >= 0) {
      TreeNode& p = nodes_[at(n.parent)];
      if (p.last_child < 0) p.first_child = self;
      else nodes_[at(p.last_child)].next_sibling = self;
      p.last_child = self;
    }
    index_of_.emplace(n.id, self);
    nodes_.push_back(n);
  }

  // --- structure ----------------------------------------------------------

  void check_structure() {
    if (nodes_.empty()) {
      fail(claim_line_, "the tree has no node: it starts with `n 0 - root`");
      return;
    }
    for (const TreeNode& n : nodes_) {
      if (n.closure == Closure::None) {
        fail(n.line, fmt::format("node {} has no `branch`, `bound` or `complete`: every node is closed by exactly one",
                                 n.id));
        return;
      }
      if (n.closure != Closure::Branch && n.first_child >= 0) {
        const TreeNode& c = nodes_[at(n.first_child)];
        fail(c.line, fmt::format("node {} is a child of node {}, which is closed by `{}` on line {}, not branched",
                                 c.id, n.id, closure_name(n.closure), n.closure_line));
        return;
      }
    }
    report_.nodes = nodes_.size();
  }

  // --- the incumbent --------------------------------------------------------

  void check_incumbent() {
    verify::CheckOptions options;
    options.epsilon = eps_;
    const verify::Report r = verify::check_allocation(t_.in, incumbent_, options);
    if (!r.valid()) {
      const verify::Violation& v = r.violations.front();
      std::uint64_t line = incumbent_line_;
      if (!v.awards.empty() && at(v.awards.front()) < award_lines_.size()) line = award_lines_[at(v.awards.front())];
      fail(line, fmt::format("the incumbent is not a valid allocation ({} violation{}); first: {}", r.violations.size(),
                             r.violations.size() == 1 ? "" : "s", v.describe()));
      return;
    }
    if (!r.computed_total_cost) {
      fail(incumbent_line_, "the incumbent's cost cannot be computed");
      return;
    }
    if (std::abs(*r.computed_total_cost - claimed_) > tol_) {
      fail(claim_line_, fmt::format("claim optimal {}, but the incumbent costs {}", num(claimed_),
                                    num(*r.computed_total_cost)));
    }
  }

  // --- the tree ------------------------------------------------------------

  [[nodiscard]] bool equal(double a, double b) const {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= tol_;
  }

  [[nodiscard]] std::string option_text(DecisionKind kind, int v, int bid, int child) const {
    switch (kind) {
      case DecisionKind::Award: {
        const model::Bid& b = t_.in.bids[at(bid)];
        return b.executor.empty() ? fmt::format("award {} {}", b.node, b.robot)
                                  : fmt::format("award {} {} {}", b.node, b.robot, b.executor);
      }
      case DecisionKind::Reserve: return "reserve " + t_.node_id(v);
      case DecisionKind::Expand: return "expand " + t_.node_id(v);
      case DecisionKind::Choose: return fmt::format("choose {} {}", t_.node_id(v), t_.node_id(child));
      case DecisionKind::Root: break;
    }
    return "root";
  }

  struct Option {
    DecisionKind kind = DecisionKind::Award;
    int bid = -1;
    int child = -1;
    std::uint64_t taken_by = 0;  ///< the line of the child taking it, 0 if none
  };

  /// The options of open node v in state s (rule 2).
  [[nodiscard]] std::vector<Option> options(const PathState& s, int v) const {
    std::vector<Option> out;
    for (const int b : t_.bids_on[at(v)]) {
      if (!t_.unusable_why[at(b)].empty()) continue;
      if (s.used_by[at(t_.bid_robot[at(b)])] != 0) continue;
      if (t_.bid_executor[at(b)] >= 0 && s.used_by[at(t_.bid_executor[at(b)])] != 0) continue;
      out.push_back({DecisionKind::Award, b, -1, 0});
    }
    if (t_.kind[at(v)] == Kind::Leaf && t_.reserve_of[at(v)] >= 0) out.push_back({DecisionKind::Reserve, -1, -1, 0});
    if (t_.kind[at(v)] == Kind::And) out.push_back({DecisionKind::Expand, -1, -1, 0});
    if (t_.kind[at(v)] == Kind::Or) {
      for (const int c : t_.children[at(v)]) out.push_back({DecisionKind::Choose, -1, c, 0});
    }
    return out;
  }

  /// The option that child c's decision takes, or a failure (why it is no option).
  std::optional<std::size_t> match(const PathState& s, const TreeNode& parent, const TreeNode& c,
                                   std::vector<Option>& opts) {
    const int v = parent.branch_on;
    const auto fail_here = [&](std::string what) {
      fail(c.line, std::move(what));
      return std::nullopt;
    };
    if (c.kind == DecisionKind::Root) return fail_here("only node 0 is the root");
    if (c.node != v) {
      return fail_here(fmt::format("node {} decides on {}, but its parent {} branches on {} (line {})", c.id,
                                   t_.node_id(c.node), parent.id, t_.node_id(v), parent.closure_line));
    }
    int bid = -1;
    switch (c.kind) {
      case DecisionKind::Award: {
        bid = t_.find_bid(v, c.robot, c.executor);
        if (bid < 0) {
          return fail_here(c.executor < 0 ? fmt::format("{} has no direct bid on {}", t_.robot_id(c.robot), t_.node_id(v))
                                          : fmt::format("{} has no indirect bid on {} for {}", t_.robot_id(c.robot),
                                                        t_.node_id(v), t_.robot_id(c.executor)));
        }
        if (!t_.unusable_why[at(bid)].empty()) {
          return fail_here(fmt::format("`{}` is not an option: the bid is unusable: {}",
                                       option_text(DecisionKind::Award, v, bid, -1), t_.unusable_why[at(bid)]));
        }
        for (const int r : {c.robot, c.executor}) {
          if (r >= 0 && s.used_by[at(r)] != 0) {
            return fail_here(fmt::format("`{}` is not an option: {} is already used on this path (by the award of "
                                         "line {})",
                                         option_text(DecisionKind::Award, v, bid, -1), t_.robot_id(r),
                                         s.used_by[at(r)]));
          }
        }
        break;
      }
      case DecisionKind::Reserve:
        if (t_.kind[at(v)] != Kind::Leaf || t_.reserve_of[at(v)] < 0) {
          return fail_here(fmt::format("`reserve {}` is not an option: {} is not a leaf with a reserve", t_.node_id(v),
                                       t_.node_id(v)));
        }
        break;
      case DecisionKind::Expand:
        if (t_.kind[at(v)] != Kind::And) {
          return fail_here(fmt::format("`expand {}` is not an option: {} is not an AND node", t_.node_id(v), t_.node_id(v)));
        }
        break;
      case DecisionKind::Choose:
        if (t_.kind[at(v)] != Kind::Or || t_.parent[at(c.child)] != v) {
          return fail_here(fmt::format("`choose {} {}` is not an option: {} is not an OR node with child {}",
                                       t_.node_id(v), t_.node_id(c.child), t_.node_id(v), t_.node_id(c.child)));
        }
        break;
      case DecisionKind::Root: break;
    }
    for (std::size_t k = 0; k < opts.size(); ++k) {
      const Option& o = opts[k];
      if (o.kind != c.kind || o.bid != bid || (c.kind == DecisionKind::Choose && o.child != c.child)) continue;
      if (o.taken_by != 0) {
        return fail_here(fmt::format("node {} repeats `{}` of line {}: each option is one child", c.id,
                                     option_text(c.kind, v, bid, c.child), o.taken_by));
      }
      opts[k].taken_by = c.line;
      return k;
    }
    return fail_here(fmt::format("`{}` is not an option of node {}", option_text(c.kind, v, bid, c.child), parent.id));
  }

  void apply(PathState& s, const TreeNode& c, int sign) {
    const int v = c.node;
    switch (c.kind) {
      case DecisionKind::Award: {
        const int bid = t_.find_bid(v, c.robot, c.executor);
        for (const int r : {c.robot, c.executor}) {
          if (r >= 0) s.used_by[at(r)] = sign > 0 ? c.line : 0;
        }
        if (sign > 0) s.awards.push_back({v, bid, c.line});
        else s.awards.pop_back();
        break;
      }
      case DecisionKind::Reserve:
        if (sign > 0) s.awards.push_back({v, -1, c.line});
        else s.awards.pop_back();
        break;
      case DecisionKind::Expand:
        for (const int ch : t_.children[at(v)]) s.open[at(ch)] = sign > 0 ? 1 : 0;
        s.open_count += sign * static_cast<int>(t_.children[at(v)].size());
        s.expanded[at(v)] = sign > 0 ? 1 : 0;
        break;
      case DecisionKind::Choose:
        s.open[at(c.child)] = sign > 0 ? 1 : 0;
        s.open_count += sign;
        s.chosen[at(v)] = sign > 0 ? c.child : -1;
        break;
      case DecisionKind::Root: break;
    }
  }

  [[nodiscard]] double award_cost(const PathAward& a) const {
    return a.bid >= 0 ? t_.in.bids[at(a.bid)].cost : t_.reserve_cost(a.node);
  }

  [[nodiscard]] double path_cost(const PathState& s) const {
    double sum = 0.0;
    for (const PathAward& a : s.awards) sum += award_cost(a);
    return sum;
  }

  /// cover(v) for every node in state s (rule 3), bottom-up.
  [[nodiscard]] std::vector<double> covers(const PathState& s) const {
    std::vector<double> cover(t_.kind.size(), kInf);
    for (const int v : t_.postorder) {
      double best = kInf;
      for (const int b : t_.bids_on[at(v)]) {
        if (!t_.unusable_why[at(b)].empty()) continue;
        if (s.used_by[at(t_.bid_robot[at(b)])] != 0) continue;
        if (t_.bid_executor[at(b)] >= 0 && s.used_by[at(t_.bid_executor[at(b)])] != 0) continue;
        best = std::min(best, t_.in.bids[at(b)].cost);
      }
      if (t_.kind[at(v)] == Kind::Leaf && t_.reserve_of[at(v)] >= 0) best = std::min(best, t_.reserve_cost(v));
      if (t_.kind[at(v)] == Kind::And) {
        double sum = 0.0;
        for (const int c : t_.children[at(v)]) sum += cover[at(c)];
        best = std::min(best, sum);
      } else if (t_.kind[at(v)] == Kind::Or) {
        for (const int c : t_.children[at(v)]) best = std::min(best, cover[at(c)]);
      }
      cover[at(v)] = best;
    }
    return cover;
  }

  void check_bound(const PathState& s, const TreeNode& n) {
    const std::vector<double> cover = covers(s);
    const double cost = path_cost(s);
    double lb = cost;
    std::string parts = fmt::format("cost {}", num(cost));
    for (std::size_t v = 0; v < s.open.size(); ++v) {
      if (s.open[v] == 0) continue;
      lb += cover[v];
      parts += fmt::format(" + cover({}) {}", t_.node_id(static_cast<int>(v)), num(cover[v]));
    }
    const std::string what = fmt::format("bound {} {}", n.id, num(n.value));
    if (!equal(n.value, lb)) {
      fail(n.closure_line, fmt::format("{}: the bound is {} = {}", what, num(lb), parts));
    } else if (claim_optimal_ && lb < claimed_ - tol_) {
      fail(n.closure_line, fmt::format("{}: the bound {} is below the claimed optimum {}: node {} may hide a cheaper "
                                       "allocation",
                                       what, num(lb), num(claimed_), n.id));
    } else if (!claim_optimal_ && lb != kInf) {
      fail(n.closure_line, fmt::format("{}: with claim unallocatable a bound closes a node only when it is inf (some "
                                       "open node cannot be covered)",
                                       what));
    }
  }

  /// Robots a covering of the open nodes needs at least, counted bottom-up: a
  /// reserve none, a usable bid with free robots as many distinct robots as it
  /// names, AND the sum, OR the least; and the free robots such bids name
  /// anywhere below an open node. Awards use distinct robots, all of them
  /// among those, so needing more than there are rules every completion out.
  void check_conflict(const PathState& s, const TreeNode& n) {
    constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max() / 4;
    std::vector<std::uint64_t> need(t_.kind.size(), kNone);
    auto free_robots = [&](int b) {
      std::vector<int> robots{t_.bid_robot[at(b)]};
      if (t_.bid_executor[at(b)] >= 0 && t_.bid_executor[at(b)] != robots[0]) robots.push_back(t_.bid_executor[at(b)]);
      for (const int r : robots) {
        if (s.used_by[at(r)] != 0) return std::vector<int>{};
      }
      return robots;
    };
    for (const int v : t_.postorder) {
      std::uint64_t best = t_.kind[at(v)] == Kind::Leaf && t_.reserve_of[at(v)] >= 0 ? 0 : kNone;
      for (const int b : t_.bids_on[at(v)]) {
        if (!t_.unusable_why[at(b)].empty()) continue;
        const std::vector<int> robots = free_robots(b);
        if (!robots.empty()) best = std::min<std::uint64_t>(best, robots.size());
      }
      if (t_.kind[at(v)] == Kind::And) {
        std::uint64_t sum = 0;
        for (const int c : t_.children[at(v)]) sum = std::min(kNone, sum + need[at(c)]);
        best = std::min(best, sum);
      } else if (t_.kind[at(v)] == Kind::Or) {
        for (const int c : t_.children[at(v)]) best = std::min(best, need[at(c)]);
      }
      need[at(v)] = best;
    }
    std::uint64_t needed = 0;
    std::vector<char> serves(t_.in.robots.size(), 0);
    std::vector<int> below;
    for (std::size_t v = 0; v < s.open.size(); ++v) {
      if (s.open[v] == 0) continue;
      needed = std::min(kNone, needed + need[v]);
      below.assign(1, static_cast<int>(v));
      while (!below.empty()) {
        const int u = below.back();
        below.pop_back();
        for (const int b : t_.bids_on[at(u)]) {
          if (!t_.unusable_why[at(b)].empty()) continue;
          for (const int r : free_robots(b)) serves[at(r)] = 1;
        }
        below.insert(below.end(), t_.children[at(u)].begin(), t_.children[at(u)].end());
      }
    }
    const auto available = static_cast<std::uint64_t>(std::count(serves.begin(), serves.end(), char{1}));
    const std::string what = fmt::format("conflict {} {} {}", n.id, n.needed, n.available);
    if (needed >= kNone) {
      fail(n.closure_line, fmt::format("{}: some open node cannot be covered at all; close it with `bound {} inf`", what,
                                       n.id));
    } else if (n.needed != needed || n.available != available) {
      fail(n.closure_line, fmt::format("{}: the open nodes need {} robots and {} free robots could serve them", what,
                                       needed, available));
    } else if (needed <= available) {
      fail(n.closure_line, fmt::format("{}: {} robots needed and {} available is no conflict: node {} may hide an "
                                       "allocation",
                                       what, needed, available, n.id));
    }
  }

  void check_complete(const PathState& s, const TreeNode& n) {
    ++report_.completes;
    const std::string what = fmt::format("complete {} {} {}", n.id, num(n.value), n.feasible ? "feasible" : "infeasible");
    if (s.open_count != 0) {
      std::string open;
      for (std::size_t v = 0; v < s.open.size(); ++v) {
        if (s.open[v] != 0) open += (open.empty() ? "" : ", ") + t_.node_id(static_cast<int>(v));
      }
      fail(n.closure_line, fmt::format("{}: nodes are still open ({}): the node covers not the whole tree", what, open));
      return;
    }
    const double cost = path_cost(s);
    if (!equal(n.value, cost)) {
      fail(n.closure_line, fmt::format("{}: the awards on the path cost {}", what, num(cost)));
      return;
    }
    if (n.feasible) {
      if (!claim_optimal_) {
        fail(n.closure_line, fmt::format("{}: a feasible covering contradicts claim unallocatable", what));
      } else if (cost < claimed_ - tol_) {
        fail(n.closure_line, fmt::format("{}: a feasible covering cheaper than the claimed optimum {}", what,
                                         num(claimed_)));
      }
      return;
    }
    ++report_.infeasible_completes;
    ScheduleCheck check(t_, s, eps_);
    const ScheduleCheck::Result r = check.run();
    report_.scenarios += r.systems;
    if (r.undecided) {
      fail(n.closure_line, fmt::format("{}: the checker cannot refute {}", what, r.witness));
    } else if (r.schedule_exists) {
      fail(n.closure_line, fmt::format("{}: but a schedule exists: {}", what, r.witness));
    }
  }

  void check_tree() {
    if (!endpoint_orders().consistent) {
      fail(1, "internal: the endpoint semantics do not define every basic relation by one endpoint order");
      return;
    }
    const std::size_t n = t_.kind.size();
    PathState s;
    s.open.assign(n, 0);
    s.open[at(t_.root)] = 1;
    s.open_count = 1;
    s.used_by.assign(t_.in.robots.size(), 0);
    s.expanded.assign(n, 0);
    s.chosen.assign(n, -1);

    // Depth-first with explicit frames: entering a node checks its closure; a branched
    // node then walks its children, applying each one's decision around its subtree.
    struct Frame {
      std::int64_t node;
      std::int64_t next_child;  // -2: not entered yet
      std::int64_t current;     // the child whose decision is applied, or -1
    };
    std::vector<Frame> stack{{0, -2, -1}};
    while (!stack.empty() && !failure_) {
      Frame& f = stack.back();
      const TreeNode& tn = nodes_[at(f.node)];
      if (f.next_child == -2) {
        if (tn.closure == Closure::Bound) {
          ++report_.bound_closures;
          check_bound(s, tn);
          stack.pop_back();
          continue;
        }
        if (tn.closure == Closure::Conflict) {
          ++report_.conflict_closures;
          check_conflict(s, tn);
          stack.pop_back();
          continue;
        }
        if (tn.closure == Closure::Complete) {
          check_complete(s, tn);
          stack.pop_back();
          continue;
        }
        ++report_.branches;
        if (!enter_branch(s, tn)) break;
        f.next_child = tn.first_child;
      }
      if (f.current >= 0) {
        apply(s, nodes_[at(f.current)], -1);
        f.current = -1;
      }
      if (f.next_child < 0) {
        s.open[at(tn.branch_on)] = 1;
        ++s.open_count;
        stack.pop_back();
        continue;
      }
      const std::int64_t c = f.next_child;
      f.next_child = nodes_[at(c)].next_sibling;
      f.current = c;
      apply(s, nodes_[at(c)], +1);
      stack.push_back({c, -2, -1});
    }
  }

  /// Checks branching node tn (rule 2) in state s and removes its open node; false on failure.
  bool enter_branch(PathState& s, const TreeNode& tn) {
    const int v = tn.branch_on;
    if (s.open[at(v)] == 0) {
      std::string open;
      for (std::size_t u = 0; u < s.open.size(); ++u) {
        if (s.open[u] != 0) open += (open.empty() ? "" : ", ") + t_.node_id(static_cast<int>(u));
      }
      fail(tn.closure_line, fmt::format("branch {} {}: {} is not open in node {}'s state (open: {})", tn.id,
                                        t_.node_id(v), t_.node_id(v), tn.id, open.empty() ? "none" : open));
      return false;
    }
    std::vector<Option> opts = options(s, v);
    for (std::int64_t c = tn.first_child; c >= 0; c = nodes_[at(c)].next_sibling) {
      if (!match(s, tn, nodes_[at(c)], opts)) return false;
    }
    for (const Option& o : opts) {
      if (o.taken_by != 0) continue;
      fail(tn.closure_line, fmt::format("branch {} {}: the option `{}` has no child (a branch is missing)", tn.id,
                                        t_.node_id(v), option_text(o.kind, v, o.bid, o.child)));
      return false;
    }
    s.open[at(v)] = 0;
    --s.open_count;
    return true;
  }
};

}  // namespace

ClearingCheckReport check_clearing_certificate(std::istream& certificate, std::string_view source,
                                               const model::Instance& instance, double epsilon) {
  ClearingCheckReport report;
  if (const std::vector<model::Problem> problems = model::validate(instance); !problems.empty()) {
    report.valid = false;
    report.failure_line = 1;
    report.failure = fmt::format("line 1: the instance does not validate: {}", problems.front().describe());
    return report;
  }
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) {
    report.valid = false;
    report.failure_line = 1;
    report.failure = fmt::format("line 1: epsilon {} is not a finite number >= 0", num(epsilon));
    return report;
  }
  try {
    Checker(instance, epsilon, report).run(certificate);
  } catch (const SyntaxError& e) {
    report.readable = false;
    report.valid = false;
    report.failure.clear();
    report.failure_line = 0;
    report.error = fmt::format("{}:{}: {}", source, e.line, e.what);
  }
  return report;
}

ClearingCheckReport check_clearing_certificate_file(const std::string& path, const model::Instance& instance,
                                                    double epsilon) {
  io::InputFile in(path, io::Expect::Text);
  ClearingCheckReport report;
  if (in.ok()) report = check_clearing_certificate(in.stream(), io::source_name(path), instance, epsilon);
  if (!in.ok()) {
    report = {};
    report.readable = false;
    report.error = in.error().describe();
  }
  return report;
}

std::string first_meaningful_line(std::istream& in) {
  Lines l(in);
  try {
    if (!l.next()) return {};
  } catch (const SyntaxError&) {
    return {};
  }
  std::string out;
  for (const std::string_view t : l.tokens()) {
    if (!out.empty()) out += ' ';
    out += t;
  }
  return out;
}

}  // namespace coba::proofs
