// An allocation (SPEC §4): the cut, the winner of each awarded node and its
// start time. This is what any allocator emits for `coba verify`
// (docs/allocation-format.md): node ids, winners, start times — the intervals
// of the nodes above the cut follow from them (SPEC §2), and durations come
// from the winning bids.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace coba::model {

/// Who wins an awarded node.
enum class WinnerKind {
  Direct,    ///< `robot` executes the node on its direct bid
  Indirect,  ///< `robot` relays to `executor` on its indirect bid
  Reserve,   ///< the auctioneer keeps the leaf at its reserve
};

/// One awarded node. Invariants (checked by verify/, not by the reader,
/// since a wrong allocation must still be representable): node names a node of
/// the instance; Direct ⇒ robot set, executor empty; Indirect ⇒ both set;
/// Reserve ⇒ both empty; start finite.
struct Award {
  std::string node;
  WinnerKind winner = WinnerKind::Direct;
  std::string robot;
  std::string executor;
  double start = 0.0;
  std::optional<double> cost;  ///< as reported by the allocator (checked if set)
  std::optional<double> end;   ///< as reported by the allocator (checked if set)
};

/// Invariants: see Award. `milestones` optionally fixes the times of free
/// milestones; otherwise the checker finds whether some time fits.
struct Allocation {
  std::vector<Award> awards;
  std::optional<double> total_cost;  ///< as reported (checked if set)
  std::map<std::string, double> milestones;
  std::string method;  ///< who produced it (free text)
};

}  // namespace coba::model
