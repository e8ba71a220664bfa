// A Gantt chart of one checked allocation, as a standalone SVG document
// (`coba gantt`): one lane per executing robot, one for the auctioneer's
// reserve awards, the nodes above the cut as rows of their own; node windows
// shaded behind the bars; violations in red on the bars, connectors and time
// points they involve (an early start: a tick on its bar at the earliest start
// allowed), and listed in full under the chart. The subtitle (verdict, cost,
// awards, the allocation's method) and the list wrap to the chart's width.
#pragma once

#include <string>

#include "coba/model/allocation.hpp"
#include "coba/model/instance.hpp"
#include "coba/verify/check.hpp"

namespace coba::verify {

/// Requires `report` to be check_allocation(instance, allocation, ...).
[[nodiscard]] std::string render_gantt_svg(const model::Instance& instance, const model::Allocation& allocation,
                                           const Report& report);

}  // namespace coba::verify
