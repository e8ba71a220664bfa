#include "coba/temporal/path_consistency.hpp"

#include <bit>
#include <stdexcept>

namespace coba::temporal {

PathConsistency::PathConsistency(Network& net, ProofTracer* tracer, PcScope scope)
    : net_(net),
      tracer_(tracer),
      alg_(algebra()),
      n_(net.size()),
      all_intervals_(net.all_intervals()),
      buckets_(14),
      queued_((static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_) + 63) / 64, 0),
      lowest_bucket_(14),
      words_((static_cast<std::size_t>(n_) + 63) / 64),
      constrained_(static_cast<std::size_t>(n_) * words_, 0) {
  // Skipping universal relations is sound only because U ∘ r = U for every
  // non-empty r, a property of the derived tables (checked by the tests).
  if (!alg_.universal_absorbs()) throw std::logic_error("path consistency: U ∘ r != U in the derived algebra");
  for (int i = 0; i < n_; ++i) {
    const Relation* row = net_.relations.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(n_);
    for (int j = i + 1; j < n_; ++j) {
      if (row[j] != universal_of(i, j)) mark_constrained(i, j, true);
    }
  }
  if (scope == PcScope::Chordal) triangulate();
}

PathConsistency::PathConsistency(Network& net, ProofTracer* tracer, std::vector<std::uint64_t> scope_rows)
    : PathConsistency(net, tracer, PcScope::Complete) {
  if (scope_rows.empty()) return;
  if (scope_rows.size() != constrained_.size()) throw std::invalid_argument("path consistency: scope of another size");
  complete_ = false;
  scope_ = std::move(scope_rows);
}

// Chordal completion by min-degree elimination: eliminating a vertex joins
// its remaining neighbours pairwise (the fill edges).
void PathConsistency::triangulate() {
  complete_ = false;
  scope_ = constrained_;
  const auto n = static_cast<std::size_t>(n_);
  std::vector<std::uint64_t> alive(words_, 0);
  for (std::size_t v = 0; v < n; ++v) alive[v / 64] |= std::uint64_t{1} << (v % 64);
  std::vector<std::uint64_t> remaining = scope_;  // adjacency among the not yet eliminated
  auto degree_of = [&](std::size_t v) {
    int d = 0;
    for (std::size_t w = 0; w < words_; ++w) d += std::popcount(remaining[v * words_ + w] & alive[w]);
    return d;
  };
  std::vector<int> degree(n);
  for (std::size_t v = 0; v < n; ++v) degree[v] = degree_of(v);
  std::vector<char> done(n, 0);
  std::vector<std::size_t> neighbours;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v] == 0 && (best == n || degree[v] < degree[best])) best = v;
    }
    done[best] = 1;
    alive[best / 64] &= ~(std::uint64_t{1} << (best % 64));
    neighbours.clear();
    for (std::size_t w = 0; w < words_; ++w) {
      for (std::uint64_t word = remaining[best * words_ + w] & alive[w]; word != 0; word &= word - 1) {
        neighbours.push_back(w * 64 + static_cast<std::size_t>(std::countr_zero(word)));
      }
    }
    for (const std::size_t a : neighbours) {
      for (const std::size_t b : neighbours) {
        if (a >= b) continue;
        const std::uint64_t bit_b = std::uint64_t{1} << (b % 64), bit_a = std::uint64_t{1} << (a % 64);
        if ((remaining[a * words_ + b / 64] & bit_b) != 0) continue;
        remaining[a * words_ + b / 64] |= bit_b;
        remaining[b * words_ + a / 64] |= bit_a;
        scope_[a * words_ + b / 64] |= bit_b;
        scope_[b * words_ + a / 64] |= bit_a;
      }
    }
    for (const std::size_t a : neighbours) degree[a] = degree_of(a);
  }
}

bool PathConsistency::in_scope(int i, int j) const {
  if (i == j) return false;
  if (complete_) return true;
  const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
  return ((scope_[ui * words_ + uj / 64] >> (uj % 64)) & 1U) != 0;
}

std::size_t PathConsistency::scope_edges() const {
  const auto n = static_cast<std::size_t>(n_);
  if (complete_) return n * (n - 1) / 2;
  std::size_t count = 0;
  for (const std::uint64_t w : scope_) count += static_cast<std::size_t>(std::popcount(w));
  return count / 2;
}

void PathConsistency::widen_to_complete() {
  complete_ = true;
  scope_.clear();
}

void PathConsistency::push(int i, int j) { push_sized(i, j, net_.at(i, j).size()); }

bool PathConsistency::pop(int& i, int& j) {
  while (queued_count_ > 0) {
    while (buckets_[static_cast<std::size_t>(lowest_bucket_)].empty()) ++lowest_bucket_;
    auto& bucket = buckets_[static_cast<std::size_t>(lowest_bucket_)];
    const std::uint32_t key = bucket.back();
    bucket.pop_back();
    if (!is_queued(key)) continue;
    i = static_cast<int>(key / static_cast<std::uint32_t>(n_));
    j = static_cast<int>(key % static_cast<std::uint32_t>(n_));
    if (net_.at(i, j).size() != lowest_bucket_) continue;  // stale: a smaller entry exists
    queued_[key / 64] &= ~(std::uint64_t{1} << (key % 64));
    --queued_count_;
    return true;
  }
  lowest_bucket_ = 14;
  return false;
}

void PathConsistency::clear_queue() {
  for (auto& bucket : buckets_) {
    for (const std::uint32_t key : bucket) queued_[key / 64] &= ~(std::uint64_t{1} << (key % 64));
    bucket.clear();
  }
  queued_count_ = 0;
  lowest_bucket_ = 14;
}

void PathConsistency::set(int i, int j, Relation rel) {
  const auto n = static_cast<std::size_t>(n_);
  const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
  if (trail_enabled_) {
    trail_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), net_.relations[ui * n + uj]});
  }
  const Relation universal = Relation::universal(net_.pair(i, j));
  if ((net_.relations[ui * n + uj] == universal) != (rel == universal)) mark_constrained(i, j, rel != universal);
  net_.relations[ui * n + uj] = rel;
  net_.relations[uj * n + ui] =
      all_intervals_ ? alg_.converse(rel, kIntervalInterval) : alg_.converse(rel, net_.pair(i, j));
  ++stats_.revisions;
}

void PathConsistency::undo(std::size_t mark) {
  const auto n = static_cast<std::size_t>(n_);
  Relation* const rel = net_.relations.data();
  while (trail_.size() > mark) {
    const TrailEntry e = trail_.back();
    trail_.pop_back();
    const auto i = static_cast<int>(e.i), j = static_cast<int>(e.j);
    const SortPair pair = all_intervals_ ? kIntervalInterval : net_.pair(i, j);
    const Relation universal = universal_of(i, j);
    Relation& now = rel[std::size_t{e.i} * n + e.j];
    if ((now == universal) != (e.old == universal)) mark_constrained(i, j, e.old != universal);
    now = e.old;
    rel[std::size_t{e.j} * n + e.i] = alg_.converse(e.old, pair);
  }
}

template <bool kAllIntervals>
PcOutcome PathConsistency::propagate() {
  const auto n = static_cast<std::size_t>(n_);
  Relation* const rel = net_.relations.data();
  // All intervals: R_ij ∘ · and R_ji ∘ · are composed with every triangle's
  // relations, so their rows are built once per edge (two look-ups each
  // instead of four; A(100, 9.5, 6.5) visits about 40 triangles an edge).
  AllenLeft left_ij, left_ji;
  int i = 0, j = 0;
  while (pop(i, j)) {
    ++stats_.edges_processed;
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const Relation rij = rel[ui * n + uj];
    const Relation rji = rel[uj * n + ui];
    if constexpr (kAllIntervals) {
      alg_.allen_left(rij, left_ij);
      alg_.allen_left(rji, left_ji);
    }
    Relation* const row_i = rel + ui * n;
    Relation* const row_j = rel + uj * n;
    const Sort si = net_.sorts[ui];
    const Sort sj = net_.sorts[uj];
    const std::uint64_t* const bits_i = constrained_.data() + ui * words_;
    const std::uint64_t* const bits_j = constrained_.data() + uj * words_;
    const std::uint64_t* const scope_i = complete_ ? nullptr : scope_.data() + ui * words_;
    const std::uint64_t* const scope_j = complete_ ? nullptr : scope_.data() + uj * words_;
    for (std::size_t w = 0; w < words_; ++w) {
      // Only k with R_ik or R_jk constrained (and, in a chordal scope, both
      // edges in it), other than i and j; a bit set while this word is
      // processed belongs to the k being processed, so reading the word once
      // is enough.
      std::uint64_t candidates = bits_i[w] | bits_j[w];
      if (!complete_) candidates &= scope_i[w] & scope_j[w];
      if (w == ui / 64) candidates &= ~(std::uint64_t{1} << (ui % 64));
      if (w == uj / 64) candidates &= ~(std::uint64_t{1} << (uj % 64));
      for (std::uint64_t word = candidates; word != 0; word &= word - 1) {
        const int k = static_cast<int>(w * 64 + static_cast<std::size_t>(std::countr_zero(word)));
        const Sort sk = kAllIntervals ? Sort::Interval : net_.sorts[static_cast<std::size_t>(k)];
        // R_ak ← R_ak ∩ (R_ab ∘ R_bk): true when it emptied R_ak.
        auto narrow = [&](int a, int b, Relation r_ab, const AllenLeft& left_ab, Relation r_bk, Relation& r_ak,
                          Sort sa, Sort sb) {
          // Intervals: no test, as r ∘ U = U narrows nothing and a branch
          // on it is mispredicted more often than the look-ups cost.
          if (!kAllIntervals && r_bk == Relation::universal({sb, sk})) return false;
          const Relation via = kAllIntervals ? left_ab.compose(r_bk) : alg_.compose(r_ab, r_bk, {sa, sb, sk});
          const Relation narrowed = r_ak & via;
          if (narrowed == r_ak) return false;
          if constexpr (kAllIntervals) set_interval(a, k, r_ak, narrowed);
          else set(a, k, narrowed);
          if (tracer_ != nullptr) tracer_->revise(a, k, b, narrowed);
          r_ak = narrowed;
          if (narrowed.empty()) return true;
          if constexpr (kAllIntervals) push_sized(a, k, narrowed.size());
          else push(a, k);
          return false;
        };
        Relation rik = row_i[k];
        Relation rjk = row_j[k];
        if (narrow(i, j, rij, left_ij, rjk, rik, si, sj)) {
          clear_queue();
          return {false, i, k, j};
        }
        if (narrow(j, i, rji, left_ji, rik, rjk, sj, si)) {
          clear_queue();
          return {false, j, k, i};
        }
      }
    }
  }
  return {};
}

PcOutcome PathConsistency::close() {
  for (int i = 0; i < n_; ++i) {
    for (std::size_t w = 0; w < words_; ++w) {
      // Only constrained pairs can be empty or narrow anything.
      for (std::uint64_t word = constrained_[static_cast<std::size_t>(i) * words_ + w]; word != 0; word &= word - 1) {
        const int j = static_cast<int>(w * 64 + static_cast<std::size_t>(std::countr_zero(word)));
        if (j <= i) continue;
        if (net_.at(i, j).empty()) return {false, i, j};
        push(i, j);
      }
    }
  }
  return all_intervals_ ? propagate<true>() : propagate<false>();
}

PcOutcome PathConsistency::restrict(int i, int j, Relation rel) {
  const Relation old = net_.at(i, j);
  const Relation narrowed = old & rel;
  if (narrowed != old) {
    set(i, j, narrowed);
    if (narrowed.empty()) return {false, i, j};
    push(i, j);
  }
  return all_intervals_ ? propagate<true>() : propagate<false>();
}

PcOutcome enforce_path_consistency(Network& net, ProofTracer* tracer, PcStats* stats) {
  PathConsistency pc(net, tracer);
  const PcOutcome outcome = pc.close();
  if (stats != nullptr) *stats = pc.stats();
  return outcome;
}

}  // namespace coba::temporal
