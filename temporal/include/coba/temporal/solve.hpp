// Consistency of a QCN, decided completely.
//
// Backtracking over ORD-Horn splits (Nebel): only edges whose label is not
// ORD-Horn are split, each branch is closed by incremental path consistency,
// and a node whose split edges are all ORD-Horn is consistent (path
// consistency decides ORD-Horn networks). A consistent network is then
// realised as integer endpoints: the endpoint order implied by the labels'
// projections is sorted topologically, and the result is checked against every
// label; an edge it does not satisfy is split into basic relations and the
// search goes on, so the answer never rests on the theorem alone.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/semantics.hpp"
#include "coba/temporal/tracer.hpp"

namespace coba::temporal {

enum class SolveStatus { Consistent, Inconsistent, Unknown };

[[nodiscard]] const char* to_string(SolveStatus status);

/// Cores that searches running at the same time share (solve_many): a
/// search starts its worker thread only with a core taken from here, and
/// gives it back when it ends. A search that has run long asks for one
/// (ask()); solve_many then lends it the core of the next thread that
/// finishes a network, rather than start another; and of two long searches
/// asking, the one of higher rank pauses (its clock stopped) and lends its
/// thread's core to the other until that one ends. Thread-safe.
class CorePool {
 public:
  explicit CorePool(int free_cores) : free_(free_cores) {}
  /// Takes a core if one is free.
  bool try_take() {
    int free = free_.load(std::memory_order_relaxed);
    while (free > 0) {
      if (free_.compare_exchange_weak(free, free - 1, std::memory_order_acq_rel)) return true;
    }
    return false;
  }
  void give_back() { free_.fetch_add(1, std::memory_order_acq_rel); }
  [[nodiscard]] bool any_free() const { return free_.load(std::memory_order_relaxed) > 0; }
  /// A search of rank `rank` waits for a core (once, until it takes one or
  /// ends: withdraw(rank)).
  void ask(std::size_t rank) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ranks_.insert(rank);
    asking_.fetch_add(1, std::memory_order_acq_rel);
  }
  /// Ends ask(rank); a rank that is not asking is left alone.
  void withdraw(std::size_t rank) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = ranks_.find(rank);
    if (it == ranks_.end()) return;
    ranks_.erase(it);
    asking_.fetch_sub(1, std::memory_order_acq_rel);
  }
  [[nodiscard]] bool anyone_asking() const { return asking_.load(std::memory_order_acquire) > 0; }
  /// True when a search of lower rank than `rank` is asking too.
  [[nodiscard]] bool outranked(std::size_t rank) const {
    if (asking_.load(std::memory_order_acquire) < 2) return false;
    const std::lock_guard<std::mutex> lock(mutex_);
    return !ranks_.empty() && *ranks_.begin() < rank;
  }

 private:
  std::atomic<int> free_;
  std::atomic<int> asking_{0};
  mutable std::mutex mutex_;  // guards ranks_
  std::multiset<std::size_t> ranks_;
};

struct SolveOptions {
  std::uint64_t node_limit = 0;  ///< 0: none. Nodes are split decisions.
  double time_limit_s = 0.0;     ///< 0: none.
  /// The search stops, as at its time limit ("stopped"), once *stop is true
  /// (a caller's interrupt); it outlives the call. nullptr: none.
  const std::atomic<bool>* stop = nullptr;
  /// Split every remaining edge into basic relations instead of realising the
  /// ORD-Horn closure directly (slow; tests compare the two).
  bool realise_by_splitting_only = false;
  /// Restart the search on a Luby schedule of backtracks (keeping what the
  /// conflicts taught the variable order). Complete either way.
  bool restarts = true;
  /// Backtracks per unit of the Luby schedule (>= 1).
  std::uint64_t restart_unit = 64;
  /// Learn a nogood per split of the path at every restart (the pieces it
  /// refuted there, under the decisions above it) and prune with them, so no
  /// descent searches a refuted subtree again. Needs restarts. A traced proof
  /// keeps each abandoned tree as a lemma and cites its nogoods.
  bool nogoods = true;
  /// Min-conflicts local search for a realisation (local_search.hpp),
  /// working on the root closure; it can only find solutions, never refute.
  /// It joins at the first restart or once the search has run 20 ms,
  /// whichever comes first (without restarts: at once), so networks the tree
  /// search decides quickly do not pay for it.
  bool local_search = true;
  /// 1: the local search and the tree search take turns in one thread (the
  /// local search gets half the time). 2 or more: a worker thread beside the
  /// tree search (a portfolio) runs the second search (second_search_s),
  /// then the local search, which hands the tree search fresh phases at
  /// every restart; whichever decides first ends the solve. Same answers
  /// either way; a second core halves the wall time of networks where both
  /// are needed.
  int threads = 1;
  /// With threads >= 2 and restarts, and no proof being traced: before the
  /// local search, the worker thread runs a second tree search for up to
  /// this many seconds (0: none), from the root closure, with half the
  /// restart unit and no local search. Whichever search decides first
  /// answers. Run times of one search are heavy-tailed and two Luby
  /// schedules part ways at the first restart, so the first of two answers
  /// comes much sooner than one's (A(100, 9.5, 6.5), 200 networks: the sum
  /// of the faster of the two is 5.2 s, against 9.2 and 10.8 s for each);
  /// after the budget, the local search's phases are worth more (A(500)).
  double second_search_s = 0.1;
  /// With threads >= 2: where the worker's core comes from. Null: the worker
  /// always starts. Else only with a core taken from the pool — at the join
  /// if one is free (if not, the local search takes turns in this thread),
  /// or at any later node once one comes free.
  CorePool* cores = nullptr;
  /// This search's rank in `cores` (solve_many: its network's index).
  std::size_t pool_rank = 0;
  /// Triangles revised during search: Chordal (partial path consistency on a
  /// chordal completion; cheap nodes) or Complete (classic PC; stronger
  /// pruning, dearer nodes).
  PcScope scope = PcScope::Chordal;
};

struct SolveStats {
  std::uint64_t nodes = 0;         ///< split decisions (branches tried)
  std::uint64_t backtracks = 0;    ///< branches refuted
  std::uint64_t restarts = 0;
  std::uint64_t nogoods = 0;          ///< nogoods learnt at restarts
  std::uint64_t nogood_prunings = 0;  ///< labels a completed nogood narrowed
  std::uint64_t scope_edges = 0;   ///< edges of the chordal completion searched over
  std::uint64_t widenings = 0;     ///< times the search fell back to the complete graph
  std::uint64_t local_search_moves = 0;
  bool found_by_local_search = false;  ///< Consistent, and the local search (not the tree search) realised it
  /// The second search of the portfolio decided (the other counts are its own).
  bool decided_by_second_search = false;
  std::uint64_t split_edges = 0;   ///< edges not ORD-Horn after the first closure
  std::uint64_t realisation_attempts = 0;
  std::uint64_t basic_splits = 0;  ///< edges split into basics during realisation
  PcStats pc;
  double seconds = 0.0;
};

/// Result of solve(). Invariants: Consistent ⇒ endpoints.size() == n and they
/// satisfy every input relation; Inconsistent ⇒ the tracer (if any) received
/// a complete refutation; Unknown ⇒ `reason` says which limit stopped it.
struct SolveResult {
  SolveStatus status = SolveStatus::Unknown;
  std::vector<Endpoints> endpoints;
  std::string reason;
  SolveStats stats;
};

[[nodiscard]] SolveResult solve(const Network& input, const SolveOptions& options = {},
                                ProofTracer* tracer = nullptr);

/// Decides `count` networks, options.threads at a time: each runs on one
/// core, and a search whose worker finds a core left idle (no network is
/// left to start) takes it. `make(index, out)` fills network `index` (called
/// on a worker thread, one index at a time per thread); `done(index, net,
/// result)` is called on the calling thread for each network in index order,
/// as soon as it and every one before it are decided. An exception from
/// `make` or `solve` is rethrown here, in its network's turn. No tracer: a
/// proof follows one search at a time (use solve() in a loop).
void solve_many(std::size_t count, const std::function<void(std::size_t, Network&)>& make,
                const SolveOptions& options,
                const std::function<void(std::size_t, const Network&, const SolveResult&)>& done);

/// The scenario realised by endpoints: every pair's basic relation.
[[nodiscard]] Network scenario_of(const Network& input, const std::vector<Endpoints>& endpoints);

/// True when the endpoints fit the sorts and satisfy every relation of `net`.
[[nodiscard]] bool satisfies(const Network& net, const std::vector<Endpoints>& endpoints);

}  // namespace coba::temporal
