// A brute-force clearing of one auction round (SPEC §4), for tests only:
// every cut × every assignment of winners × every scenario. Deliberately
// naive and independent of the solvers under test: the cuts are enumerated
// node by node, the endpoint conditions of the basic relations are typed in
// here (not taken from temporal/), and each scenario — one basic relation per
// constrained pair of siblings above the cut, which child starts and which
// ends each AND node above the cut (its hull witnesses), the order of every
// two reserve leaves — is a simple temporal network decided by
// temporal::solve_stn. Depth-first over the scenario choices, an STN with a
// negative cycle ends the branch (adding constraints never repairs one).
//
// Semantics (the "δ-problem" every exact backend solves): a strict
// comparison x < y needs y − x >= gap (so that the checker, reading numbers
// with ε = 1e-6 < gap, sees it strict); non-strict comparisons and
// equalities absorb 1e-9 of floating-point noise.
//
// Only for tiny instances: the work is exponential in everything.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/indexed.hpp"
#include "coba/solver/clearing.hpp"
#include "coba/temporal/stn.hpp"

namespace coba::solver::testonly {

/// Invariants: status Optimal ⇒ allocation is a cheapest allocation and
/// cost its total; Unallocatable ⇒ reason says why (CandidateAbsent: no cut
/// at all; RobotConflict: no cut has winners with no robot twice; Temporal:
/// some have, none has a schedule); TooBig ⇒ the work limit was hit.
struct BruteForceResult {
  enum class Status { Optimal, Unallocatable, TooBig };
  Status status = Status::TooBig;
  UnallocatableReason reason = UnallocatableReason::None;
  double cost = std::numeric_limits<double>::infinity();
  model::Allocation allocation;
  std::uint64_t cuts = 0;
  std::uint64_t staffed = 0;   ///< (cut, winners) with no robot twice
  std::uint64_t stn_calls = 0;
};

namespace brute_detail {

inline std::size_t at(int i) { return static_cast<std::size_t>(i); }

/// A possible winner of a node: a bid index, or -1 for the reserve.
struct Offer {
  int bid = -1;
  double cost = 0.0, duration = 0.0, earliest = 0.0;
};

/// Endpoint conditions, typed in. An endpoint is 0: x−, 1: x+, 2: y− (or the
/// point), 3: y+. Each condition is (a, b, op): op −1 a < b, 0 a = b.
struct Cond {
  int a, b, op;
};

/// Allen's basic relations in coba's bit order: = < > d di o oi m mi s si f fi.
inline std::vector<Cond> allen_conditions(int basic) {
  switch (basic) {
    case 0: return {{0, 2, 0}, {1, 3, 0}};              // =
    case 1: return {{1, 2, -1}};                        // <   x+ < y−
    case 2: return {{3, 0, -1}};                        // >   y+ < x−
    case 3: return {{2, 0, -1}, {1, 3, -1}};            // d   y− < x−, x+ < y+
    case 4: return {{0, 2, -1}, {3, 1, -1}};            // di
    case 5: return {{0, 2, -1}, {2, 1, -1}, {1, 3, -1}};  // o
    case 6: return {{2, 0, -1}, {0, 3, -1}, {3, 1, -1}};  // oi
    case 7: return {{1, 2, 0}};                         // m   x+ = y−
    case 8: return {{3, 0, 0}};                         // mi  y+ = x−
    case 9: return {{0, 2, 0}, {1, 3, -1}};             // s
    case 10: return {{0, 2, 0}, {3, 1, -1}};            // si
    case 11: return {{1, 3, 0}, {2, 0, -1}};            // f
    case 12: return {{1, 3, 0}, {0, 2, -1}};            // fi
    default: return {};
  }
}

/// Interval-point basic relations in coba's bit order: > si di fi < (the
/// interval after / started by / containing / finished by / before the point
/// p = endpoint 2).
inline std::vector<Cond> point_conditions(int basic) {
  switch (basic) {
    case 0: return {{2, 0, -1}};             // p < x−
    case 1: return {{2, 0, 0}};              // p = x−
    case 2: return {{0, 2, -1}, {2, 1, -1}};  // x− < p < x+
    case 3: return {{2, 1, 0}};              // p = x+
    case 4: return {{1, 2, -1}};             // x+ < p
    default: return {};
  }
}

class BruteForce {
 public:
  BruteForce(const model::Instance& inst, double gap, std::uint64_t limit)
      : in_(inst), ix_(model::index_instance(inst)), gap_(gap), limit_(limit) {}

  BruteForceResult run() {
    const std::size_t n = ix_.nodes.size();
    offers_.assign(n, {});
    for (std::size_t v = 0; v < n; ++v) {
      for (const int b : ix_.nodes[v].bids) {
        const model::IndexedBid& bid = ix_.bids[at(b)];
        if (!bid.valid || !bid.capable) continue;
        if (bid.executor >= 0 && !(in_.acquaintance(bid.robot, bid.executor) > 0.0)) continue;
        offers_[v].push_back({b, bid.cost, bid.duration, bid.earliest_start});
      }
      if (ix_.nodes[v].kind == model::NodeKind::Leaf && ix_.nodes[v].reserve >= 0) {
        const model::Reserve& r = in_.auction.reserves[at(ix_.nodes[v].reserve)];
        offers_[v].push_back({-1, r.cost, r.duration, r.earliest_start});
      }
    }
    // 0: outside, 1: awarded, 2: above the cut.
    std::vector<int> place(n, 0);
    enumerate_cuts({ix_.root}, place);
    result_.cuts = cuts_.size();
    if (too_big_) return result_;
    if (cuts_.empty()) {
      result_.status = BruteForceResult::Status::Unallocatable;
      result_.reason = UnallocatableReason::CandidateAbsent;
      return result_;
    }
    // Every staffing of every cut, cheapest first.
    for (std::size_t c = 0; c < cuts_.size(); ++c) {
      std::vector<int> awarded;
      for (std::size_t v = 0; v < n; ++v) {
        if (cuts_[c][v] == 1) awarded.push_back(static_cast<int>(v));
      }
      std::vector<int> choice(awarded.size(), 0);
      staff(c, awarded, 0, choice);
      if (too_big_) return result_;
    }
    result_.staffed = candidates_.size();
    if (candidates_.empty()) {
      result_.status = BruteForceResult::Status::Unallocatable;
      result_.reason = UnallocatableReason::RobotConflict;
      return result_;
    }
    std::stable_sort(candidates_.begin(), candidates_.end(),
                     [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    for (const Candidate& cand : candidates_) {
      if (schedulable(cand)) {
        result_.status = BruteForceResult::Status::Optimal;
        result_.cost = cand.cost;
        return result_;
      }
      if (too_big_) return result_;
    }
    result_.status = BruteForceResult::Status::Unallocatable;
    result_.reason = UnallocatableReason::Temporal;
    return result_;
  }

 private:
  struct Candidate {
    std::size_t cut = 0;
    std::vector<int> award;  ///< per node: index into offers_[node], or -1
    double cost = 0.0;
  };

  const model::Instance& in_;
  model::IndexedInstance ix_;
  double gap_;
  std::uint64_t limit_;
  bool too_big_ = false;
  std::vector<std::vector<Offer>> offers_;
  std::vector<std::vector<int>> cuts_;
  std::vector<Candidate> candidates_;
  BruteForceResult result_;

  void enumerate_cuts(std::vector<int> pending, std::vector<int>& place) {
    if (too_big_) return;
    if (pending.empty()) {
      cuts_.push_back(place);
      if (cuts_.size() > limit_) too_big_ = true;
      return;
    }
    const int v = pending.back();
    pending.pop_back();
    if (!offers_[at(v)].empty()) {
      place[at(v)] = 1;
      enumerate_cuts(pending, place);
      place[at(v)] = 0;
    }
    const model::IndexedNode& nd = ix_.nodes[at(v)];
    if (nd.kind == model::NodeKind::And) {
      std::vector<int> more = pending;
      more.insert(more.end(), nd.children.begin(), nd.children.end());
      place[at(v)] = 2;
      enumerate_cuts(more, place);
      place[at(v)] = 0;
    } else if (nd.kind == model::NodeKind::Or) {
      for (const int c : nd.children) {
        std::vector<int> more = pending;
        more.push_back(c);
        place[at(v)] = 2;
        enumerate_cuts(more, place);
        place[at(v)] = 0;
      }
    }
  }

  void staff(std::size_t cut, const std::vector<int>& awarded, std::size_t k, std::vector<int>& choice) {
    if (too_big_) return;
    if (k == awarded.size()) {
      std::vector<int> uses(in_.robots.size(), 0);
      Candidate cand;
      cand.cut = cut;
      cand.award.assign(ix_.nodes.size(), -1);
      for (std::size_t i = 0; i < awarded.size(); ++i) {
        const Offer& of = offers_[at(awarded[i])][at(choice[i])];
        cand.award[at(awarded[i])] = choice[i];
        cand.cost += of.cost;
        if (of.bid < 0) continue;
        const model::IndexedBid& b = ix_.bids[at(of.bid)];
        if (++uses[at(b.robot)] > 1) return;
        if (b.executor >= 0 && ++uses[at(b.executor)] > 1) return;
      }
      candidates_.push_back(std::move(cand));
      if (candidates_.size() > limit_) too_big_ = true;
      return;
    }
    for (std::size_t o = 0; o < offers_[at(awarded[k])].size(); ++o) {
      choice[k] = static_cast<int>(o);
      staff(cut, awarded, k + 1, choice);
    }
  }

  // --- schedules --------------------------------------------------------------

  /// A time: STN node plus a constant (node 0 is the origin).
  struct T {
    int node = 0;
    double offset = 0.0;
  };

  /// One choice point of a scenario: its options, each a list of conditions.
  struct Choice {
    std::vector<std::vector<std::pair<std::pair<T, T>, int>>> options;  ///< ((a, b), op)
  };

  static void add(temporal::Stn& stn, T a, T b, int op, double gap) {
    // op −1: a + gap <= b; 0: a = b; 1 (non-strict): a <= b. Noise 1e-9.
    const double noise = 1e-9;
    auto le = [&](T x, T y, double c) {  // x − y <= c
      stn.constraints.push_back({y.node, x.node, c - x.offset + y.offset + noise, false});
    };
    if (op < 0) {
      le(a, b, -gap - noise);
    } else if (op == 0) {
      le(a, b, 0.0);
      le(b, a, 0.0);
    } else {
      le(a, b, 0.0);
    }
  }

  bool schedulable(const Candidate& cand) {
    const std::vector<int>& place = cuts_[cand.cut];
    const std::size_t n = ix_.nodes.size();
    temporal::Stn stn;
    stn.nodes = 1;
    std::vector<int> s(n, -1), e(n, -1);
    for (std::size_t v = 0; v < n; ++v) {
      if (place[v] == 0) continue;
      s[v] = stn.nodes++;
      e[v] = stn.nodes++;
    }
    auto constant = [](double c) { return T{0, c}; };
    std::vector<std::vector<int>> milestone_node(n);
    std::vector<Choice> choices;
    for (std::size_t v = 0; v < n; ++v) {
      if (place[v] == 0) continue;
      const model::TaskNode& tn = in_.tree.nodes[v];
      const model::IndexedNode& nd = ix_.nodes[v];
      const T sv{s[v], 0.0}, ev{e[v], 0.0};
      if (tn.window.release) add(stn, constant(*tn.window.release), sv, 1, gap_);
      if (tn.window.deadline) add(stn, ev, constant(*tn.window.deadline), 1, gap_);
      if (place[v] == 1) {
        const Offer& of = offers_[v][at(cand.award[v])];
        add(stn, T{s[v], of.duration}, ev, 0, gap_);
        add(stn, constant(of.earliest), sv, 1, gap_);
        continue;
      }
      if (nd.kind == model::NodeKind::Or) {
        for (const int c : nd.children) {
          if (place[at(c)] == 0) continue;
          add(stn, sv, T{s[at(c)], 0.0}, 0, gap_);
          add(stn, ev, T{e[at(c)], 0.0}, 0, gap_);
        }
        continue;
      }
      // AND above the cut: the hull, with a witness for each end.
      Choice first, last;
      for (const int c : nd.children) {
        add(stn, sv, T{s[at(c)], 0.0}, 1, gap_);
        add(stn, T{e[at(c)], 0.0}, ev, 1, gap_);
        first.options.push_back({{{sv, T{s[at(c)], 0.0}}, 0}});
        last.options.push_back({{{ev, T{e[at(c)], 0.0}}, 0}});
      }
      choices.push_back(first);
      choices.push_back(last);
      // Milestones within the node.
      std::vector<T> mt;
      for (const model::Milestone& m : tn.milestones) {
        if (m.at) {
          mt.push_back(constant(*m.at));
        } else {
          milestone_node[v].push_back(stn.nodes);
          mt.push_back(T{stn.nodes++, 0.0});
        }
        add(stn, sv, mt.back(), 1, gap_);
        add(stn, mt.back(), ev, 1, gap_);
      }
      for (const model::IndexedConstraint& c : nd.interval_constraints) {
        if (c.relation == temporal::allen::kUniversal) continue;
        const std::array<T, 4> ends{T{s[at(c.first)], 0.0}, T{e[at(c.first)], 0.0}, T{s[at(c.second)], 0.0},
                                    T{e[at(c.second)], 0.0}};
        Choice ch;
        for (int b = 0; b < 13; ++b) {
          if (!c.relation.has(b)) continue;
          std::vector<std::pair<std::pair<T, T>, int>> opt;
          for (const Cond& k : allen_conditions(b)) opt.push_back({{ends[at(k.a)], ends[at(k.b)]}, k.op});
          ch.options.push_back(opt);
        }
        choices.push_back(ch);
      }
      for (const model::IndexedPointConstraint& c : nd.point_constraints) {
        if (c.relation == temporal::Relation::universal(temporal::kIntervalPoint)) continue;
        const T p = c.milestone >= 0 ? mt[at(c.milestone)] : constant(c.time);
        const std::array<T, 3> ends{T{s[at(c.node)], 0.0}, T{e[at(c.node)], 0.0}, p};
        Choice ch;
        for (int b = 0; b < 5; ++b) {
          if (!c.relation.has(b)) continue;
          std::vector<std::pair<std::pair<T, T>, int>> opt;
          for (const Cond& k : point_conditions(b)) opt.push_back({{ends[at(k.a)], ends[at(k.b)]}, k.op});
          ch.options.push_back(opt);
        }
        choices.push_back(ch);
      }
    }
    // The auctioneer's leaves, one after another with the travel between.
    std::vector<int> kept;
    for (std::size_t v = 0; v < n; ++v) {
      if (place[v] == 1 && offers_[v][at(cand.award[v])].bid < 0) kept.push_back(static_cast<int>(v));
    }
    const double speed = in_.robots[at(ix_.auctioneer)].speed;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      for (std::size_t j = i + 1; j < kept.size(); ++j) {
        const int a = kept[i], b = kept[j];
        const double travel = model::distance(in_.tree.nodes[at(a)].location, in_.tree.nodes[at(b)].location) / speed;
        Choice ch;
        ch.options.push_back({{{T{e[at(a)], travel}, T{s[at(b)], 0.0}}, 1}});
        ch.options.push_back({{{T{e[at(b)], travel}, T{s[at(a)], 0.0}}, 1}});
        choices.push_back(ch);
      }
    }
    temporal::StnResult found;
    if (!search(stn, choices, 0, found)) return false;
    // The allocation.
    model::Allocation& alloc = result_.allocation;
    alloc = {};
    alloc.method = "brute force";
    for (const int v : ix_.preorder) {
      if (place[at(v)] != 1) continue;
      const Offer& of = offers_[at(v)][at(cand.award[at(v)])];
      model::Award a;
      a.node = in_.tree.nodes[at(v)].id;
      if (of.bid < 0) {
        a.winner = model::WinnerKind::Reserve;
      } else {
        const model::IndexedBid& b = ix_.bids[at(of.bid)];
        a.robot = in_.robots[at(b.robot)].id;
        if (b.executor >= 0) {
          a.winner = model::WinnerKind::Indirect;
          a.executor = in_.robots[at(b.executor)].id;
        }
      }
      a.start = found.times[at(s[at(v)])];
      alloc.awards.push_back(a);
    }
    for (std::size_t v = 0; v < n; ++v) {
      if (place[v] != 2 || ix_.nodes[v].kind != model::NodeKind::And) continue;  // only these have milestone times
      std::size_t k = 0;
      for (const model::Milestone& m : in_.tree.nodes[v].milestones) {
        if (m.at) continue;
        alloc.milestones[m.id] = found.times[at(milestone_node[v][k++])];
      }
    }
    alloc.total_cost = cand.cost;
    return true;
  }

  bool search(const temporal::Stn& stn, const std::vector<Choice>& choices, std::size_t k, temporal::StnResult& found) {
    if (too_big_) return false;
    ++result_.stn_calls;
    if (result_.stn_calls > limit_) {
      too_big_ = true;
      return false;
    }
    temporal::StnResult r = temporal::solve_stn(stn, 1.0);
    if (!r.consistent) return false;
    if (k == choices.size()) {
      found = std::move(r);
      return true;
    }
    for (const auto& option : choices[k].options) {
      temporal::Stn next = stn;
      for (const auto& [pair, op] : option) add(next, pair.first, pair.second, op, gap_);
      if (search(next, choices, k + 1, found)) return true;
    }
    return false;
  }
};

}  // namespace brute_detail

/// Requires model::validate(instance) to be empty. `limit` bounds the cuts,
/// the staffed cuts and the STN calls (each); past it the answer is TooBig.
inline BruteForceResult brute_force(const model::Instance& instance, double gap = 1e-5,
                                    std::uint64_t limit = 2'000'000) {
  return brute_detail::BruteForce(instance, gap, limit).run();
}

}  // namespace coba::solver::testonly
