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
    : config_(config),
      approach_(approach),
      acquaintances_(robots, params_of(config.acquaintance)),
      queues_(static_cast<std::size_t>(robots)),
      outboxes_(static_cast<std::size_t>(robots)) {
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
    sites_[static_cast<std::size_t>(s)] = {.tracked = true, .next_auction = world.now(), .tasks = {}, .reported_done = {}};
  }
  for (std::size_t s = 0; s < sites_.size(); ++s) {
    SiteState& st = sites_[s];
    if (st.tracked && st.tasks.empty() && st.next_auction <= world.now()) auction(world, static_cast<int>(s), trace);
  }
  execute(world, trace);
  // Reports and reassignments first: what they deliver queues notifications,
  // which are then tried within the same step (messages have no latency).
  try_outboxes(world, {MessageKind::Report, MessageKind::Reassign}, trace);
  try_outboxes(world, {MessageKind::Notify}, trace);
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

bool Coordinator::may_take_part(int r) const {
  const CoordinationConfig& c = config_.coordination;
  return queues_[static_cast<std::size_t>(r)].empty() || c.busy_bidders || c.busy_relays;
}

Coordinator::Commitments Coordinator::commitments_of(const World& world, int r) const {
  const double now = static_cast<double>(world.now());
  Commitments out{0.0, world.positions()[static_cast<std::size_t>(r)]};
  double at = now;
  const double speed = world.speed(r);
  for (const int id : queues_[static_cast<std::size_t>(r)]) {
    const Task& t = tasks_[static_cast<std::size_t>(id)];
    const bool errand = t.relay == r;  // carry the award to its executor
    const model::Point2 to = errand ? world.positions()[static_cast<std::size_t>(t.executor)]
                                    : world.sites()[static_cast<std::size_t>(t.site)].location[static_cast<std::size_t>(t.leaf)];
    at += model::distance(out.end, to) / speed;
    out.end = to;
    if (errand) continue;
    if (t.phase != TaskPhase::Working) at = std::max(at, t.planned_start);
    at += t.work_left;
  }
  out.ready = at - now;
  return out;
}

std::vector<int> Coordinator::participants(const World& world, int a) {
  const Topology& topo = world.topology();
  std::vector<int> included{a};
  for (const int m : topo.members_of(a)) {
    if (m == a || !may_take_part(m)) continue;
    if (send(world, a, m) && send(world, m, a)) included.push_back(m);
  }
  stats_.bidders += static_cast<std::int64_t>(included.size()) - 1;
  if (approach_ == Approach::Coba) {
    for (int r = 0; r < static_cast<int>(queues_.size()); ++r) {
      if (topo.same_subnetwork(a, r)) continue;
      if (queues_[static_cast<std::size_t>(r)].empty() || config_.coordination.busy_bidders) included.push_back(r);
    }
  }
  return included;
}

Coordinator::AuctionInstance Coordinator::auction_instance(const World& world, int a, const std::vector<int>& included,
                                                         model::TaskTree tree, const std::string& name) const {
  AuctionInstance out;
  const Topology& topo = world.topology();
  const CoordinationConfig& policy = config_.coordination;
  model::Instance& inst = out.instance;
  inst.name = name;
  for (int t = 0; t < kTypeCount; ++t) {
    const RobotTypeConfig& type = config_.types[static_cast<std::size_t>(t)];
    inst.types.push_back({kTypeIds[static_cast<std::size_t>(t)], type.speed, type.work_factor});
  }
  // Each robot bids from where its commitments leave it (A6): its position
  // if idle; an index by robot id, since bids name robots.
  std::vector<Commitments> plan;
  std::vector<bool> busy;
  for (const int r : included) {
    const std::string sub = subnetwork_id(topo.component[static_cast<std::size_t>(r)]);
    if (std::find(inst.subnetworks.begin(), inst.subnetworks.end(), sub) == inst.subnetworks.end()) inst.subnetworks.push_back(sub);
    const int type = world.robots()[static_cast<std::size_t>(r)].type;
    busy.push_back(!queues_[static_cast<std::size_t>(r)].empty());
    plan.push_back(busy.back() ? commitments_of(world, r) : Commitments{0.0, world.positions()[static_cast<std::size_t>(r)]});
    inst.robots.push_back({robot_id(r), kTypeIds[static_cast<std::size_t>(type)], plan.back().end, world.speed(r), sub});
  }
  const auto n = static_cast<Eigen::Index>(included.size());
  inst.acquaintance = Eigen::MatrixXd::Identity(n, n);
  if (approach_ == Approach::Coba) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) inst.acquaintance(i, j) = acquaintances_.degree(included[static_cast<std::size_t>(i)], included[static_cast<std::size_t>(j)]);
    }
  }
  inst.tree = std::move(tree);
  inst.auction.auctioneer = robot_id(a);
  model::CostModelOptions cost;
  cost.indirect_bids = approach_ == Approach::Coba;
  cost.auctioneer_relays = cost.indirect_bids && policy.auctioneer_relays;
  cost.inner_bids = approach_ == Approach::Coba && policy.inner_bids;  // the baselines trade leaves
  const auto slot = [&](const std::string& id) {
    const int r = std::stoi(id.substr(1));
    return static_cast<std::size_t>(std::find(included.begin(), included.end(), r) - included.begin());
  };
  std::vector<model::Bid> bids;
  for (model::Bid& bid : model::model_bids(inst, cost)) {
    const std::size_t bidder = slot(bid.robot);
    const bool executor_busy = bid.indirect() ? busy[slot(bid.executor)] : busy[bidder];
    const bool allowed = bid.indirect() ? (!busy[bidder] || policy.busy_relays) && (!executor_busy || policy.busy_bidders)
                                        : !busy[bidder] || policy.busy_bidders;
    if (!allowed) continue;
    // Conservative: the relay's commitments, then the executor's, come first.
    bid.earliest_start += plan[bidder].ready + (bid.indirect() ? plan[slot(bid.executor)].ready : 0.0);
    if (busy[bidder] || executor_busy) ++out.busy_bids;
    bids.push_back(std::move(bid));
  }
  inst.bids = std::move(bids);
  // The auctioneer keeps leaves at reserve when idle, or busy with
  // busy_bidders (its reserve then prices the insertion, as a bid).
  if (!busy[0] || policy.busy_bidders) {
    inst.auction.reserves = model::model_reserves(inst);
    for (model::Reserve& reserve : inst.auction.reserves) reserve.earliest_start += plan[0].ready;
  }
  return out;
}

Coordinator::Cleared Coordinator::clear(const World& world, int a, const std::vector<int>& included, model::TaskTree tree,
                                        const std::string& name) {
  AuctionInstance auction = auction_instance(world, a, included, std::move(tree), name);
  stats_.busy_bids += auction.busy_bids;
  const model::Instance& inst = auction.instance;
  if (const auto problems = model::validate(inst); !problems.empty()) throw std::logic_error("auction instance: " + problems[0].describe());

  const model::IndexedInstance ix = model::index_instance(inst);
  heuristic::AllocateOptions options;
  options.direct_only = approach_ != Approach::Coba;
  heuristic::HeuristicResult result = heuristic::allocate(ix, method_of(approach_), options);
  return {std::move(result), std::move(auction.instance)};
}

bool Coordinator::accepts(const World& world, int e, const Task& task) const {
  if (queues_[static_cast<std::size_t>(e)].empty()) return true;
  if (!config_.coordination.busy_bidders) return false;
  const Commitments c = commitments_of(world, e);
  const model::Point2 to = world.sites()[static_cast<std::size_t>(task.site)].location[static_cast<std::size_t>(task.leaf)];
  const double start = static_cast<double>(world.now()) + c.ready + model::distance(c.end, to) / world.speed(e);
  return start <= task.planned_start + 1e-9;
}

bool Coordinator::make_task(const World& world, int s, int a, const model::Award& award, const model::Instance& instance, Trace& trace,
                            std::vector<Made>& out) {
  const Site& site = world.sites()[static_cast<std::size_t>(s)];
  // The leaves the award covers, each with its start after the award's: the
  // leaf itself, or (an inner node, eq. 1's c^val) the serial plan its bid
  // was priced on, done by the winner one leaf after another.
  std::vector<std::pair<Leaf, double>> leaves;
  Leaf leaf{};
  if (leaf_of(award.node, leaf)) {
    leaves.emplace_back(leaf, 0.0);
  } else {
    const auto plan = model::serial_plan_of(instance, award.robot, award.node);
    if (!plan || award.winner != model::WinnerKind::Direct) throw std::logic_error("award on inner node " + award.node + " without a serial plan");
    for (const model::SerialLeaf& l : plan->leaves) {
      if (!leaf_of(l.node, leaf)) throw std::logic_error("serial plan of " + award.node + " with inner node " + l.node);
      leaves.emplace_back(leaf, l.offset);
    }
  }
  const int winner = award.winner == model::WinnerKind::Reserve ? a : std::stoi(award.robot.substr(1));
  const int executor = award.winner == model::WinnerKind::Indirect ? std::stoi(award.executor.substr(1)) : winner;
  if (winner != a && !send(world, a, winner)) {  // the auctioneer tells itself at once
    ++stats_.awards_lost;
    trace.add({.step = world.now(), .kind = EventKind::AwardLost, .site = s, .robot = winner, .value = static_cast<double>(leaves.front().first)});
    return false;
  }
  for (const auto& [l, offset] : leaves) {
    Made m;
    Task& t = m.task;
    t.site = s;
    t.leaf = l;
    t.executor = executor;
    t.relay = award.winner == model::WinnerKind::Indirect ? winner : -1;
    t.phase = t.relay >= 0 ? TaskPhase::Relaying : TaskPhase::Travelling;
    t.planned_start = static_cast<double>(world.now()) + award.start + offset;
    t.duration = site.duration[static_cast<std::size_t>(l)] *
                 config_.types[static_cast<std::size_t>(world.robots()[static_cast<std::size_t>(executor)].type)].work_factor;
    t.work_left = t.duration;
    t.assigned_at = world.now();
    m.record = {world.now(), s, a, award.winner, winner, executor,
                award.winner == model::WinnerKind::Indirect ? acquaintances_.degree(winner, executor) : 0.0, false};
    out.push_back(m);
  }
  return true;
}

int Coordinator::enqueue(World& world, const Task& t, Trace& trace) {
  const int holder = t.relay >= 0 ? t.relay : t.executor;
  const int id = static_cast<int>(tasks_.size());
  tasks_.push_back(t);
  queues_[static_cast<std::size_t>(holder)].push_back(id);
  sync(world, holder);
  trace.add({.step = world.now(), .kind = EventKind::Awarded, .site = t.site, .robot = holder, .other = t.executor,
             .value = static_cast<double>(t.leaf)});
  ++stats_.awards;
  stats_.indirect_awards += t.relay >= 0 ? 1 : 0;
  return id;
}

void Coordinator::auction(World& world, int s, Trace& trace) {
  const Site& site = world.sites()[static_cast<std::size_t>(s)];
  SiteState& st = sites_[static_cast<std::size_t>(s)];
  const int a = site.finder;
  const double now = static_cast<double>(world.now());
  ++stats_.auctions;
  st.next_auction = world.now() + config_.coordination.reauction_interval;
  if (!acquaintances_.advance(now).ok()) throw std::logic_error("acquaintance network: time went backwards");

  const std::vector<int> included = participants(world, a);
  trace.add({.step = world.now(), .kind = EventKind::AuctionOpened, .site = s, .robot = a, .value = static_cast<double>(included.size())});
  const Cleared cleared = clear(world, a, included, site_task_tree(site, now), "site" + std::to_string(s));
  const heuristic::HeuristicResult& result = cleared.result;
  if (result.status != heuristic::AllocationStatus::Allocated) {
    const bool absent = result.reason == heuristic::FailureReason::CandidateAbsent;
    ++(absent ? stats_.auctions_candidate_absent : stats_.auctions_failed_other);
    const bool def3 = absent && team_could_take(world);
    if (absent) ++(def3 ? stats_.absent_def3 : stats_.no_capable_robot);
    trace.add({.step = world.now(), .kind = EventKind::AuctionFailed, .site = s, .robot = a});
    // Readings A2: an urgent site's candidate-absent round fails it once its
    // wait is spent; it holds no robot (a round is held only when it does
    // not), and release() frees any all the same, as a closed site's.
    if (def3 && site.urgent && world.now() - site.discovered_at >= config_.site.urgent_wait && world.fail_at_allocation(s, trace)) {
      release(world, s, false);
      st.tracked = false;
    }
    return;
  }
  ++stats_.auctions_allocated;

  // Send every award; all must arrive, or the round is void and the site is
  // auctioned again next step (simplified: no partial awards).
  std::vector<Made> made;
  bool lost = false;
  for (const model::Award& award : result.allocation.awards) {
    if (!make_task(world, s, a, award, cleared.instance, trace, made)) lost = true;
  }
  if (lost) {
    st.next_auction = world.now() + 1;
    ++stats_.reauctions;
    return;
  }
  // Each leaf follows the allocation's leaves of an earlier stage; its
  // executor learns them with the award.
  for (Made& m : made) {
    for (const Made& other : made) {
      if (stage(other.task.leaf) < stage(m.task.leaf)) m.task.awaits[static_cast<std::size_t>(other.task.leaf)] = true;
    }
  }
  // Accepted: each goes into the queue of whoever acts on it now (the relay
  // for an indirect award), in planned order.
  std::sort(made.begin(), made.end(), [](const Made& x, const Made& y) { return x.task.planned_start < y.task.planned_start; });
  st.reported_done = {};
  for (const Made& m : made) {
    st.tasks.push_back(enqueue(world, m.task, trace));
    awards_now_.push_back(m.record);
  }
}

bool Coordinator::team_could_take(const World& world) const {
  std::array<bool, kLeafCount> can{};
  for (std::size_t r = 0; r < queues_.size(); ++r) {
    if (!queues_[r].empty() && !config_.coordination.busy_bidders) continue;
    for (int l = 0; l < kLeafCount; ++l) can[static_cast<std::size_t>(l)] = can[static_cast<std::size_t>(l)] || type_can(world.robots()[r].type, static_cast<Leaf>(l));
  }
  const auto has = [&](Leaf l) { return can[static_cast<std::size_t>(l)]; };
  // AND{find, OR{AND{garbage, obstacles}, push}, transport} (site.hpp).
  return has(Leaf::Find) && has(Leaf::Transport) && (has(Leaf::Push) || (has(Leaf::Garbage) && has(Leaf::Obstacles)));
}

bool Coordinator::subcontract(World& world, int rejected, Trace& trace) {
  const Task old = tasks_[static_cast<std::size_t>(rejected)];  // a copy: enqueue() grows tasks_
  const Site& site = world.sites()[static_cast<std::size_t>(old.site)];
  SiteState& st = sites_[static_cast<std::size_t>(old.site)];
  const int relay = old.relay;
  const double now = static_cast<double>(world.now());
  ++stats_.subcontracts;
  const auto failed = [&] {
    trace.add({.step = world.now(), .kind = EventKind::SubcontractFailed, .site = old.site, .robot = relay, .value = static_cast<double>(old.leaf)});
    return false;
  };
  // The leaf's remaining window: from now until the site's deadline less the
  // planned work of the later stages (the longest leaf of each).
  double later = 0.0;
  for (int k = stage(old.leaf) + 1; k <= stage(Leaf::Transport); ++k) {
    double longest = 0.0;
    for (const int id : st.tasks) {
      const Task& o = tasks_[static_cast<std::size_t>(id)];
      if (stage(o.leaf) == k) longest = std::max(longest, o.duration);
    }
    later += longest;
  }
  const double latest_end = site.deadline - now - later;
  if (latest_end <= 0.0) return failed();
  if (!acquaintances_.advance(now).ok()) throw std::logic_error("acquaintance network: time went backwards");

  // The same auction as a site's, on a tree of that one leaf, by the relay.
  model::TaskTree full = site_task_tree(site, now);
  const auto node = std::find_if(full.nodes.begin(), full.nodes.end(), [&](const model::TaskNode& n) { return n.id == to_string(old.leaf); });
  if (node == full.nodes.end()) throw std::logic_error("site tree without leaf " + std::string(to_string(old.leaf)));
  model::TaskTree tree;
  tree.root = node->id;
  tree.nodes = {*node};
  tree.nodes[0].window.release = 0.0;
  tree.nodes[0].window.deadline = latest_end;
  const std::vector<int> included = participants(world, relay);
  trace.add({.step = world.now(), .kind = EventKind::SubcontractOpened, .site = old.site, .robot = relay,
             .value = static_cast<double>(included.size())});
  const Cleared cleared = clear(world, relay, included, std::move(tree), "site" + std::to_string(old.site) + "-" + to_string(old.leaf));
  const heuristic::HeuristicResult& result = cleared.result;
  std::vector<Made> one;
  if (result.status != heuristic::AllocationStatus::Allocated || result.allocation.awards.size() != 1 ||
      !make_task(world, old.site, relay, result.allocation.awards[0], cleared.instance, trace, one) || one.size() != 1) {
    return failed();
  }
  Made& m = one.front();
  ++stats_.subcontracts_allocated;
  Task& gone = tasks_[static_cast<std::size_t>(rejected)];
  gone.phase = TaskPhase::Abandoned;
  gone.relay = -1;
  ++stats_.tasks_abandoned;
  m.task.awaits = old.awaits;
  // The manager knows the new executor only once the relay tells it.
  m.task.manager_knows = relay == site.finder;
  m.record.subcontract = true;
  const int id = enqueue(world, m.task, trace);
  std::replace(st.tasks.begin(), st.tasks.end(), rejected, id);
  awards_now_.push_back(m.record);
  if (relay != site.finder) {
    post(world, {.kind = MessageKind::Reassign, .from = relay, .to = site.finder, .site = old.site, .task = id}, trace);
  } else {
    notify_waiting(world, old.site, trace);
  }
  return true;
}

bool Coordinator::told_all_predecessors(const Task& task) const {
  for (int l = 0; l < kLeafCount; ++l) {
    if (task.awaits[static_cast<std::size_t>(l)] && !task.told_done[static_cast<std::size_t>(l)]) return false;
  }
  return true;
}

void Coordinator::post(const World& world, const Message& message, Trace& trace) {
  if (message.from == message.to) {
    receive(world, message, trace);
  } else {
    outboxes_[static_cast<std::size_t>(message.from)].push_back(message);
  }
}

void Coordinator::receive(const World& world, const Message& msg, Trace& trace) {
  Task& t = tasks_[static_cast<std::size_t>(msg.task)];
  switch (msg.kind) {
    case MessageKind::Report:
      sites_[static_cast<std::size_t>(msg.site)].reported_done[static_cast<std::size_t>(t.leaf)] = true;
      trace.add({.step = world.now(), .kind = EventKind::Reported, .site = msg.site, .robot = msg.to, .other = msg.from,
                 .value = static_cast<double>(t.leaf)});
      notify_waiting(world, msg.site, trace);
      break;
    case MessageKind::Reassign:
      t.manager_knows = true;
      trace.add({.step = world.now(), .kind = EventKind::Reassigned, .site = msg.site, .robot = msg.to, .other = t.executor,
                 .value = static_cast<double>(t.leaf)});
      notify_waiting(world, msg.site, trace);
      break;
    case MessageKind::Notify:
      t.told_done[static_cast<std::size_t>(msg.leaf)] = true;
      trace.add({.step = world.now(), .kind = EventKind::Notified, .site = msg.site, .robot = msg.to, .other = msg.from,
                 .value = static_cast<double>(msg.leaf)});
      break;
  }
}

void Coordinator::notify_waiting(const World& world, int s, Trace& trace) {
  const int manager = world.sites()[static_cast<std::size_t>(s)].finder;
  const SiteState& st = sites_[static_cast<std::size_t>(s)];
  for (const int id : st.tasks) {
    for (int l = 0; l < kLeafCount; ++l) {
      Task& w = tasks_[static_cast<std::size_t>(id)];  // re-read: post() may act at once, not grow tasks_
      const auto k = static_cast<std::size_t>(l);
      if (!w.manager_knows || !w.awaits[k] || !st.reported_done[k] || w.notice_queued[k]) continue;
      w.notice_queued[k] = true;
      post(world, {.kind = MessageKind::Notify, .from = manager, .to = w.executor, .site = s, .task = id, .leaf = static_cast<Leaf>(l)}, trace);
    }
  }
}

void Coordinator::try_outboxes(const World& world, const std::vector<MessageKind>& kinds, Trace& trace) {
  for (std::size_t r = 0; r < outboxes_.size(); ++r) {
    if (outboxes_[r].empty()) continue;
    std::vector<Message> pending;
    pending.swap(outboxes_[r]);  // receive() may post from this robot again
    std::vector<Message> kept;
    for (Message& msg : pending) {
      if (std::find(kinds.begin(), kinds.end(), msg.kind) == kinds.end()) {
        kept.push_back(msg);
        continue;
      }
      const SiteState& st = sites_[static_cast<std::size_t>(msg.site)];
      if (!st.tracked || std::find(st.tasks.begin(), st.tasks.end(), msg.task) == st.tasks.end()) {
        ++stats_.messages_obsolete;  // its site was closed or its allocation replaced
        continue;
      }
      MessageCounts& counts = msg.kind == MessageKind::Report ? stats_.reports
                              : msg.kind == MessageKind::Notify ? stats_.notifications
                                                                : stats_.reassignments;
      ++(msg.tries == 0 ? counts.sent : counts.retries);
      ++msg.tries;
      if (send(world, msg.from, msg.to)) {
        ++counts.delivered;
        receive(world, msg, trace);
      } else {
        kept.push_back(msg);
      }
    }
    kept.insert(kept.end(), outboxes_[r].begin(), outboxes_[r].end());
    outboxes_[r] = std::move(kept);
  }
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
  st.reported_done = {};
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
        if (!accepts(world, t.executor, t)) {  // it took other work meanwhile: rejects; the relay subcontracts
          ++stats_.relays_rejected;
          trace.add({.step = now, .kind = EventKind::AwardRejected, .site = t.site, .robot = t.executor, .other = r,
                     .value = static_cast<double>(t.leaf)});
          const int s = t.site;
          if (!subcontract(world, id, trace)) release(world, s, true);  // t may dangle: tasks_ grew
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
        // Per-task knowledge: the executor must have been told of every predecessor.
        if (static_cast<double>(now) < t.planned_start || !told_all_predecessors(t)) break;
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
          const int s = t.site;
          post(world, {.kind = MessageKind::Report, .from = r, .to = site.finder, .site = s, .task = id}, trace);
          // Completion is the physical fact, not the manager's knowledge.
          SiteState& st = sites_[static_cast<std::size_t>(s)];
          const bool all_done = std::all_of(st.tasks.begin(), st.tasks.end(), [&](int k) { return tasks_[static_cast<std::size_t>(k)].phase == TaskPhase::Done; });
          if (all_done && world.complete_site(s, trace)) {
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
