// Path consistency: R_ij ← R_ij ∩ (R_ik ∘ R_kj) to a fixpoint.
//
// An edge queue (PC-2 style) whose buckets are relation sizes, so the most
// constraining edge is processed first; processing edge (i,j) revises the 2(n-2)
// triangles through it, reading rows i and j only. Work follows the changes:
// after restrict() only what the restriction touches is propagated. A trail
// records every change so a search can undo to a mark without copying.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "coba/temporal/algebra.hpp"
#include "coba/temporal/network.hpp"
#include "coba/temporal/tracer.hpp"

namespace coba::temporal {

struct PcStats {
  std::uint64_t edges_processed = 0;  ///< queue pops
  std::uint64_t revisions = 0;        ///< relations actually narrowed
};

/// Outcome of propagation. Invariant: consistent, or (empty_i, empty_j) is an
/// edge whose relation is empty.
struct PcOutcome {
  bool consistent = true;
  int empty_i = -1;
  int empty_j = -1;
  int empty_via = -1;  ///< the k of the revision that emptied (i, j); -1 if none
};

/// Which triangles path consistency revises.
///  Complete: every triangle of the complete graph (classic PC; the closure
///    GQR computes).
///  Chordal: only triangles of a chordal completion of the constraint graph
///    (partial path consistency). The relations outside it stay universal.
///    For ORD-Horn networks it decides consistency just as PC does (ORD-Horn
///    has the patchwork property), at a cost that follows the sparse graph
///    instead of n².
enum class PcScope { Complete, Chordal };

class PathConsistency {
 public:
  /// Works on `net` in place; `net` must outlive the engine. A chordal scope
  /// triangulates the graph of `net`'s constrained pairs (min-degree
  /// elimination); later restrictions must stay on its edges.
  explicit PathConsistency(Network& net, ProofTracer* tracer = nullptr, PcScope scope = PcScope::Complete);
  /// Works on `net` with the scope another engine computed (scope_rows() of
  /// an engine over a network of the same size): no triangulation.
  PathConsistency(Network& net, ProofTracer* tracer, std::vector<std::uint64_t> scope_rows);

  /// Queues every constrained edge and propagates: the closure of the network.
  PcOutcome close();
  /// R_ij ← R_ij ∩ rel, then propagates from that edge only.
  PcOutcome restrict(int i, int j, Relation rel);

  /// Trail: changes since mark() are undone by undo(mark). Recording is on
  /// only while enabled (search turns it on; a one-shot closure does not).
  void set_trail(bool enabled) { trail_enabled_ = enabled; }
  [[nodiscard]] std::size_t mark() const { return trail_.size(); }
  void undo(std::size_t mark);
  /// The edge the trail entry at `index` (< mark()) changed, as it was set
  /// (either order): a search reacts to what a propagation narrowed.
  [[nodiscard]] std::pair<int, int> changed_edge(std::size_t index) const {
    return {static_cast<int>(trail_[index].i), static_cast<int>(trail_[index].j)};
  }

  [[nodiscard]] const PcStats& stats() const { return stats_; }
  /// True when (i, j) is an edge of the graph whose triangles are revised.
  [[nodiscard]] bool in_scope(int i, int j) const;
  /// Number of edges i < j in scope (n(n-1)/2 for the complete graph).
  [[nodiscard]] std::size_t scope_edges() const;
  /// Row i, bit k: (i, k) in scope; empty for the complete graph.
  [[nodiscard]] const std::vector<std::uint64_t>& scope_rows() const { return scope_; }
  /// Switches to the complete graph (from now on, classic PC).
  void widen_to_complete();
  [[nodiscard]] const Network& network() const { return net_; }

 private:
  struct TrailEntry {
    std::uint32_t i, j;
    Relation old;
  };
  void push(int i, int j);
  [[nodiscard]] bool is_queued(std::uint32_t key) const { return ((queued_[key / 64] >> (key % 64)) & 1U) != 0; }
  bool pop(int& i, int& j);
  void clear_queue();
  template <bool kAllIntervals>
  PcOutcome propagate();
  void set(int i, int j, Relation rel);
  // The hot path of propagate<true>, inlined: `old` (the relation now) is
  // strictly narrowed to `rel`, both intervals, so only a universal `old`
  // changes which pairs are constrained.
  void set_interval(int i, int j, Relation old, Relation rel) {
    const auto n = static_cast<std::size_t>(n_);
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    if (trail_enabled_) trail_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), old});
    if (old == allen::kUniversal) mark_constrained(i, j, true);
    net_.relations[ui * n + uj] = rel;
    net_.relations[uj * n + ui] = alg_.converse(rel, kIntervalInterval);
    ++stats_.revisions;
  }
  // push(i, j) for an edge whose relation has `size` basic relations. A
  // queued edge whose relation shrank is pushed again into its new bucket;
  // the stale entry is skipped when popped (queued_ is cleared by then).
  void push_sized(int i, int j, int size) {
    if (i > j) std::swap(i, j);
    const auto key = static_cast<std::uint32_t>(i * n_ + j);
    if (!is_queued(key)) {
      queued_[key / 64] |= std::uint64_t{1} << (key % 64);
      ++queued_count_;
    }
    buckets_[static_cast<std::size_t>(size)].push_back(key);
    if (size < lowest_bucket_) lowest_bucket_ = size;
  }
  void mark_constrained(int i, int j, bool constrained) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const std::uint64_t bit_j = std::uint64_t{1} << (uj % 64), bit_i = std::uint64_t{1} << (ui % 64);
    if (constrained) {
      constrained_[ui * words_ + uj / 64] |= bit_j;
      constrained_[uj * words_ + ui / 64] |= bit_i;
    } else {
      constrained_[ui * words_ + uj / 64] &= ~bit_j;
      constrained_[uj * words_ + ui / 64] &= ~bit_i;
    }
  }
  [[nodiscard]] Relation universal_of(int i, int j) const {
    return all_intervals_ ? allen::kUniversal : Relation::universal(net_.pair(i, j));
  }
  void triangulate();

  Network& net_;
  ProofTracer* tracer_;
  const Algebra& alg_;
  int n_;
  bool all_intervals_;
  bool trail_enabled_ = false;
  std::vector<TrailEntry> trail_;
  std::vector<std::vector<std::uint32_t>> buckets_;  // by relation size: edge i*n+j, i<j
  std::vector<std::uint64_t> queued_;                // bit per edge i*n+j, i<j
  int lowest_bucket_ = 0;
  std::size_t queued_count_ = 0;
  // Row i, bit k: R_ik is not universal. Triangles through (i,j) where both
  // R_ik and R_jk are universal cannot narrow anything (U ∘ r = U), so
  // processing (i,j) visits only the k set in row i or row j.
  std::size_t words_ = 0;
  std::vector<std::uint64_t> constrained_;
  // Row i, bit k: (i, k) is in scope. Empty for the complete graph.
  bool complete_ = true;
  std::vector<std::uint64_t> scope_;
  PcStats stats_;
};

/// One-shot closure of `net` in place.
PcOutcome enforce_path_consistency(Network& net, ProofTracer* tracer = nullptr,
                                   PcStats* stats = nullptr);

}  // namespace coba::temporal
