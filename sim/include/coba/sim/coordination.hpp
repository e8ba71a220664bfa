// Coordination in the world (paper §4, §5.1; docs/sim.md): the finder of a
// site auctions its task tree to the robots of its sub-network that hear the
// call (CoBA also takes indirect bids through the acquaintance network), clears
// it with the approach's allocator (heuristic::allocate), sends the awards over
// the lossy network, and the winners travel, wait for their predecessors and
// work. An indirect award goes to the relay, which travels until it can hear
// the executor and passes the award on. A lost award releases the site's tasks
// and the site is auctioned again; so is a site nobody could take, every
// CoordinationConfig::reauction_interval steps until its deadline.
//
// Accountability (§4.1) is by messages over the lossy network: the finder
// manages the site; an executor that finishes a leaf reports it to the
// manager, who notifies the executors of the leaves waiting on it; a waiting
// leaf starts only once its executor has been told of each predecessor.
// Undelivered messages stay in their sender's outbox and are retried every step.
//
// Subcontracting (§4.2): when an executor rejects an indirect award, the relay
// auctions that one leaf itself; only if nobody takes it is the whole site
// auctioned again.
//
// The acquaintance network evolves by Algorithm 1: every robot whose
// sub-network changed departs from the robots it left and arrives at its new
// sub-network (exchange_on_changes), at every step.
#pragma once

#include <array>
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
/// Abandoned task is in no queue; Working or Done ⇒ told_done[l] for every l
/// with awaits[l]; notice_queued[l] ⇒ awaits[l].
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
  std::array<bool, kLeafCount> awaits{};     ///< the leaves of its allocation in an earlier stage (find → clear → transport)
  std::array<bool, kLeafCount> told_done{};  ///< the executor's knowledge: the predecessors it was notified of
  /// The manager's side: the notifications for this task it has queued
  /// (each predecessor is notified once per task).
  std::array<bool, kLeafCount> notice_queued{};
  bool manager_knows = true;  ///< false for a subcontracted task until the relay's message reached the manager
};

/// The accountability messages of §4.1: a completion report (executor →
/// manager), a notification that a predecessor is done (manager → a waiting
/// executor), and a subcontract's new executor (relay → manager).
enum class MessageKind { Report, Notify, Reassign };

/// A message in its sender's outbox, tried every step until delivered or
/// obsolete (its task no longer in its site's current allocation).
/// Invariants: from != to (a robot tells itself at once, no message); task
/// indexes the coordinator's tasks: the leaf done (Report), the waiting task
/// told (Notify), the subcontracted task (Reassign); leaf is Notify's done
/// predecessor; tries >= 0.
struct Message {
  MessageKind kind = MessageKind::Report;
  int from = 0;
  int to = 0;
  int site = 0;
  int task = 0;
  Leaf leaf = Leaf::Find;
  int tries = 0;
};

/// Counts of one kind of accountability message, printed `<kind>_<name>: value`.
/// Invariant: delivered <= sent; retries counts tries after the first.
struct MessageCounts {
  std::int64_t sent = 0;  ///< messages tried at least once
  std::int64_t delivered = 0;
  std::int64_t retries = 0;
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
  bool subcontract = false;  ///< made by a relay's sub-auction of one leaf; auctioneer is that relay
};

/// Counters of a run's coordination, printed `name: value`.
struct CoordinationStats {
  std::int64_t auctions = 0;
  std::int64_t auctions_allocated = 0;
  std::int64_t auctions_candidate_absent = 0;  ///< site rounds the clearing failed for want of a bid on some leaf of every solution tree
  std::int64_t auctions_failed_other = 0;  ///< robot conflict or temporal
  /// Of auctions_candidate_absent (their sum): the rounds that are candidate
  /// absent as Def. 3 defines it — the whole team holds, for every leaf of
  /// some solution tree, a robot that could bid on it (idle, of a capable
  /// type), so only the auction's reach failed — and the rest, where no robot
  /// of the team could take the site either (docs/sim.md, reading A1).
  std::int64_t absent_def3 = 0;
  std::int64_t no_capable_robot = 0;
  std::int64_t bidders = 0;                ///< Σ over auctions of robots whose bids reached the auctioneer
  /// Bids whose bidder, relay or executor holds work (a non-empty queue):
  /// 0 unless coordination.busy_bidders or busy_relays lets busy robots in.
  std::int64_t busy_bids = 0;
  std::int64_t awards = 0;
  std::int64_t indirect_awards = 0;
  std::int64_t awards_lost = 0;       ///< an award message did not arrive: re-auction
  std::int64_t relays_delivered = 0;  ///< indirect awards passed on to their executor
  std::int64_t relays_rejected = 0;   ///< the executor had meanwhile taken other work: subcontract
  std::int64_t reauctions = 0;
  std::int64_t tasks_done = 0;
  std::int64_t tasks_abandoned = 0;  ///< released unfinished (re-auction or deadline)
  std::int64_t meetings = 0;         ///< Algorithm 1 runs
  std::int64_t subcontracts = 0;            ///< relays' sub-auctions of a rejected leaf
  std::int64_t subcontracts_allocated = 0;  ///< of which a new executor took the leaf
  MessageCounts reports;        ///< completion reports, executor → manager
  MessageCounts notifications;  ///< predecessor done, manager → waiting executor
  MessageCounts reassignments;  ///< a subcontract's winner, relay → manager
  std::int64_t messages_obsolete = 0;  ///< accountability messages dropped: their site was closed or re-auctioned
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

  /// Where robot r's commitments leave it, as planned now: `ready` steps
  /// from now (0 for an idle robot) at `end`. The queue is walked in order:
  /// a relay errand goes to its executor, a leaf to its location, waits for
  /// its planned start and works what is left.
  struct Commitments {
    double ready = 0.0;
    model::Point2 end;
  };
  [[nodiscard]] Commitments commitments_of(const World& world, int r) const;
  /// Whether robot r may take part in an auction now: idle, or busy with
  /// CoordinationConfig::busy_bidders or busy_relays on.
  [[nodiscard]] bool may_take_part(int r) const;

  /// The auction of `tree` by `auctioneer` among `included` (auctioneer
  /// first) as a clearing instance: the cost model's bids (indirect ones
  /// for CoBA only; a baseline's acquaintance matrix is the identity) and
  /// the auctioneer's reserves. A busy robot bids on inserting the leaf
  /// after its commitments (commitments_of): from where they end, starting
  /// once they are done (an indirect bid once the relay's and then the
  /// executor's are); its bids are dropped unless the switches let it bid
  /// (direct, executor, reserve: busy_bidders) or relay (busy_relays). With
  /// inner_bids (CoBA) robots also bid on inner nodes (eq. 1's c^val).
  struct AuctionInstance {
    model::Instance instance;
    std::int64_t busy_bids = 0;  ///< bids kept whose bidder, relay or executor is busy
  };
  [[nodiscard]] AuctionInstance auction_instance(const World& world, int auctioneer, const std::vector<int>& included,
                                                 model::TaskTree tree, const std::string& name) const;

 private:
  struct SiteState {
    bool tracked = false;
    std::int64_t next_auction = 0;
    std::vector<int> tasks;  ///< of the current allocation
    std::array<bool, kLeafCount> reported_done{};  ///< the manager's knowledge: leaves reported done
  };
  /// An award of a clearing turned into a task, before it is queued.
  struct Made {
    Task task;
    AwardRecord record;
  };

  void meet(const World& world);
  /// The robots in an auction by `auctioneer`: itself first, then the
  /// members of its sub-network that may take part (may_take_part) whose
  /// call and bid arrived, then (CoBA) the robots elsewhere that may execute
  /// (idle, or busy with busy_bidders), reachable only by indirect bids.
  std::vector<int> participants(const World& world, int auctioneer);
  /// A clearing and the instance it cleared (an inner award's leaves are
  /// read back from it).
  struct Cleared {
    heuristic::HeuristicResult result;
    model::Instance instance;
  };
  /// Clears `tree` among `included` (participants()) with the approach's
  /// allocator, on auction_instance(). Counts busy_bids.
  Cleared clear(const World& world, int auctioneer, const std::vector<int>& included, model::TaskTree tree, const std::string& name);
  /// Whether executor e can still start `task` as planned after its
  /// commitments (an indirect award reaching it): with busy_bidders, when
  /// its commitments end in time to travel there; else only when idle.
  [[nodiscard]] bool accepts(const World& world, int executor, const Task& task) const;
  /// The tasks of one award of site s's auction by `auctioneer`, appended to
  /// `out`: one for a leaf; for an inner node (CoBA's eq. 1 c^val bid), one
  /// per leaf of the serial plan its bid was priced on in `instance`
  /// (model::serial_plan_of), each planned at its offset. False (and
  /// counted, traced, nothing appended) when the award message is lost.
  bool make_task(const World& world, int site, int auctioneer, const model::Award& award, const model::Instance& instance, Trace& trace,
                 std::vector<Made>& out);
  /// Puts a made task in its holder's queue; returns its index.
  int enqueue(World& world, const Task& task, Trace& trace);
  void auction(World& world, int site, Trace& trace);
  /// Def. 3's ⋃A_R ≠ ∅: some solution tree of a site has, for each of its
  /// leaves, a robot of the whole team that could bid on it today (an empty
  /// queue or busy_bidders, a type that can do it), wherever it is. No
  /// message is sent.
  [[nodiscard]] bool team_could_take(const World& world) const;
  /// The relay's sub-auction of the rejected task `rejected`; false when nobody took it.
  bool subcontract(World& world, int rejected, Trace& trace);
  void execute(World& world, Trace& trace);
  void release(World& world, int site, bool reauction);
  bool send(const World& world, int from, int to);
  void sync(World& world, int robot);
  /// Sends `message`, or acts on it at once when its sender is its receiver.
  void post(const World& world, const Message& message, Trace& trace);
  void receive(const World& world, const Message& message, Trace& trace);
  /// The manager of site s queues a notification of each reported predecessor
  /// to each task waiting on it that it knows of.
  void notify_waiting(const World& world, int site, Trace& trace);
  /// Tries every pending message of the given kinds once, senders in index order.
  void try_outboxes(const World& world, const std::vector<MessageKind>& kinds, Trace& trace);
  [[nodiscard]] bool told_all_predecessors(const Task& task) const;

  SimConfig config_;
  Approach approach_;
  heuristic::AcquaintanceNetwork acquaintances_;
  std::vector<std::mt19937_64> message_rng_;  ///< per sender
  std::vector<Task> tasks_;
  std::vector<std::deque<int>> queues_;
  std::vector<std::vector<Message>> outboxes_;  ///< per sender, oldest first
  std::vector<SiteState> sites_;
  std::vector<AwardRecord> awards_now_;
  CoordinationStats stats_;
};

}  // namespace coba::sim
