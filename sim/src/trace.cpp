#include "coba/sim/trace.hpp"

#include <nlohmann/json.hpp>
#include <ostream>

namespace coba::sim {

const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::SiteArrived: return "site-arrived";
    case EventKind::SiteDiscovered: return "site-discovered";
    case EventKind::SiteCompleted: return "site-completed";
    case EventKind::SiteFailed: return "site-failed";
    case EventKind::SubnetworkChanged: return "subnetwork-changed";
    case EventKind::AuctionOpened: return "auction-opened";
    case EventKind::AuctionFailed: return "auction-failed";
    case EventKind::Awarded: return "awarded";
    case EventKind::AwardLost: return "award-lost";
    case EventKind::TaskStarted: return "task-started";
    case EventKind::TaskDone: return "task-done";
    case EventKind::Reported: return "reported";
    case EventKind::Notified: return "notified";
    case EventKind::Reassigned: return "reassigned";
    case EventKind::AwardRejected: return "award-rejected";
    case EventKind::SubcontractOpened: return "subcontract-opened";
    case EventKind::SubcontractFailed: return "subcontract-failed";
  }
  return "?";
}

void write_trace(std::ostream& out, const Trace& trace, const SimConfig& config) {
  using ordered_json = nlohmann::ordered_json;
  ordered_json header;
  header["format"] = "coba-sim-trace 1";
  header["seed"] = config.seed;
  header["config"] = ordered_json::parse(write_config(config));
  out << header.dump() << '\n';
  for (const Event& e : trace.events()) {
    ordered_json line;
    line["step"] = e.step;
    line["event"] = to_string(e.kind);
    if (e.site >= 0) line["site"] = e.site;
    if (e.robot >= 0) line["robot"] = e.robot;
    if (e.other >= 0) line["other"] = e.other;
    if (e.value != 0.0) line["value"] = e.value;
    if (e.kind == EventKind::SiteArrived) {
      line["x"] = e.x;
      line["y"] = e.y;
    }
    out << line.dump() << '\n';
  }
}

}  // namespace coba::sim
