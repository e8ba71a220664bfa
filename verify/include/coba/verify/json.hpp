// The report as JSON: the members of each checked result of `coba verify
// --json` and `--jsonl`, after its instance, allocation and status
// (docs/command-line.md, "coba verify: many allocations"):
//   {"valid": bool, "epsilon": e, "computed_total_cost": x | null,
//    "violations": [{"rule", "message", "hint", "nodes", "robots", "awards", "points"}],
//    "intervals": [{"node", "start", "end", "awarded", "award", "checked", "partial"}],
//    "milestones": [{"milestone", "owner", "time", "source": "fixed"|"given"|"found"}]}
// ("award" is the index into the allocation's awards, null above the cut.)
#pragma once

#include <nlohmann/json.hpp>

#include "coba/verify/check.hpp"

namespace coba::verify {

[[nodiscard]] nlohmann::ordered_json report_json(const Report& report);

}  // namespace coba::verify
