#include "coba/sim/report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace coba::sim {

Headline headline(const RunResult& r) {
  Headline h;
  h.steps = r.stats.steps;
  h.sites_issued = r.stats.sites_issued;
  h.nct = r.stats.nct;
  h.nft = r.stats.nft;
  h.open = r.sites_open;
  if (h.sites_issued > 0) h.success_pct = 100.0 * static_cast<double>(h.nct) / static_cast<double>(h.sites_issued);
  h.mean_subnetworks = r.stats.steps > 0 ? r.stats.subnetworks_sum / static_cast<double>(r.stats.steps) : 0.0;
  h.auctions = r.coordination.auctions;
  h.candidate_absent = r.coordination.auctions_candidate_absent;
  h.indirect_awards = r.coordination.indirect_awards;
  h.busy_bids = r.coordination.busy_bids;
  return h;
}

std::vector<std::pair<std::string, double>> headline_items(const Headline& h) {
  const auto d = [](std::int64_t v) { return static_cast<double>(v); };
  std::vector<std::pair<std::string, double>> items = {{"sites_issued", d(h.sites_issued)}, {"nct", d(h.nct)}, {"nft", d(h.nft)},
                                                       {"open", d(h.open)}};
  if (h.success_pct) items.emplace_back("success_pct", *h.success_pct);
  items.insert(items.end(), {{"mean_subnetworks", h.mean_subnetworks},
                             {"auctions", d(h.auctions)},
                             {"candidate_absent", d(h.candidate_absent)},
                             {"indirect_awards", d(h.indirect_awards)},
                             {"busy_bids", d(h.busy_bids)}});
  return items;
}

bool stat_is_integer(double value) {
  // The range first: casting a double outside int64's range (or NaN) is undefined.
  return std::abs(value) < 0x1.0p53 && value == std::trunc(value);
}

namespace {

nlohmann::ordered_json stat_json(double value) {
  if (stat_is_integer(value)) return static_cast<std::int64_t>(value);
  return value;
}

}  // namespace

std::string run_json(const RunResult& result, Approach approach, std::optional<std::size_t> run) {
  const Headline h = headline(result);
  // In the order of the doc (docs/sim.md), not sorted.
  nlohmann::ordered_json doc = nlohmann::ordered_json::object();
  doc["type"] = "run";
  if (run) doc["run"] = *run;
  doc["approach"] = to_string(approach);
  doc["seed"] = result.seed;
  doc["steps"] = h.steps;
  for (const auto& [name, value] : headline_items(h)) {
    doc[name] = stat_json(value);
    // success_pct follows open, null when no site was issued (headline_items leaves it out).
    if (name == "open" && !h.success_pct) doc["success_pct"] = nullptr;
  }
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  for (const auto& [name, value] : stat_items(result)) stats[name] = stat_json(value);
  doc["stats"] = std::move(stats);
  return doc.dump();
}

}  // namespace coba::sim
