// The event log of a run: what happened at which step, in order. Written as
// JSON lines (docs/sim.md); with the config and seed of its header line the
// run can be replayed exactly, and two runs with one seed give equal logs.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "coba/sim/config.hpp"

namespace coba::sim {

enum class EventKind {
  SiteArrived,        ///< site, x, y (its centre)
  SiteDiscovered,     ///< site, robot (the finder)
  SiteCompleted,      ///< site
  SiteFailed,         ///< site; value 1: failed at allocation (an urgent site, candidate absent), else its deadline passed
  SubnetworkChanged,  ///< robot, other (the smallest member of its new sub-network), value (its size)
  AuctionOpened,      ///< site, robot (the auctioneer), value (robots it reached)
  AuctionFailed,      ///< site, robot (the auctioneer)
  Awarded,            ///< site, robot (the winner or relay), other (the executor), value (the leaf index)
  AwardLost,          ///< site, robot (the intended winner), value (the leaf index): the award message was lost
  TaskStarted,        ///< site, robot, value (the leaf index)
  TaskDone,           ///< site, robot, value (the leaf index)
  // Accountability (§4.1): each at the moment the message reached its receiver
  // (or at once when sender and receiver are one robot).
  Reported,    ///< site, robot (the manager), other (the executor), value (the leaf index): a completion report arrived
  Notified,    ///< site, robot (the executor told), other (the manager), value (the done predecessor's leaf index)
  Reassigned,  ///< site, robot (the manager), other (the new executor), value (the leaf index): a subcontract's winner learnt
  // Subcontracting (§4.2).
  AwardRejected,      ///< site, robot (the executor), other (the relay), value (the leaf index)
  SubcontractOpened,  ///< site, robot (the relay, its auctioneer), value (robots it reached)
  SubcontractFailed,  ///< site, robot (the relay), value (the leaf index): the whole site is auctioned again
};
[[nodiscard]] const char* to_string(EventKind kind);

/// One event; members a kind does not use stay at their defaults.
struct Event {
  std::int64_t step = 0;
  EventKind kind = EventKind::SiteArrived;
  int site = -1;
  int robot = -1;
  int other = -1;
  double value = 0.0;
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Event&, const Event&) = default;
};

/// Collects events when enabled; a disabled trace costs one branch per event.
class Trace {
 public:
  explicit Trace(bool enabled = false) : enabled_(enabled) {}
  [[nodiscard]] bool enabled() const { return enabled_; }
  void add(const Event& e) {
    if (enabled_) events_.push_back(e);
  }
  [[nodiscard]] const std::vector<Event>& events() const { return events_; }

 private:
  bool enabled_;
  std::vector<Event> events_;
};

/// The log as JSON lines: a header {"format", "seed", "config"} then one
/// object per event, numbers written so that they read back exactly.
void write_trace(std::ostream& out, const Trace& trace, const SimConfig& config);

}  // namespace coba::sim
