#include "coba/sim/coordination.hpp"

#include <algorithm>
#include <stdexcept>

#include "coba/heuristic/allocate.hpp"
#include "coba/model/cost_model.hpp"
#include "coba/model/validate.hpp"
#include "coba/sim/random.hpp"

namespace coba::sim {
namespace {

heuristic::AcquaintanceParams params_of(const AcquaintanceConfig& c) { return {c.mu1, c.sigma1, c.tau}; }

heuristic::Method method_of(Approach a) {
  switch (a) {
    case Approach::Coba: return heuristic::Method::Coba;
    case Approach::TraderBots: return heuristic::Method::TraderBots;
    case Approach::Cobos: return heuristic::Method::Cobos;
  }
  return heuristic::Method::Coba;
}

/// The order the site's constraints impose (find {<, m} clear {<, m} transport).
int stage(Leaf leaf) {
  switch (leaf) {
    case Leaf::Find: return 0;
    case Leaf::Transport: return 2;
    default: return 1;
  }
}

std::string robot_id(int r) { return "r" + std::to_string(r); }
std::string subnetwork_id(int label) { return "N" + std::to_string(label); }

bool leaf_of(const std::string& id, Leaf& out) {
  for (int l = 0; l < kLeafCount; ++l) {
    if (id == to_string(static_cast<Leaf>(l))) {
      out = static_cast<Leaf>(l);
      return true;
    }
  }
  return false;
}

}  // namespace

Coordinator::Coordinator(const SimConfig& config, Approach approach, std::uint64_t seed, int robots)
    : config_(config), approach_(approach), acquaintances_(robots, params_of(config.acquaintance)), queues_(static_cast<std::size_t>(robots)) {
  for (int r = 0; r < robots; ++r) message_rng_.push_back(make_stream(seed, Stream::Messages, static_cast<std::uint64_t>(r)));
}

bool Coordinator::send(const World& world, int from, int to) {
  return deliver(world.topology(), world.positions(), from, to, config_.comm, message_rng_[static_cast<std::size_t>(from)], stats_.messages);
}

void Coordinator::sync(World& world, int r) {
  const auto& q = queues_[static_cast<std::size_t>(r)];
  world.robots()[static_cast<std::size_t>(r)].task = q.empty() ? -1 : q.front();
}

void Coordinator::step(World& world, Trace& trace) {
  awards_now_.clear();
  if (sites_.size() < world.sites().size()) sites_.resize(world.sites().size());
  meet(world);
  // Sites closed by their deadline last step free their robots.
  for (std::size_t s = 0; s < sites_.size(); ++s) {
    if (sites_[s].tracked && world.sites()[s].status == SiteStatus::Failed) {
      release(world, static_cast<int>(s), false);
      sites_[s].tracked = false;
    }
  }
  for (const int s : world.discovered_now()) {
    sites_[static_cast<std::size_t>(s)] = {true, world.now(), {}};
  }
  for (std::size_t s = 0; s < sites_.size(); ++s) {
    SiteState& st = sites_[s];
    if (st.tracked && st.tasks.empty() && st.next_auction <= world.now()) auction(world, static_cast<int>(s), trace);
  }
  execute(world, trace);
}

int exchange_on_changes(heuristic::AcquaintanceNetwork& network, const Topology& before, const Topology& after,
                        const std::vector<int>& changed, double now) {
  int meetings = 0;
  const auto meet = [&](int r, const std::vector<int>& members) {
    if (members.size() < 2 && (members.empty() || members.front() == r)) return;
    const heuristic::AcquaintanceStatus status = network.meet(r, members, now);
    if (!status.ok()) throw std::logic_error("acquaintance network: " + status.error);  // indices and times are the caller's: a bug
    ++meetings;
  };
  for (const int r : changed) {
    std::vector<int> left;
    for (const int m : before.members_of(r)) {
      if (!after.same_subnetwork(r, m)) left.push_back(m);
    }
    meet(r, left);
    meet(r, after.members_of(r));
  }
  return meetings;
}

void Coordinator::meet(const World& world) {
  stats_.meetings += exchange_on_changes(acquaintances_, world.previous_topology(), world.topology(), world.moved_subnetwork(),
                                         static_cast<double>(world.now()));
}

void Coordinator::auction(World& world, int s, Trace& trace) {
  const Site& site = world.sites()[static_cast<std::size_t>(s)];
  SiteState& st = sites_[static_cast<std::size_t>(s)];
  const int a = site.finder;
  const double now = static_cast<double>(world.now());
  ++stats_.auctions;
  st.next_auction = world.now() + config_.coordination.reauction_interval;
  if (!acquaintances_.advance(now).ok()) throw std::logic_error("acquaintance network: time went backwards");

  // Who takes part: the auctioneer; idle members of its sub-network whose
  // bid reached it (the call out and the bid back, two messages); for CoBA
  // also idle robots elsewhere, reachable only through a relay's acquaintance.
  const Topology& topo = world.topology();
  std::vector<int> included{a};
  for (const int m : topo.members_of(a)) {
    if (m == a || !queues_[static_cast<std::size_t>(m)].empty()) continue;
    if (send(world, a, m) && send(world, m, a)) included.push_back(m);
  }
  stats_.bidders += static_cast<std::int64_t>(included.size()) - 1;
  if (approach_ == Approach::Coba) {
    for (int r = 0; r < static_cast<int>(queues_.size()); ++r) {
      if (!topo.same_subnetwork(a, r) && queues_[static_cast<std::size_t>(r)].empty()) included.push_back(r);
    }
  }
  trace.add({.step = world.now(), .kind = EventKind::AuctionOpened, .site = s, .robot = a, .value = static_cast<double>(included.size())});

  model::Instance inst;
  inst.name = "site" + std::to_string(s);
  for (int t = 0; t < kTypeCount; ++t) {
    const RobotTypeConfig& type = config_.types[static_cast<std::size_t>(t)];
    inst.types.push_back({kTypeIds[static_cast<std::size_t>(t)], type.speed, type.work_factor});
  }
  for (const int r : included) {
    const std::string sub = subnetwork_id(topo.component[static_cast<std::size_t>(r)]);
    if (std::find(inst.subnetworks.begin(), inst.subnetworks.end(), sub) == inst.subnetworks.end()) inst.subnetworks.push_back(sub);
    const int type = world.robots()[static_cast<std::size_t>(r)].type;
    inst.robots.push_back({robot_id(r), kTypeIds[static_cast<std::size_t>(type)], world.positions()[static_cast<std::size_t>(r)],
                           world.speed(r), sub});
  }
  const auto n = static_cast<Eigen::Index>(included.size());
  inst.acquaintance = Eigen::MatrixXd::Identity(n, n);
  if (approach_ == Approach::Coba) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) inst.acquaintance(i, j) = acquaintances_.degree(included[static_cast<std::size_t>(i)], included[static_cast<std::size_t>(j)]);
    }
  }
  inst.tree = site_task_tree(site, now);
  inst.auction.auctioneer = robot_id(a);
  model::CostModelOptions cost;
  cost.indirect_bids = approach_ == Approach::Coba;
  inst.bids = model::model_bids(inst, cost);
  // A busy auctioneer keeps no leaf for itself.
  if (queues_[static_cast<std::size_t>(a)].empty()) inst.auction.reserves = model::model_reserves(inst);
  if (const auto problems = model::validate(inst); !problems.empty()) throw std::logic_error("auction instance: " + problems[0].describe());

  const model::IndexedInstance ix = model::index_instance(inst);
  heuristic::AllocateOptions options;
  options.direct_only = approach_ != Approach::Coba;
  const heuristic::HeuristicResult result = heuristic::allocate(ix, method_of(approach_), options);
  if (result.status != heuristic::AllocationStatus::Allocated) {
    ++(result.reason == heuristic::FailureReason::CandidateAbsent ? stats_.auctions_candidate_absent : stats_.auctions_failed_other);
    trace.add({.step = world.now(), .kind = EventKind::AuctionFailed, .site = s, .robot = a});
    return;
  }
  ++stats_.auctions_allocated;

  // Send every award; all must arrive, or the round is void and the site is
  // auctioned again next step (simplified: no partial awards).
  std::vector<Task> made;
  std::vector<AwardRecord> records;
  bool lost = false;
  for (const model::Award& award : result.allocation.awards) {
    Leaf leaf{};
    if (!leaf_of(award.node, leaf)) throw std::logic_error("award on inner node " + award.node);  // no inner bids are made
    const int winner = award.winner == model::WinnerKind::Reserve ? a : std::stoi(award.robot.substr(1));
    const int executor = award.winner == model::WinnerKind::Indirect ? std::stoi(award.executor.substr(1)) : winner;
    if (award.winner != model::WinnerKind::Reserve && !send(world, a, winner)) {
      lost = true;
      ++stats_.awards_lost;
      trace.add({.step = world.now(), .kind = EventKind::AwardLost, .site = s, .robot = winner, .value = static_cast<double>(leaf)});
      continue;
    }
    Task t;
    t.site = s;
    t.leaf = leaf;
    t.executor = executor;
    t.relay = award.winner == model::WinnerKind::Indirect ? winner : -1;
    t.phase = t.relay >= 0 ? TaskPhase::Relaying : TaskPhase::Travelling;
    t.planned_start = now + award.start;
    t.duration = site.duration[static_cast<std::size_t>(leaf)] *
                 config_.types[static_cast<std::size_t>(world.robots()[static_cast<std::size_t>(executor)].type)].work_factor;
    t.work_left = t.duration;
    t.assigned_at = world.now();
    made.push_back(t);
    records.push_back({world.now(), s, a, award.winner, winner, executor,
                       award.winner == model::WinnerKind::Indirect ? acquaintances_.degree(winner, executor) : 0.0});
  }
  if (lost) {
    st.next_auction = world.now() + 1;
    ++stats_.reauctions;
    return;
  }
  // Accepted: each goes into the queue of whoever acts on it now (the relay
  // for an indirect award), in planned order.
  std::sort(made.begin(), made.end(), [](const Task& x, const Task& y) { return x.planned_start < y.planned_start; });
  for (const Task& t : made) {
    const int holder = t.relay >= 0 ? t.relay : t.executor;
    const int id = static_cast<int>(tasks_.size());
    tasks_.push_back(t);
    st.tasks.push_back(id);
    queues_[static_cast<std::size_t>(holder)].push_back(id);
    sync(world, holder);
    trace.add({.step = world.now(), .kind = EventKind::Awarded, .site = s, .robot = t.relay >= 0 ? t.relay : t.executor, .other = t.executor,
               .value = static_cast<double>(t.leaf)});
  }
  stats_.awards += static_cast<std::int64_t>(made.size());
  for (const AwardRecord& r : records) stats_.indirect_awards += r.kind == model::WinnerKind::Indirect ? 1 : 0;
  awards_now_.insert(awards_now_.end(), records.begin(), records.end());
}

bool Coordinator::predecessors_done(const Task& task) const {
  for (const int other : sites_[static_cast<std::size_t>(task.site)].tasks) {
    const Task& o = tasks_[static_cast<std::size_t>(other)];
    if (stage(o.leaf) < stage(task.leaf) && o.phase != TaskPhase::Done) return false;
  }
  return true;
}

void Coordinator::release(World& world, int s, bool reauction) {
  SiteState& st = sites_[static_cast<std::size_t>(s)];
  for (const int id : st.tasks) {
    Task& t = tasks_[static_cast<std::size_t>(id)];
    if (t.phase == TaskPhase::Done) continue;
    ++stats_.tasks_abandoned;
    t.phase = TaskPhase::Abandoned;
    for (const int holder : {t.relay, t.executor}) {
      if (holder < 0) continue;
      std::erase(queues_[static_cast<std::size_t>(holder)], id);
      sync(world, holder);
    }
  }
  st.tasks.clear();
  if (reauction) {
    st.next_auction = world.now() + 1;
    ++stats_.reauctions;
  }
}

void Coordinator::execute(World& world, Trace& trace) {
  const auto now = world.now();
  for (int r = 0; r < static_cast<int>(queues_.size()); ++r) {
    auto& q = queues_[static_cast<std::size_t>(r)];
    if (q.empty()) continue;
    const int id = q.front();
    Task& t = tasks_[static_cast<std::size_t>(id)];
    if (t.assigned_at == now) continue;  // it already moved this step (as an explorer)
    const Site& site = world.sites()[static_cast<std::size_t>(t.site)];
    switch (t.phase) {
      case TaskPhase::Relaying: {
        if (!world.topology().same_subnetwork(r, t.executor)) {
          (void)world.move_toward(r, world.positions()[static_cast<std::size_t>(t.executor)]);
          break;
        }
        if (!send(world, r, t.executor)) break;  // lost: try again next step
        q.pop_front();
        sync(world, r);
        auto& eq = queues_[static_cast<std::size_t>(t.executor)];
        if (!eq.empty()) {  // it took other work meanwhile: rejects
          ++stats_.relays_rejected;
          release(world, t.site, true);
          break;
        }
        ++stats_.relays_delivered;
        t.relay = -1;
        t.phase = TaskPhase::Travelling;
        t.assigned_at = now;
        eq.push_back(id);
        sync(world, t.executor);
        break;
      }
      case TaskPhase::Travelling:
        if (world.move_toward(r, site.location[static_cast<std::size_t>(t.leaf)])) t.phase = TaskPhase::Waiting;
        break;
      case TaskPhase::Waiting:
        if (static_cast<double>(now) < t.planned_start || !predecessors_done(t)) break;
        t.phase = TaskPhase::Working;
        trace.add({.step = now, .kind = EventKind::TaskStarted, .site = t.site, .robot = r, .value = static_cast<double>(t.leaf)});
        [[fallthrough]];
      case TaskPhase::Working:
        t.work_left = std::max(0.0, t.work_left - 1.0);
        if (t.work_left > 0.0) break;
        t.phase = TaskPhase::Done;
        ++stats_.tasks_done;
        q.pop_front();
        sync(world, r);
        trace.add({.step = now, .kind = EventKind::TaskDone, .site = t.site, .robot = r, .value = static_cast<double>(t.leaf)});
        {
          SiteState& st = sites_[static_cast<std::size_t>(t.site)];
          const bool all_done = std::all_of(st.tasks.begin(), st.tasks.end(), [&](int k) { return tasks_[static_cast<std::size_t>(k)].phase == TaskPhase::Done; });
          if (all_done && world.complete_site(t.site, trace)) {
            st.tracked = false;
            st.tasks.clear();
          }
        }
        break;
      case TaskPhase::Done:
      case TaskPhase::Abandoned: break;  // in no queue
    }
  }
}

}  // namespace coba::sim
