#include "coba/temporal/solve.hpp"

#include "coba/temporal/local_search.hpp"
#include "nogood_store.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace coba::temporal {

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Consistent: return "consistent";
    case SolveStatus::Inconsistent: return "inconsistent";
    case SolveStatus::Unknown: return "unknown";
  }
  return "?";
}

bool satisfies(const Network& net, const std::vector<Endpoints>& endpoints) {
  if (endpoints.size() != net.sorts.size()) return false;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      const int b = basic_between(net.pair(i, j), endpoints[static_cast<std::size_t>(i)],
                                  endpoints[static_cast<std::size_t>(j)]);
      if (b < 0 || !net.at(i, j).has(b)) return false;
    }
  }
  return true;
}

Network scenario_of(const Network& input, const std::vector<Endpoints>& endpoints) {
  Network out = make_network(input.sorts, input.name);
  for (int i = 0; i < input.size(); ++i) {
    for (int j = i + 1; j < input.size(); ++j) {
      const int b = basic_between(input.pair(i, j), endpoints[static_cast<std::size_t>(i)],
                                  endpoints[static_cast<std::size_t>(j)]);
      assign(out, i, j, b < 0 ? Relation{} : Relation::basic(b));
    }
  }
  return out;
}

namespace {

using Edge = std::pair<int, int>;

// Realises a path-consistent network as endpoints: the order forced by the
// labels' endpoint projections, extended to a total order (distinct
// components get distinct values). Returns the pairs whose label the result
// violates; empty means `out` satisfies the network.
std::vector<Edge> realise(const Network& net, std::vector<Endpoints>& out) {
  const Algebra& alg = algebra();
  const int n = net.size();
  const int points = 2 * n;  // endpoint 2v is v-, 2v+1 is v+
  std::vector<int> parent(static_cast<std::size_t>(points));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  };
  auto unite = [&](int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); };

  constexpr unsigned kLess = 1, kEqual = 2, kGreater = 4;
  auto endpoint = [](int v, unsigned q, bool second) {
    // q: (x-,y-), (x-,y+), (x+,y-), (x+,y+)
    const unsigned side = second ? (q & 1U) : (q >> 1U);
    return 2 * v + static_cast<int>(side);
  };
  for (int v = 0; v < n; ++v) {
    if (net.sorts[static_cast<std::size_t>(v)] == Sort::Point) unite(2 * v, 2 * v + 1);
  }
  for (int u = 0; u < n; ++u) {
    for (int v = u + 1; v < n; ++v) {
      const std::uint16_t proj = alg.endpoint_projection(net.at(u, v), net.pair(u, v));
      for (unsigned q = 0; q < 4; ++q) {
        if (((proj >> (3 * q)) & 7U) == kEqual) unite(endpoint(u, q, false), endpoint(v, q, true));
      }
    }
  }

  // Order edges between components: a -> b means a <= b (strict if flagged).
  struct Arc {
    int from, to;
    bool strict;
  };
  std::vector<Arc> arcs;
  for (int v = 0; v < n; ++v) {
    if (net.sorts[static_cast<std::size_t>(v)] == Sort::Interval) arcs.push_back({find(2 * v), find(2 * v + 1), true});
  }
  for (int u = 0; u < n; ++u) {
    for (int v = u + 1; v < n; ++v) {
      const std::uint16_t proj = alg.endpoint_projection(net.at(u, v), net.pair(u, v));
      for (unsigned q = 0; q < 4; ++q) {
        const unsigned m = (proj >> (3 * q)) & 7U;
        const int a = find(endpoint(u, q, false)), b = find(endpoint(v, q, true));
        if (m == kEqual || a == b) continue;
        if ((m & kGreater) == 0) arcs.push_back({a, b, m == kLess});
        else if ((m & kLess) == 0) arcs.push_back({b, a, m == kGreater});
      }
    }
  }

  // Tarjan's strongly connected components (iterative) over the arcs.
  std::vector<int> head(static_cast<std::size_t>(points) + 1, 0);
  for (const Arc& a : arcs) ++head[static_cast<std::size_t>(a.from) + 1];
  std::partial_sum(head.begin(), head.end(), head.begin());
  std::vector<int> adj(arcs.size());
  {
    std::vector<int> fill(head.begin(), head.end() - 1);
    for (const Arc& a : arcs) adj[static_cast<std::size_t>(fill[static_cast<std::size_t>(a.from)]++)] = a.to;
  }
  std::vector<int> index(static_cast<std::size_t>(points), -1), low(static_cast<std::size_t>(points), 0),
      comp(static_cast<std::size_t>(points), -1);
  std::vector<int> stack, call, edge_pos(static_cast<std::size_t>(points), 0);
  std::vector<char> on_stack(static_cast<std::size_t>(points), 0);
  int counter = 0, components = 0;
  for (int root = 0; root < points; ++root) {
    if (find(root) != root || index[static_cast<std::size_t>(root)] >= 0) continue;
    call.push_back(root);
    index[static_cast<std::size_t>(root)] = low[static_cast<std::size_t>(root)] = counter++;
    stack.push_back(root);
    on_stack[static_cast<std::size_t>(root)] = 1;
    edge_pos[static_cast<std::size_t>(root)] = head[static_cast<std::size_t>(root)];
    while (!call.empty()) {
      const int v = call.back();
      const auto uv = static_cast<std::size_t>(v);
      if (edge_pos[uv] < head[uv + 1]) {
        const int w = adj[static_cast<std::size_t>(edge_pos[uv]++)];
        const auto uw = static_cast<std::size_t>(w);
        if (index[uw] < 0) {
          index[uw] = low[uw] = counter++;
          stack.push_back(w);
          on_stack[uw] = 1;
          edge_pos[uw] = head[uw];
          call.push_back(w);
        } else if (on_stack[uw] != 0) {
          low[uv] = std::min(low[uv], index[uw]);
        }
        continue;
      }
      call.pop_back();
      if (!call.empty()) {
        const auto up = static_cast<std::size_t>(call.back());
        low[up] = std::min(low[up], low[uv]);
      }
      if (low[uv] == index[uv]) {
        int w = -1;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[static_cast<std::size_t>(w)] = 0;
          comp[static_cast<std::size_t>(w)] = components;
        } while (w != v);
        ++components;
      }
    }
  }
  // Tarjan numbers components in reverse topological order.
  out.assign(static_cast<std::size_t>(n), Endpoints{});
  for (int v = 0; v < n; ++v) {
    out[static_cast<std::size_t>(v)] = {components - comp[static_cast<std::size_t>(find(2 * v))],
                                        components - comp[static_cast<std::size_t>(find(2 * v + 1))]};
  }

  std::vector<Edge> failing;
  for (int u = 0; u < n; ++u) {
    for (int v = u + 1; v < n; ++v) {
      const int b = basic_between(net.pair(u, v), out[static_cast<std::size_t>(u)], out[static_cast<std::size_t>(v)]);
      if (b < 0 || !net.at(u, v).has(b)) failing.emplace_back(u, v);
    }
  }
  return failing;
}

// The Luby sequence 1 1 2 1 1 2 4 1 1 2 1 1 2 4 8 ... (index from 1).
std::uint64_t luby(std::uint64_t i) {
  for (;;) {
    std::uint64_t k = 1;
    while ((std::uint64_t{1} << k) - 1 < i) ++k;
    if (i == (std::uint64_t{1} << k) - 1) return std::uint64_t{1} << (k - 1);
    i -= (std::uint64_t{1} << (k - 1)) - 1;
  }
}

class Search {
 public:
  // `cancel`: set by the search this one is the second search of, once it
  // needs no answer from this one any more.
  Search(const Network& input, const SolveOptions& options, ProofTracer* tracer,
         const std::atomic<bool>* cancel = nullptr)
      : net_(input), options_(options), tracer_(tracer), cancel_(cancel), pc_(net_, tracer, options.scope),
        alg_(algebra()) {}
  // A second search: from another search's root closure and its scope, so
  // neither the triangulation nor the closure is done again.
  Search(const Network& root_closure, std::vector<std::uint64_t> scope_rows, const SolveOptions& options,
         const std::atomic<bool>* cancel)
      : net_(root_closure), options_(options), tracer_(nullptr), cancel_(cancel),
        pc_(net_, nullptr, std::move(scope_rows)), alg_(algebra()), input_closed_(true) {}

  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;
  ~Search() { stop_worker(); }

  SolveResult run();

 private:
  struct Frame {
    int i = 0, j = 0;
    std::vector<Relation> pieces;
    std::size_t next = 0;
    std::size_t mark = 0;
    // Realisation frames work through a batch of edges that one realisation
    // attempt left unsatisfied; `batch_next` is where the next frame resumes.
    std::shared_ptr<const std::vector<Edge>> batch;
    std::size_t batch_next = 0;
  };

  bool limit_reached(SolveResult& result);
  // Runs the local search for up to `moves` moves and `seconds`; true when
  // it found endpoints, which are then in `result`.
  bool try_local_search(std::uint64_t moves, double seconds, SolveResult& result) {
    const auto begin = std::chrono::steady_clock::now();
    const bool found = local_->run(moves, seconds, cancel_);
    local_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    if (!found) return false;
    std::vector<Endpoints> endpoints = local_->solution();
    if (!satisfies(guide_, endpoints)) return false;
    result.status = SolveStatus::Consistent;
    result.endpoints = std::move(endpoints);
    result.stats.found_by_local_search = true;
    return true;
  }
  // Sets the helpers up at the root closure (root_, or net_ at the root):
  // the local search, given its first budget in this thread, or (with a
  // worker) the worker with the second search and the local search. True
  // when the local search realised the network here.
  bool join_helpers(SolveResult& result, bool with_worker);
  // A core for the worker: always, without a pool.
  bool take_core() {
    if (options_.cores == nullptr) return true;
    holds_core_ = options_.cores->try_take();
    if (holds_core_ && asking_) {
      options_.cores->withdraw(options_.pool_rank);
      asking_ = false;
    }
    return holds_core_;
  }
  bool holds_core_ = false;
  bool asking_ = false;  // asked the pool for a core, not yet taken one
  // A search that has run this long asks for the core of the next network
  // to end (large networks gain more from the worker than from a second
  // network beside them: n = 1000 at the phase transition, two at a time,
  // left 2 of 5 unknown at 30 s).
  static constexpr double kAskForCoreAfter = 0.2;  // seconds
  bool joined_ = false;
  // The root closure, kept when a worker will take it (threads >= 2), so
  // that joining it costs the tree search no restart. Else empty.
  Network root_;
  [[nodiscard]] bool may_start_worker() const { return !root_.sorts.empty(); }
  // At a node, with a pool: after kAskForCoreAfter ask it for a core, pause
  // for a search of lower rank that asks too, and start the worker once a
  // core is free.
  void share_cores();
  bool pick_ord_horn_split(Frame& frame);
  // Phases (edge i < j, row-major): the part of the label a solution is
  // believed to use — first the basic relation of the local search's last
  // configuration, then the last piece a branch on that edge survived with.
  // Pieces meeting the phase are tried first, so a restart returns to where
  // the search was, and the search is drawn to what the local search almost
  // satisfied. (Value order only: completeness and proofs are unaffected.)
  std::vector<Relation> phase_;
  void phases_from(const std::vector<Endpoints>& ends);
  void phases_from_local_search() { phases_from(local_->solution()); }

  // The portfolio (options.threads >= 2): a worker thread that first runs a
  // second tree search (second_search_options()) for up to
  // options.second_search_s, then the local search. The local search
  // publishes its configuration every kPublishMoves moves; the tree search
  // takes the newest one at each restart, and polls `found` at every node.
  // Only the worker touches local_ until stop_worker() joined it.
  struct Portfolio {
    std::atomic<bool> stop{false};
    std::atomic<bool> found{false};  // set (release) after `solution` or `second` is written
    std::vector<Endpoints> solution;  // the local search's, when it realised the network
    std::vector<std::uint64_t> scope;  // the tree search's at the root, for the second search
    // The second search's answer when it decided (status not Unknown), or
    // what it threw.
    SolveResult second;
    std::exception_ptr failure;
    std::mutex mutex;                // guards latest and fresh
    std::vector<Endpoints> latest;
    bool fresh = false;
    std::atomic<bool> published{false};  // set once the first configuration is in `latest`
  };
  static constexpr std::uint64_t kPublishMoves = 1U << 12;
  // Starts the worker; the local search's first configuration comes after
  // `first_moves` of its moves.
  void start_worker(std::uint64_t first_moves);
  void stop_worker();
  // True when the worker decided the network: `result` then holds the
  // answer (the second search's result, stats included, or the local
  // search's endpoints).
  bool worker_decided(SolveResult& result);
  // Whether this search runs a second one, and how: restart unit halved (two
  // Luby schedules of different units part ways at the first restart), no
  // local search, the budget's time limit. A proof can only follow one
  // search, so a traced search has none.
  [[nodiscard]] bool wants_second_search() const {
    return options_.threads >= 2 && options_.restarts && options_.second_search_s > 0.0 && tracer_ == nullptr &&
           cancel_ == nullptr;
  }
  [[nodiscard]] SolveOptions second_search_options() const;
  void phases_from_worker();
  std::unique_ptr<Portfolio> portfolio_;
  bool worker_checked_ = false;
  // Until the worker's first configuration: the tree search runs without
  // phases, and restarts to take them when they come.
  bool awaiting_first_phases_ = false;
  enum class Pick { Split, Realised, Refuted };
  Pick pick_basic_split(Frame& frame, SolveResult& result);

  Network net_;
  Network guide_;  // every pair the first closure constrains, with its label: the local search's network
  std::unique_ptr<LocalSearch> local_;
  double local_seconds_ = 0.0;
  // The local search's share of the time (one thread): once joined it makes
  // four moves per constrained pair, then runs at each restart until it has had this
  // fraction of the time. Half: with breakout weights it is what finds most
  // solutions of large tight networks, and the search follows its phases.
  static constexpr double kLocalShare = 0.5;
  static constexpr double kLocalSearchDelay = 0.02;  // seconds
  static constexpr double kSecondSearchDelay = 0.005;  // seconds
  // The time this search has run: paused time does not count (limits,
  // shares and stats are about the search, not the batch around it).
  [[nodiscard]] double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() - paused_seconds_;
  }
  double paused_seconds_ = 0.0;
  // Two long searches asked for a core and one of lower rank is among them:
  // this thread's core goes to the pool (for that one's worker) until none
  // of lower rank asks any more and a core is free again.
  void pause_for_higher_rank() {
    const auto begin = std::chrono::steady_clock::now();
    options_.cores->give_back();
    while (options_.cores->outranked(options_.pool_rank) || !options_.cores->try_take()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    paused_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  }
  SolveOptions options_;
  ProofTracer* tracer_;
  const std::atomic<bool>* cancel_;
  PathConsistency pc_;
  const Algebra& alg_;
  bool input_closed_ = false;  // net_ is a root closure already (a second search's)
  std::vector<Edge> candidates_;
  int lemmas_ = 0;  // restarts that learnt (each a lemma of the proof)
  // Refutation counts: per variable, and per edge (i < j, row-major).
  std::vector<double> conflicts_;
  std::vector<float> edge_weight_;
  // A refutation empties (i, j) through k: the triangle's three edges share the blame.
  void learn_conflict(const PcOutcome& outcome) {
    const int n = net_.size();
    auto bump = [&](int a, int b) {
      if (a < 0 || b < 0) return;
      if (a > b) std::swap(a, b);
      edge_weight_[static_cast<std::size_t>(a * n + b)] += 1.0F;
    };
    bump(outcome.empty_i, outcome.empty_j);
    bump(outcome.empty_i, outcome.empty_via);
    bump(outcome.empty_via, outcome.empty_j);
  }
  std::vector<Frame> frames_;

  // Nogoods learnt at restarts (nogood_store.hpp); null when not learning.
  std::unique_ptr<detail::NogoodStore> nogoods_;
  std::vector<detail::NogoodConsequence> fired_;
  // Cap on the conditions stored (memory): beyond it no nogood is added.
  static constexpr std::size_t kMaxNogoodConditions = std::size_t{1} << 22;
  // Before a restart: one nogood per frame of the path that has refuted pieces.
  void record_nogoods(std::vector<detail::LearntNogood>& out) const;
  // Applies the nogoods completed by the changes on the trail from `from` on
  // (and by their own consequences), to a fixpoint.
  PcOutcome apply_nogoods(std::size_t from, SolveStats& stats);
  // R ← R ∩ allowed for one consequence (traced), then propagates; a
  // consequence that already holds changes nothing.
  PcOutcome apply_consequence(const detail::NogoodConsequence& c, SolveStats& stats);

  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::thread worker_;  // last: joined (by stop_worker) before anything it uses goes
};

SolveOptions Search::second_search_options() const {
  SolveOptions second = options_;
  second.threads = 1;
  second.local_search = false;
  second.cores = nullptr;  // it runs on the worker's core
  second.restart_unit = std::max<std::uint64_t>(options_.restart_unit / 2, 1);
  const double left = options_.time_limit_s > 0.0 ? options_.time_limit_s - seconds_since_start() : 0.0;
  second.time_limit_s = left > 0.0 ? std::min(left, options_.second_search_s) : options_.second_search_s;
  return second;
}

void Search::start_worker(std::uint64_t first_moves) {
  portfolio_ = std::make_unique<Portfolio>();
  const bool second = wants_second_search() && may_start_worker();
  if (second) portfolio_->scope = pc_.scope_rows();
  const SolveOptions second_options = second_search_options();
  worker_ = std::thread([this, p = portfolio_.get(), first_moves, second, second_options] {
    if (second) {
      // On the root closure (root_), which this search no longer changes.
      try {
        Search search(root_, std::move(p->scope), second_options, &p->stop);
        SolveResult answer = search.run();
        if (answer.status != SolveStatus::Unknown) {
          p->second = std::move(answer);
          p->found.store(true, std::memory_order_release);
          return;
        }
      } catch (...) {
        p->failure = std::current_exception();
        p->found.store(true, std::memory_order_release);
        return;
      }
    }
    if (!local_) return;
    std::uint64_t moves = first_moves;
    while (!p->stop.load(std::memory_order_relaxed)) {
      const bool done = local_->run(moves, 0.0, &p->stop);
      moves = kPublishMoves;
      std::vector<Endpoints> ends = local_->solution();
      if (done) {
        p->solution = std::move(ends);
        p->found.store(true, std::memory_order_release);
        return;
      }
      {
        const std::lock_guard<std::mutex> lock(p->mutex);
        p->latest = std::move(ends);
        p->fresh = true;
      }
      p->published.store(true, std::memory_order_release);
    }
  });
}

void Search::stop_worker() {
  if (worker_.joinable()) {
    portfolio_->stop.store(true, std::memory_order_relaxed);
    worker_.join();
  }
  if (holds_core_) {
    options_.cores->give_back();
    holds_core_ = false;
  }
  if (asking_) {
    options_.cores->withdraw(options_.pool_rank);
    asking_ = false;
  }
}

bool Search::worker_decided(SolveResult& result) {
  if (worker_checked_ || !portfolio_ || !portfolio_->found.load(std::memory_order_acquire)) return false;
  worker_checked_ = true;  // a wrong claim (a bug) is checked once, then ignored
  if (portfolio_->failure) {
    stop_worker();
    std::rethrow_exception(portfolio_->failure);
  }
  if (portfolio_->second.status != SolveStatus::Unknown) {
    result = std::move(portfolio_->second);
    result.stats.decided_by_second_search = true;
    return true;
  }
  if (!satisfies(guide_, portfolio_->solution)) return false;
  result.status = SolveStatus::Consistent;
  result.endpoints = portfolio_->solution;
  result.stats.found_by_local_search = true;
  return true;
}

bool Search::join_helpers(SolveResult& result, bool with_worker) {
  joined_ = true;
  // Min-conflicts with breakout weights over every pair the closure
  // constrains: the input's pairs with their closed labels and the implied
  // relations of the closure (fill edges in a chordal scope). The implied
  // ones make each move dearer but guide it far better on tight networks
  // (A(500, 9.5, 6.5): 8 of 10 found within 2M moves, against 4 over the
  // input's pairs alone). It can only ever find solutions. The second
  // search starts from the same network.
  const Network& root = root_.sorts.empty() ? net_ : root_;
  guide_ = make_network(root.sorts, root.name);
  for (int i = 0; i < root.size(); ++i) {
    for (int j = i + 1; j < root.size(); ++j) {
      if (root.at(i, j) != Relation::universal(root.pair(i, j))) assign(guide_, i, j, root.at(i, j));
    }
  }
  if (options_.local_search) local_ = std::make_unique<LocalSearch>(guide_);
  const std::uint64_t first_moves = local_ ? 4 * local_->pairs() : 0;
  if (with_worker) {
    // The tree search goes on; the local search's first configuration
    // restarts it with its phases.
    start_worker(first_moves);
    awaiting_first_phases_ = options_.restarts && local_;
    return false;
  }
  if (!local_) return false;
  if (try_local_search(first_moves, 0.0, result)) return true;
  phases_from_local_search();
  return false;
}

void Search::share_cores() {
  if (!asking_ && seconds_since_start() >= kAskForCoreAfter) {
    options_.cores->ask(options_.pool_rank);
    asking_ = true;
  }
  if (asking_ && options_.cores->outranked(options_.pool_rank)) pause_for_higher_rank();
  if (joined_ && options_.cores->any_free() && take_core()) {
    // A core came free (no other network is left to start): the worker
    // takes the local search over, after a second search.
    start_worker(kPublishMoves);
    awaiting_first_phases_ = options_.restarts && local_ != nullptr;
  }
}

void Search::phases_from_worker() {
  std::vector<Endpoints> ends;
  {
    const std::lock_guard<std::mutex> lock(portfolio_->mutex);
    if (!portfolio_->fresh) return;
    portfolio_->fresh = false;
    ends.swap(portfolio_->latest);
  }
  phases_from(ends);
}

void Search::phases_from(const std::vector<Endpoints>& ends) {
  const auto n = static_cast<std::size_t>(net_.size());
  for (const auto& [i, j] : candidates_) {  // the only edges split in phase 1
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const int b = basic_between(net_.pair(i, j), ends[ui], ends[uj]);
    phase_[ui * n + uj] = b < 0 ? Relation{} : Relation::basic(b);
  }
}

bool Search::limit_reached(SolveResult& result) {
  if (options_.node_limit != 0 && result.stats.nodes >= options_.node_limit) {
    result.reason = "node limit reached";
    return true;
  }
  // Every node: a clock read costs tens of nanoseconds, a node of a large
  // network milliseconds (checking every 64th overshot a 0.1 s limit by
  // 0.3 s at n = 1000).
  if (options_.time_limit_s > 0.0 && seconds_since_start() >= options_.time_limit_s) {
    result.reason = "time limit reached";
    return true;
  }
  if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) {
    result.reason = "stopped";
    return true;
  }
  return false;
}

// Phase 1: fail first. The candidate (label not ORD-Horn) with the smallest
// label relative to how often it took part in a refutation (dom/wdeg style:
// the weight of the edge, and a little of its two variables'). Its pieces are
// tried in phase first (phase_), then least constraining first: those whose
// compositions are largest.
bool Search::pick_ord_horn_split(Frame& frame) {
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  const auto n = static_cast<std::size_t>(net_.size());
  for (const auto& [i, j] : candidates_) {
    const Relation r = net_.at(i, j);
    if (alg_.is_ord_horn(r, net_.pair(i, j))) continue;
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const double weight = 1.0 + edge_weight_[ui * n + uj] + 0.1 * (conflicts_[ui] + conflicts_[uj]);
    const double score = static_cast<double>(r.size()) / weight;
    if (score < best) {
      best = score;
      frame.i = i;
      frame.j = j;
      found = true;
    }
  }
  if (!found) return false;
  const SortPair pair = net_.pair(frame.i, frame.j);
  frame.pieces = alg_.ord_horn_split(net_.at(frame.i, frame.j), pair);
  std::stable_sort(frame.pieces.begin(), frame.pieces.end(), [&](Relation a, Relation b) {
    return alg_.composition_weight(a, pair) > alg_.composition_weight(b, pair);
  });
  const Relation phase = phase_[static_cast<std::size_t>(frame.i) * n + static_cast<std::size_t>(frame.j)];
  std::stable_sort(frame.pieces.begin(), frame.pieces.end(),
                   [&](Relation a, Relation b) { return (a & phase).size() > (b & phase).size(); });
  return true;
}

// Phase 2: realise; if some edges are left unsatisfied, split the next one of
// them into basic relations. Realised: `result` holds the endpoints.
Search::Pick Search::pick_basic_split(Frame& frame, SolveResult& result) {
  std::shared_ptr<const std::vector<Edge>> batch;
  std::size_t next = 0;
  if (!frames_.empty() && frames_.back().batch) {
    batch = frames_.back().batch;
    next = frames_.back().batch_next;
  }
  for (;;) {
    while (batch && next < batch->size()) {
      const auto [i, j] = (*batch)[next++];
      if (net_.at(i, j).is_basic()) continue;
      frame.i = i;
      frame.j = j;
      frame.batch = batch;
      frame.batch_next = next;
      frame.pieces = alg_.basics_most_generic_first(net_.at(i, j), net_.pair(i, j));
      ++result.stats.basic_splits;
      return Pick::Split;
    }
    // The batch is done (or there is none): try to realise this node.
    std::vector<Endpoints> endpoints;
    std::vector<Edge> failing;
    if (options_.realise_by_splitting_only) {
      for (int i = 0; i < net_.size(); ++i) {
        for (int j = i + 1; j < net_.size(); ++j) {
          if (!net_.at(i, j).is_basic()) failing.emplace_back(i, j);
        }
      }
    }
    if (failing.empty()) {
      ++result.stats.realisation_attempts;
      failing = realise(net_, endpoints);
      if (failing.empty()) {
        result.status = SolveStatus::Consistent;
        result.endpoints = std::move(endpoints);
        return Pick::Realised;
      }
      if (std::all_of(failing.begin(), failing.end(),
                      [&](const Edge& e) { return net_.at(e.first, e.second).is_basic(); })) {
        // Every edge it failed on is basic: partial path consistency was not
        // enough here. Close over the complete graph, which decides atomic
        // networks; from now on the search uses it.
        pc_.widen_to_complete();
        ++result.stats.widenings;
        const std::uint64_t revisions_before = pc_.stats().revisions;
        const PcOutcome closed = pc_.close();
        if (!closed.consistent) {
          if (tracer_ != nullptr) tracer_->empty(closed.empty_i, closed.empty_j);
          return Pick::Refuted;
        }
        if (pc_.stats().revisions == revisions_before) {
          throw std::logic_error("solve: an atomic path-consistent network did not realise");
        }
        continue;
      }
    }
    batch = std::make_shared<const std::vector<Edge>>(std::move(failing));
    next = 0;
  }
}

void Search::record_nogoods(std::vector<detail::LearntNogood>& out) const {
  // The top frame's pieces before `next` are all refuted (a restart comes
  // after a refutation, or before its next branch); a lower frame's current
  // piece is pieces[next - 1], open, and those before it are refuted. The
  // condition a frame sets for those below it is its label within every
  // piece tried so far: whoever lies in a refuted one is refuted anyway.
  // (The proof checker derives the same nogoods from the lemma.)
  std::vector<detail::NogoodCondition> path;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Frame& f = frames_[k];
    const std::size_t refuted = k + 1 == frames_.size() ? f.next : f.next - 1;
    Relation excluded;
    for (std::size_t r = 0; r < refuted; ++r) excluded |= f.pieces[r];
    if (!excluded.empty()) {
      const Relation universal = Relation::universal(net_.pair(f.i, f.j));
      const Relation allowed{static_cast<std::uint16_t>(universal.bits & ~excluded.bits)};
      out.push_back({path, {f.i, f.j, allowed, lemmas_, static_cast<int>(k)}});
    }
    Relation tried = excluded;
    if (refuted < f.next) tried |= f.pieces[refuted];
    path.push_back({f.i, f.j, tried});
  }
}

PcOutcome Search::apply_consequence(const detail::NogoodConsequence& c, SolveStats& stats) {
  if (c.allowed.contains(net_.at(c.i, c.j))) return {};
  ++stats.nogood_prunings;
  if (tracer_ != nullptr) tracer_->nogood(c.lemma, c.depth);
  return pc_.restrict(c.i, c.j, c.allowed);
}

PcOutcome Search::apply_nogoods(std::size_t from, SolveStats& stats) {
  for (std::size_t t = from; t < pc_.mark(); ++t) {
    const auto [a, b] = pc_.changed_edge(t);
    nogoods_->on_change(a, b, net_, fired_);
    while (!fired_.empty()) {
      const detail::NogoodConsequence c = fired_.back();
      fired_.pop_back();
      const PcOutcome outcome = apply_consequence(c, stats);
      if (!outcome.consistent) {
        fired_.clear();
        return outcome;
      }
    }
  }
  return {};
}

SolveResult Search::run() {
  SolveResult result;
  auto finish = [&](SolveStatus status) {
    stop_worker();
    if (result.stats.decided_by_second_search) {
      result.stats.seconds = seconds_since_start();  // the wall time of the whole portfolio
      return result;
    }
    if (local_) result.stats.local_search_moves = local_->moves();
    if (result.status != SolveStatus::Consistent) result.status = status;
    result.stats.pc = pc_.stats();
    result.stats.seconds = seconds_since_start();
    return result;
  };

  const PcOutcome first = input_closed_ ? PcOutcome{} : pc_.close();
  if (!first.consistent) {
    if (tracer_ != nullptr) tracer_->empty(first.empty_i, first.empty_j);
    return finish(SolveStatus::Inconsistent);
  }
  for (int i = 0; i < net_.size(); ++i) {
    for (int j = i + 1; j < net_.size(); ++j) {
      if (!alg_.is_ord_horn(net_.at(i, j), net_.pair(i, j))) candidates_.emplace_back(i, j);
    }
  }
  result.stats.split_edges = candidates_.size();
  result.stats.scope_edges = pc_.scope_edges();
  phase_.assign(static_cast<std::size_t>(net_.size()) * static_cast<std::size_t>(net_.size()), Relation{});
  conflicts_.assign(static_cast<std::size_t>(net_.size()), 0.0);
  edge_weight_.assign(static_cast<std::size_t>(net_.size()) * static_cast<std::size_t>(net_.size()), 0.0F);
  pc_.set_trail(true);
  // Learning happens at restarts; a proof keeps each abandoned tree as a
  // lemma and cites the nogoods it gives.
  if (options_.nogoods && options_.restarts) {
    nogoods_ = std::make_unique<detail::NogoodStore>(net_.size());
  }
  std::size_t root_mark = pc_.mark();
  // Restarts after a Luby sequence of backtrack budgets: the conflict weights
  // learnt so far steer the next descent; the growing budgets keep it complete.
  const std::uint64_t unit = std::max<std::uint64_t>(options_.restart_unit, 1);
  std::uint64_t luby_index = 1;
  std::uint64_t budget = unit * luby(luby_index);
  std::uint64_t backtracks_at_restart = 0;
  // Back to the root, learning the path's nogoods; false when what they
  // imply refutes the root (the network is inconsistent).
  std::vector<detail::LearntNogood> learnt;
  auto restart_to_root = [&] {
    learnt.clear();
    if (nogoods_ && nogoods_->conditions() < kMaxNogoodConditions) record_nogoods(learnt);
    pc_.undo(root_mark);
    frames_.clear();
    if (tracer_ != nullptr) {
      if (nogoods_) tracer_->restart_with_lemma();
      else tracer_->restart();
    }
    if (nogoods_) ++lemmas_;
    ++result.stats.restarts;
    backtracks_at_restart = result.stats.backtracks;
    const std::size_t before = pc_.mark();
    PcOutcome outcome;
    for (auto& [conditions, consequence] : learnt) {
      ++result.stats.nogoods;
      // Empty conditions: a fact about the root itself.
      if (!conditions.empty() && !nogoods_->add(std::move(conditions), consequence, net_)) continue;
      outcome = apply_consequence(consequence, result.stats);
      if (!outcome.consistent) break;
    }
    if (outcome.consistent && nogoods_) outcome = apply_nogoods(before, result.stats);
    if (!outcome.consistent) {
      if (tracer_ != nullptr) tracer_->empty(outcome.empty_i, outcome.empty_j);
      return false;
    }
    root_mark = pc_.mark();
    return true;
  };
  // The local search joins at the first restart or once the search has run
  // kLocalSearchDelay, whichever comes first: most small networks are
  // decided sooner, and for them it only costs (A(100, 9.5, 6.5) x5: 139 ms
  // of solving with it from the start in one thread, 65 ms without; in a
  // thread of its own it still slowed the tree search by a third), while
  // planted n = 1000 networks, which it realises in 0.15 s, would wait
  // seconds for a restart.
  // The second search joins with it (the worker runs both, one after the
  // other): the networks it is for take longer than the delay.
  const bool wants_helpers = (options_.local_search || wants_second_search()) && !candidates_.empty();
  if (wants_helpers && options_.threads >= 2) root_ = net_;
  const double join_delay = wants_second_search() ? kSecondSearchDelay : kLocalSearchDelay;
  // Without restarts there is one descent: the local search starts with it.
  if (wants_helpers && !options_.restarts) {
    const bool with_worker = options_.threads >= 2 && take_core();
    if ((with_worker || options_.local_search) && join_helpers(result, with_worker)) {
      return finish(SolveStatus::Consistent);
    }
  }

  for (;;) {
    // At a consistent node: open the next split, or realise and stop.
    Frame frame;
    const Pick pick = pick_ord_horn_split(frame) ? Pick::Split : pick_basic_split(frame, result);
    if (pick == Pick::Realised) return finish(SolveStatus::Consistent);
    if (pick == Pick::Split) {
      frame.mark = pc_.mark();
      if (tracer_ != nullptr) tracer_->begin_split(frame.i, frame.j);
      frames_.push_back(std::move(frame));
    } else {
      ++result.stats.backtracks;  // this node was refuted: on to the next branch
    }

    // Try branches, backtracking through exhausted frames, until one holds.
    for (;;) {
      if (frames_.empty()) return finish(SolveStatus::Inconsistent);
      Frame& top = frames_.back();
      if (top.next == top.pieces.size()) {
        if (tracer_ != nullptr) tracer_->end_split();
        frames_.pop_back();
        continue;
      }
      if (worker_decided(result)) return finish(result.status);
      if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
        result.reason = "stopped: the other search of the portfolio answered";
        return finish(SolveStatus::Unknown);
      }
      if (limit_reached(result)) return finish(SolveStatus::Unknown);
      if (!joined_ && wants_helpers && options_.restarts && seconds_since_start() >= join_delay) {
        if (may_start_worker() && take_core()) {
          join_helpers(result, true);  // the worker starts from root_; this search goes on
        } else if (options_.local_search && seconds_since_start() >= kLocalSearchDelay) {
          // In this thread the local search works on the root closure: back to
          // the root, and descend again, guided by its phases.
          if (!restart_to_root()) return finish(SolveStatus::Inconsistent);
          if (join_helpers(result, false)) return finish(SolveStatus::Consistent);
          break;
        }
      }
      if (options_.cores != nullptr && !portfolio_ && may_start_worker()) share_cores();
      if (awaiting_first_phases_ && portfolio_->published.load(std::memory_order_acquire)) {
        // The local search's first configuration: descend again, guided by
        // it (the Luby budget is not advanced: this restart is not a failure's).
        awaiting_first_phases_ = false;
        if (!restart_to_root()) return finish(SolveStatus::Inconsistent);
        phases_from_worker();
        break;
      }
      pc_.undo(top.mark);
      // The pieces tried before were refuted, so no solution here uses
      // their basics, and ORD-Horn pieces overlap: this branch leaves them
      // out. The branches still cover the label, so proofs check as before.
      // (A(100, 9.5, 6.5), 200 networks, tree search alone: 317k nodes and
      // 19.3 s without this, 178k and 10.6 s with it.)
      Relation tried;
      for (std::size_t r = 0; r < top.next; ++r) tried |= top.pieces[r];
      const Relation piece{static_cast<std::uint16_t>(top.pieces[top.next++].bits & ~tried.bits)};
      if (piece.empty()) continue;  // covered by refuted pieces
      ++result.stats.nodes;
      if (tracer_ != nullptr) tracer_->branch(piece);
      PcOutcome outcome = pc_.restrict(top.i, top.j, piece);
      if (outcome.consistent && nogoods_) outcome = apply_nogoods(top.mark, result.stats);
      if (outcome.consistent) {
        phase_[static_cast<std::size_t>(top.i) * static_cast<std::size_t>(net_.size()) + static_cast<std::size_t>(top.j)] =
            piece;
        break;
      }
      ++result.stats.backtracks;
      learn_conflict(outcome);
      conflicts_[static_cast<std::size_t>(outcome.empty_i)] += 1.0;
      conflicts_[static_cast<std::size_t>(outcome.empty_j)] += 1.0;
      if (tracer_ != nullptr) tracer_->empty(outcome.empty_i, outcome.empty_j);
      if (options_.restarts && result.stats.backtracks - backtracks_at_restart >= budget) {
        if (!restart_to_root()) return finish(SolveStatus::Inconsistent);
        budget = unit * luby(++luby_index);
        if (!joined_ && wants_helpers) {
          const bool with_worker = may_start_worker() && take_core();
          if ((with_worker || options_.local_search) && join_helpers(result, with_worker)) {
            return finish(SolveStatus::Consistent);
          }
        } else if (portfolio_) {
          phases_from_worker();
        } else if (local_) {
          const double allowed = kLocalShare * seconds_since_start() - local_seconds_;
          if (allowed > 0.0) {
            if (try_local_search(~std::uint64_t{0}, allowed, result)) return finish(SolveStatus::Consistent);
            // The next descent heads for where the local search now is.
            phases_from_local_search();
          }
        }
        break;
      }
    }
  }
}

}  // namespace

SolveResult solve(const Network& input, const SolveOptions& options, ProofTracer* tracer) {
  Search search(input, options, tracer);
  SolveResult result = search.run();
  if (result.status == SolveStatus::Consistent && !satisfies(input, result.endpoints)) {
    throw std::logic_error("solve: the realised endpoints violate the input network");
  }
  return result;
}

void solve_many(std::size_t count, const std::function<void(std::size_t, Network&)>& make,
                const SolveOptions& options,
                const std::function<void(std::size_t, const Network&, const SolveResult&)>& done) {
  struct Slot {
    Network net;
    SolveResult result;
    std::exception_ptr failure;
    bool ready = false;
  };
  std::vector<Slot> slots(count);
  std::mutex mutex;
  std::condition_variable decided;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abandon{false};  // `done` threw: start no further network
  // Each thread holds a core while it has a network; a thread that finds none
  // left gives its core to the pool, for the searches still running.
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(std::min<std::size_t>(count, 64))));
  CorePool pool(std::max(0, options.threads - threads));
  SolveOptions each = options;
  each.cores = &pool;
  auto work = [&] {
    for (std::size_t index = next++; index < count && !abandon.load(); index = next++) {
      if (pool.anyone_asking()) {
        // Lend this core to the long search that asked, until it gives it back.
        pool.give_back();
        while (!pool.try_take()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      Slot& slot = slots[index];
      try {
        make(index, slot.net);
        SolveOptions mine = each;
        mine.pool_rank = index;
        slot.result = solve(slot.net, mine);
      } catch (...) {
        slot.failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      slot.ready = true;
      decided.notify_one();
    }
    pool.give_back();
  };
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) workers.emplace_back(work);
  std::exception_ptr failure;
  for (std::size_t index = 0; index < count && !failure; ++index) {
    Slot& slot = slots[index];
    {
      std::unique_lock<std::mutex> lock(mutex);
      decided.wait(lock, [&] { return slot.ready; });
    }
    try {
      if (slot.failure) std::rethrow_exception(slot.failure);
      done(index, slot.net, slot.result);
    } catch (...) {
      failure = std::current_exception();
      abandon.store(true);
    }
    slot = Slot{};  // its memory is not needed any more
  }
  for (std::thread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coba::temporal
