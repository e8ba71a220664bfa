#include "coba/verify/json.hpp"

namespace coba::verify {
namespace {

const char* source_name(MilestoneSource source) {
  switch (source) {
    case MilestoneSource::Fixed: return "fixed";
    case MilestoneSource::Given: return "given";
    case MilestoneSource::Found: return "found";
  }
  return "?";
}

}  // namespace

nlohmann::ordered_json report_json(const Report& report) {
  using nlohmann::ordered_json;
  ordered_json doc;
  doc["valid"] = report.valid();
  doc["epsilon"] = report.epsilon;
  doc["computed_total_cost"] =
      report.computed_total_cost ? ordered_json(*report.computed_total_cost) : ordered_json(nullptr);
  ordered_json violations = ordered_json::array();
  for (const Violation& v : report.violations) {
    violations.push_back({{"rule", v.rule},
                          {"message", v.message},
                          {"hint", v.hint},
                          {"nodes", v.nodes},
                          {"robots", v.robots},
                          {"awards", v.awards},
                          {"points", v.points}});
  }
  doc["violations"] = std::move(violations);
  ordered_json intervals = ordered_json::array();
  for (const NodeInterval& i : report.intervals) {
    intervals.push_back({{"node", i.node},
                         {"start", i.start},
                         {"end", i.end},
                         {"awarded", i.awarded},
                         {"award", i.award >= 0 ? ordered_json(i.award) : ordered_json(nullptr)},
                         {"checked", i.checked},
                         {"partial", i.partial}});
  }
  doc["intervals"] = std::move(intervals);
  ordered_json milestones = ordered_json::array();
  for (const MilestoneTime& m : report.milestones) {
    milestones.push_back(
        {{"milestone", m.milestone}, {"owner", m.owner}, {"time", m.time}, {"source", source_name(m.source)}});
  }
  doc["milestones"] = std::move(milestones);
  return doc;
}

}  // namespace coba::verify
