#include "coba/temporal/path_consistency.hpp"

namespace coba::temporal {

PathConsistency::PathConsistency(Network& net, ProofTracer* tracer)
    : net_(net),
      tracer_(tracer),
      alg_(algebra()),
      n_(net.size()),
      all_intervals_(net.all_intervals()),
      buckets_(14),
      queued_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0),
      lowest_bucket_(14) {}

void PathConsistency::push(int i, int j) {
  if (i > j) std::swap(i, j);
  const auto key = static_cast<std::uint32_t>(i * n_ + j);
  // A queued edge whose relation shrank is pushed again into its new bucket;
  // the stale entry is skipped when popped (queued_ is cleared by then).
  const int size = net_.at(i, j).size();
  if (queued_[key] == 0) {
    queued_[key] = 1;
    ++queued_count_;
  }
  buckets_[static_cast<std::size_t>(size)].push_back(key);
  if (size < lowest_bucket_) lowest_bucket_ = size;
}

bool PathConsistency::pop(int& i, int& j) {
  while (queued_count_ > 0) {
    while (buckets_[static_cast<std::size_t>(lowest_bucket_)].empty()) ++lowest_bucket_;
    auto& bucket = buckets_[static_cast<std::size_t>(lowest_bucket_)];
    const std::uint32_t key = bucket.back();
    bucket.pop_back();
    if (queued_[key] == 0) continue;
    i = static_cast<int>(key / static_cast<std::uint32_t>(n_));
    j = static_cast<int>(key % static_cast<std::uint32_t>(n_));
    if (net_.at(i, j).size() != lowest_bucket_) continue;  // stale: a smaller entry exists
    queued_[key] = 0;
    --queued_count_;
    return true;
  }
  lowest_bucket_ = 14;
  return false;
}

void PathConsistency::clear_queue() {
  for (auto& bucket : buckets_) {
    for (const std::uint32_t key : bucket) queued_[key] = 0;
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
  net_.relations[ui * n + uj] = rel;
  net_.relations[uj * n + ui] =
      all_intervals_ ? alg_.converse(rel, kIntervalInterval) : alg_.converse(rel, net_.pair(i, j));
  ++stats_.revisions;
}

void PathConsistency::undo(std::size_t mark) {
  const auto n = static_cast<std::size_t>(n_);
  while (trail_.size() > mark) {
    const TrailEntry e = trail_.back();
    trail_.pop_back();
    net_.relations[std::size_t{e.i} * n + e.j] = e.old;
    net_.relations[std::size_t{e.j} * n + e.i] =
        alg_.converse(e.old, net_.pair(static_cast<int>(e.i), static_cast<int>(e.j)));
  }
}

template <bool kAllIntervals>
PcOutcome PathConsistency::propagate() {
  const auto n = static_cast<std::size_t>(n_);
  Relation* const rel = net_.relations.data();
  const bool skip_universal = alg_.universal_absorbs();
  int i = 0, j = 0;
  while (pop(i, j)) {
    ++stats_.edges_processed;
    const Relation rij = rel[static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j)];
    const Relation rji = rel[static_cast<std::size_t>(j) * n + static_cast<std::size_t>(i)];
    Relation* const row_i = rel + static_cast<std::size_t>(i) * n;
    Relation* const row_j = rel + static_cast<std::size_t>(j) * n;
    const Sort si = net_.sorts[static_cast<std::size_t>(i)];
    const Sort sj = net_.sorts[static_cast<std::size_t>(j)];
    for (int k = 0; k < n_; ++k) {
      if (k == i || k == j) continue;
      const Sort sk = kAllIntervals ? Sort::Interval : net_.sorts[static_cast<std::size_t>(k)];
      Relation rik = row_i[k];
      const Relation rjk = row_j[k];
      // R_ik ← R_ik ∩ (R_ij ∘ R_jk)
      if (!(skip_universal && rjk == Relation::universal({sj, sk}))) {
        const Relation via = kAllIntervals ? alg_.compose_allen(rij, rjk) : alg_.compose(rij, rjk, {si, sj, sk});
        const Relation narrowed = rik & via;
        if (narrowed != rik) {
          set(i, k, narrowed);
          if (tracer_ != nullptr) tracer_->revise(i, k, j, narrowed);
          if (narrowed.empty()) {
            clear_queue();
            return {false, i, k};
          }
          push(i, k);
          rik = narrowed;
        }
      }
      // R_jk ← R_jk ∩ (R_ji ∘ R_ik)
      if (!(skip_universal && rik == Relation::universal({si, sk}))) {
        const Relation via = kAllIntervals ? alg_.compose_allen(rji, rik) : alg_.compose(rji, rik, {sj, si, sk});
        const Relation narrowed = rjk & via;
        if (narrowed != rjk) {
          set(j, k, narrowed);
          if (tracer_ != nullptr) tracer_->revise(j, k, i, narrowed);
          if (narrowed.empty()) {
            clear_queue();
            return {false, j, k};
          }
          push(j, k);
        }
      }
    }
  }
  return {};
}

PcOutcome PathConsistency::close() {
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      const Relation r = net_.at(i, j);
      if (r.empty()) return {false, i, j};
      if (!alg_.universal_absorbs() || r != Relation::universal(net_.pair(i, j))) push(i, j);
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
