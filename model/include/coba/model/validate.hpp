// validate(): everything that makes a well-formed instance meaningless, each
// with the JSON pointer of the offending member.
#pragma once

#include <string>
#include <vector>

#include "coba/model/instance.hpp"

namespace coba::model {

/// One problem. `path` is a JSON pointer into the instance document (the
/// writer's layout, docs/instance-format.md), e.g. "/tree/nodes/7/children/2".
struct Problem {
  std::string path;
  std::string message;
  /// "/tree/nodes/7/children/2: unknown node id \"t9\"".
  [[nodiscard]] std::string describe() const;
};

/// Every problem found (empty: the instance is meaningful). Checks ids
/// (unique, known), the tree (one root, no cycles, reachability, kinds,
/// children), constraints (siblings under an AND node, non-empty relations,
/// known milestones), numbers (finite, durations > 0, windows ordered,
/// speeds > 0), the acquaintance matrix (size, [0,1], a_ii = 1), bids and
/// reserves (known robot and node, one per key, SPEC §3 rules), the auctioneer.
[[nodiscard]] std::vector<Problem> validate(const Instance& instance);

}  // namespace coba::model
