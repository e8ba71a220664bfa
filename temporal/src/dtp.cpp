#include "coba/temporal/dtp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coba::temporal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A bound c − s·δ (s strict steps, δ infinitesimal), as in stn.cpp.
struct Bound {
  double c = kInf;
  int s = 0;
};

class Search {
 public:
  Search(const Dtp& dtp, const DtpOptions& options)
      : dtp_(dtp), opt_(options), n_(static_cast<std::size_t>(dtp.nodes)), dist_(n_ * n_),
        saved_(dtp.disjunctions.size() + 1), choice_(dtp.disjunctions.size(), -1) {
    for (std::size_t i = 0; i < n_; ++i) at(i, i) = Bound{0.0, 0};
    // Every node is at or after the origin: t_0 - t_v <= 0.
    for (std::size_t v = 1; v < n_; ++v) relax(v, 0, Bound{0.0, 0});
  }

  DtpResult run() {
    DtpResult result;
    bool ok = true;
    for (const DifferenceConstraint& c : dtp_.always) ok = ok && add(c);
    if (ok && dfs(result)) {
      result.status = SolveStatus::Consistent;
    } else if (!limit_hit_) {
      result.status = SolveStatus::Inconsistent;
    }
    result.stats = stats_;
    return result;
  }

 private:
  Bound& at(std::size_t i, std::size_t j) { return dist_[i * n_ + j]; }
  [[nodiscard]] const Bound& at(std::size_t i, std::size_t j) const { return dist_[i * n_ + j]; }

  /// a + b < current, with the tolerance on the real part.
  [[nodiscard]] bool tighter(const Bound& cand, const Bound& cur) const {
    if (cand.c == kInf) return false;
    if (cur.c == kInf) return true;
    if (cand.c < cur.c - opt_.tolerance) return true;
    if (cand.c > cur.c + opt_.tolerance) return false;
    return cand.s > cur.s;
  }
  [[nodiscard]] bool negative(const Bound& b) const {
    return b.c < -opt_.tolerance || (b.c <= opt_.tolerance && b.s > 0);
  }

  /// dist(i→j) is the tightest known bound on t_j − t_i. Adding t_to − t_from ≤ w
  /// closes a negative cycle iff dist(to→from) + w < 0.
  [[nodiscard]] bool consistent_with(const DifferenceConstraint& c) const {
    const Bound& back = at(static_cast<std::size_t>(c.to), static_cast<std::size_t>(c.from));
    if (back.c == kInf) return true;
    return !negative(Bound{back.c + c.bound, back.s + (c.strict ? 1 : 0)});
  }
  [[nodiscard]] bool entailed(const DifferenceConstraint& c) const {
    const Bound& known = at(static_cast<std::size_t>(c.from), static_cast<std::size_t>(c.to));
    if (known.c == kInf) return false;
    if (known.c < c.bound - opt_.tolerance) return true;
    if (known.c > c.bound + opt_.tolerance) return false;
    return !c.strict || known.s > 0;
  }

  void relax(std::size_t from, std::size_t to, Bound w) {
    if (!tighter(w, at(from, to))) return;
    for (std::size_t a = 0; a < n_; ++a) {
      const Bound& af = at(a, from);
      if (af.c == kInf) continue;
      for (std::size_t b = 0; b < n_; ++b) {
        const Bound& tb = at(to, b);
        if (tb.c == kInf) continue;
        const Bound cand{af.c + w.c + tb.c, af.s + w.s + tb.s};
        if (tighter(cand, at(a, b))) at(a, b) = cand;
      }
    }
  }

  bool add(const DifferenceConstraint& c) {
    if (!consistent_with(c)) return false;
    relax(static_cast<std::size_t>(c.from), static_cast<std::size_t>(c.to), Bound{c.bound, c.strict ? 1 : 0});
    return true;
  }

  [[nodiscard]] bool viable(const Conjunction& alt) const {
    return std::all_of(alt.begin(), alt.end(), [&](const DifferenceConstraint& c) { return consistent_with(c); });
  }
  [[nodiscard]] bool holds(const Conjunction& alt) const {
    return std::all_of(alt.begin(), alt.end(), [&](const DifferenceConstraint& c) { return entailed(c); });
  }

  /// The earliest schedule of the current network puts node v at −dist(v→0)
  /// (a strict step there is +δ): it meets every constraint added so far.
  /// True when it meets every constraint of `alt` as well.
  [[nodiscard]] bool met_by_earliest(const Conjunction& alt) const {
    return std::all_of(alt.begin(), alt.end(), [&](const DifferenceConstraint& c) {
      const Bound& to = at(static_cast<std::size_t>(c.to), 0);
      const Bound& from = at(static_cast<std::size_t>(c.from), 0);
      // t_to − t_from = (from.c − to.c) + (to.s − from.s)·δ, against c.bound − strict·δ.
      const double diff = from.c - to.c;
      if (diff < c.bound - opt_.tolerance) return true;
      if (diff > c.bound + opt_.tolerance) return false;
      return to.s - from.s <= -(c.strict ? 1 : 0);
    });
  }
  /// The first alternative of disjunction k that the earliest schedule meets, or -1.
  [[nodiscard]] int met_alternative(std::size_t k) const {
    const auto& alts = dtp_.disjunctions[k].alternatives;
    for (std::size_t a = 0; a < alts.size(); ++a) {
      if (met_by_earliest(alts[a])) return static_cast<int>(a);
    }
    return -1;
  }

  /// Every undecided disjunction met by the earliest schedule: decide each by
  /// the alternative it meets and schedule. Undone when that fails (only at a
  /// tolerance's edge), so that the caller can branch instead.
  bool finish_by_earliest(DtpResult& result) {
    std::vector<std::size_t> set;
    for (std::size_t k = 0; k < dtp_.disjunctions.size(); ++k) {
      if (choice_[k] >= 0) continue;
      choice_[k] = met_alternative(k);
      set.push_back(k);
    }
    if (finish(result)) return true;
    for (const std::size_t k : set) choice_[k] = -1;
    return false;
  }

  /// Looks at the clock every 256 nodes only.
  [[nodiscard]] bool past_deadline() const {
    if (opt_.deadline.never() || (stats_.nodes & 255U) != 0) return false;
    return opt_.deadline.passed();
  }

  bool dfs(DtpResult& result, std::size_t depth = 0) {
    // Branch only where the earliest schedule of the decisions so far breaks
    // a disjunction (any solution meets one of its alternatives, so branching
    // there is complete); among those, the one with the fewest viable
    // alternatives. Disjunctions the earliest schedule already meets need no
    // decision: branching on them too made the search thrash.
    std::size_t best = dtp_.disjunctions.size();
    std::size_t best_count = std::numeric_limits<std::size_t>::max();
    std::size_t broken = dtp_.disjunctions.size();
    std::size_t broken_count = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = 0; k < dtp_.disjunctions.size(); ++k) {
      if (choice_[k] >= 0) continue;
      const auto& alts = dtp_.disjunctions[k].alternatives;
      std::size_t count = 0;
      int entailed_alt = -1;
      for (std::size_t a = 0; a < alts.size(); ++a) {
        if (holds(alts[a])) {
          entailed_alt = static_cast<int>(a);
          break;
        }
        if (viable(alts[a])) ++count;
      }
      if (entailed_alt >= 0) {
        choice_[k] = entailed_alt;
        decided_.push_back(k);
        ++stats_.entailed;
        continue;
      }
      if (count == 0) return false;
      if (count < best_count) {
        best_count = count;
        best = k;
      }
      if (count < broken_count && met_alternative(k) < 0) {
        broken_count = count;
        broken = k;
      }
    }
    if (best == dtp_.disjunctions.size()) return finish(result);
    if (broken != dtp_.disjunctions.size()) {
      best = broken;
    } else if (finish_by_earliest(result)) {
      return true;
    }
    const auto& alts = dtp_.disjunctions[best].alternatives;
    // One saved matrix per depth, kept between visits: a fresh n×n copy per
    // node cost more in allocation (page faults) than the search itself.
    // (saved_ is sized once: a reference into it must outlive the recursion.)
    std::vector<Bound>& saved = saved_[depth];
    saved = dist_;
    const std::size_t decided_mark = decided_.size();
    for (std::size_t a = 0; a < alts.size(); ++a) {
      if (!viable(alts[a])) {
        ++stats_.pruned;
        continue;
      }
      if ((opt_.node_limit > 0 && stats_.nodes >= opt_.node_limit) || past_deadline()) {
        limit_hit_ = true;
        return false;
      }
      ++stats_.nodes;
      choice_[best] = static_cast<int>(a);
      bool ok = true;
      for (const DifferenceConstraint& c : alts[a]) ok = ok && add(c);
      if (ok && dfs(result, depth + 1)) return true;
      if (limit_hit_) return false;
      ++stats_.backtracks;
      dist_ = saved;
      for (std::size_t d = decided_mark; d < decided_.size(); ++d) choice_[decided_[d]] = -1;
      decided_.resize(decided_mark);
    }
    choice_[best] = -1;
    return false;
  }

  /// Every disjunction decided: the earliest schedule of the chosen STN.
  bool finish(DtpResult& result) {
    Stn stn;
    stn.nodes = dtp_.nodes;
    stn.constraints = dtp_.always;
    for (std::size_t k = 0; k < dtp_.disjunctions.size(); ++k) {
      const auto& alt = dtp_.disjunctions[k].alternatives[static_cast<std::size_t>(choice_[k])];
      stn.constraints.insert(stn.constraints.end(), alt.begin(), alt.end());
    }
    StnResult s = solve_stn(stn, opt_.max_gap);
    const bool strict = std::any_of(stn.constraints.begin(), stn.constraints.end(),
                                    [](const DifferenceConstraint& c) { return c.strict; });
    if (!s.consistent || (strict && s.gap < opt_.min_gap)) return false;
    result.times = std::move(s.times);
    result.gap = s.gap;
    result.choice = choice_;
    return true;
  }

  const Dtp& dtp_;
  const DtpOptions& opt_;
  std::size_t n_;
  std::vector<Bound> dist_;
  std::vector<std::vector<Bound>> saved_;  // dist_ before each depth's branch
  std::vector<int> choice_;
  std::vector<std::size_t> decided_;  // disjunctions decided by entailment, in order
  DtpStats stats_;
  bool limit_hit_ = false;
};

}  // namespace

DtpResult solve_dtp(const Dtp& dtp, const DtpOptions& options) { return Search(dtp, options).run(); }

}  // namespace coba::temporal
