// Coordination in the world (paper §4, §5.1; docs/sim.md): the finder of a
// site auctions its task tree to the robots of its sub-network that hear the
// call (CoBA also takes indirect bids through the acquaintance network), clears
// it with the approach's allocator (heuristic::allocate), sends the awards over
// the lossy network, and the winners travel, wait for their predecessors and
// work. An indirect award goes to the relay, which travels until it can hear
// the executor and passes the award on. A lost or rejected award releases the
// site's tasks and the site is auctioned again; so is a site nobody could take,
// every CoordinationConfig::reauction_interval steps until its deadline.
//
// The acquaintance network evolves by Algorithm 1: every robot whose
// sub-network changed departs from the robots it left and arrives at its new
// sub-network (exchange_on_changes), at every step.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "coba/heuristic/acquaintance.hpp"
#include "coba/heuristic/allocator.hpp"
#include "coba/sim/comm.hpp"
#include "coba/sim/world.hpp"

namespace coba::sim {

enum class TaskPhase {
  Relaying,    ///< the relay carries an indirect award toward its executor
  Travelling,  ///< the executor goes to the leaf's location
  Waiting,     ///< there, until its planned start and its predecessors are done
  Working,
  Done,
  Abandoned,  ///< released unfinished (a re-auction or the site's deadline)
};

/// One awarded leaf. Invariants: executor >= 0; relay >= 0 only for an
/// indirect award, and only while Relaying is the task in the relay's queue;
/// work_left in [0, duration]; Done ⇔ work_left == 0 after Working; a Done or
/// Abandoned task is in no queue.
struct Task {
  int site = 0;
  Leaf leaf = Leaf::Find;
  int executor = 0;
  int relay = -1;
  TaskPhase phase = TaskPhase::Travelling;
  double planned_start = 0.0;  ///< absolute time, from the clearing's schedule
  double duration = 0.0;       ///< nominal duration × the executor's work factor
  double work_left = 0.0;
  std::int64_t assigned_at = 0;  ///< the step it joined its current robot's queue
};

/// An award as it was made, for the invariant "no award to a robot that
/// cannot hear the auction unless through an acquaintance".
struct AwardRecord {
  std::int64_t step = 0;
  int site = 0;
  int auctioneer = 0;
  model::WinnerKind kind = model::WinnerKind::Direct;
  int robot = -1;     ///< direct winner or relay; the auctioneer for Reserve
  int executor = -1;  ///< who does the leaf
  double degree = 0.0;  ///< a_{relay, executor} at the award (indirect only)
};

/// Counters of a run's coordination, printed `name: value`.
struct CoordinationStats {
  std::int64_t auctions = 0;
  std::int64_t auctions_allocated = 0;
  std::int64_t auctions_candidate_absent = 0;
  std::int64_t auctions_failed_other = 0;  ///< robot conflict or temporal
  std::int64_t bidders = 0;                ///< Σ over auctions of robots whose bids reached the auctioneer
  std::int64_t awards = 0;
  std::int64_t indirect_awards = 0;
  std::int64_t awards_lost = 0;       ///< an award message did not arrive: re-auction
  std::int64_t relays_delivered = 0;  ///< indirect awards passed on to their executor
  std::int64_t relays_rejected = 0;   ///< the executor had meanwhile taken other work: re-auction
  std::int64_t reauctions = 0;
  std::int64_t tasks_done = 0;
  std::int64_t tasks_abandoned = 0;  ///< released unfinished (re-auction or deadline)
  std::int64_t meetings = 0;         ///< Algorithm 1 runs
  CommStats messages;
};

/// Algorithm 1 for every robot r in `changed` (its sub-network differs between
/// `before` and `after`), at time `now`: first its departure — meet(r, the
/// members of its old sub-network that are not in its new one) — then its
/// arrival — meet(r, the members of its new sub-network) — each only when that
/// set has a robot besides r (docs/acquaintance-network.md: a move from N_a to
/// N_b is both). Returns the number of meet() calls. Throws std::logic_error
/// when a meeting fails (indices or time out of order: a bug of the caller).
int exchange_on_changes(heuristic::AcquaintanceNetwork& network, const Topology& before, const Topology& after,
                        const std::vector<int>& changed, double now);

class Coordinator {
 public:
  /// Requires validate(config) empty and world built from config.
  Coordinator(const SimConfig& config, Approach approach, std::uint64_t seed, int robots);

  /// One step of coordination, between World::begin_step and World::end_step.
  void step(World& world, Trace& trace);

  [[nodiscard]] const CoordinationStats& stats() const { return stats_; }
  [[nodiscard]] const heuristic::AcquaintanceNetwork& acquaintances() const { return acquaintances_; }
  /// The awards made at the last step.
  [[nodiscard]] const std::vector<AwardRecord>& awards_now() const { return awards_now_; }
  /// Robot r's accepted work, current task first.
  [[nodiscard]] const std::deque<int>& queue(int r) const { return queues_[static_cast<std::size_t>(r)]; }
  [[nodiscard]] const Task& task(int t) const { return tasks_[static_cast<std::size_t>(t)]; }

 private:
  struct SiteState {
    bool tracked = false;
    std::int64_t next_auction = 0;
    std::vector<int> tasks;  ///< of the current allocation
  };

  void meet(const World& world);
  void auction(World& world, int site, Trace& trace);
  void execute(World& world, Trace& trace);
  void release(World& world, int site, bool reauction);
  bool send(const World& world, int from, int to);
  void sync(World& world, int robot);
  [[nodiscard]] bool predecessors_done(const Task& task) const;

  SimConfig config_;
  Approach approach_;
  heuristic::AcquaintanceNetwork acquaintances_;
  std::vector<std::mt19937_64> message_rng_;  ///< per sender
  std::vector<Task> tasks_;
  std::vector<std::deque<int>> queues_;
  std::vector<SiteState> sites_;
  std::vector<AwardRecord> awards_now_;
  CoordinationStats stats_;
};

}  // namespace coba::sim
