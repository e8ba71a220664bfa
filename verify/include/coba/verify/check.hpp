// The offline checker of one allocation against its instance (SPEC §4,
// docs/allocation-format.md "What coba verify checks"). It recomputes every
// node interval and every relation from the numbers and reports every
// violation, not only the first; it shares no solving code with temporal/.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coba/model/allocation.hpp"
#include "coba/model/instance.hpp"

namespace coba::verify {

/// Invariant: epsilon >= 0 and finite. Numbers are compared with it:
/// a <= b means a <= b + epsilon, a = b means |a - b| <= epsilon,
/// a < b means a < b - epsilon.
struct CheckOptions {
  double epsilon = 1e-6;
};

/// The rule names, as printed and as in docs/allocation-format.md. The last
/// two are the Award/Allocation invariants of allocation.hpp that the reader
/// leaves to the checker.
namespace rule {
inline constexpr std::string_view kUnknownNode = "unknown-node";
inline constexpr std::string_view kUnknownRobot = "unknown-robot";
inline constexpr std::string_view kDuplicateAward = "duplicate-award";
inline constexpr std::string_view kCutTwoAwardsOnPath = "cut-two-awards-on-path";
inline constexpr std::string_view kCutOrTwoBranches = "cut-or-two-branches";
inline constexpr std::string_view kCutUncovered = "cut-uncovered";
inline constexpr std::string_view kNoSuchBid = "no-such-bid";
inline constexpr std::string_view kInvalidIndirectBid = "invalid-indirect-bid";
inline constexpr std::string_view kAcquaintanceZero = "acquaintance-zero";
inline constexpr std::string_view kRobotUsedTwice = "robot-used-twice";
inline constexpr std::string_view kWrongType = "wrong-type";
inline constexpr std::string_view kEarlyStart = "early-start";
inline constexpr std::string_view kWindow = "window";
inline constexpr std::string_view kAllen = "allen";
inline constexpr std::string_view kIntervalPoint = "interval-point";
inline constexpr std::string_view kMilestone = "milestone";
inline constexpr std::string_view kReserveOverlap = "reserve-overlap";
inline constexpr std::string_view kCost = "cost";
inline constexpr std::string_view kEnd = "end";
/// An award whose winner fields do not match its kind (Direct: robot only;
/// Indirect: robot and executor; Reserve: neither), or whose start is not finite.
inline constexpr std::string_view kMalformedAward = "malformed-award";
/// A milestone time given for an id that is no milestone of the instance.
inline constexpr std::string_view kUnknownMilestone = "unknown-milestone";
}  // namespace rule

/// One broken rule. Invariants: rule is one of the names above; message is
/// non-empty and carries the numbers (`t2 [10, 25] and t4 [20, 30]: required
/// {< m}, actual o`); nodes and robots are the ids involved (robots: the
/// winners, relays and executors concerned; the auctioneer for reserve
/// awards), in the order the message names them; awards are the indices (into
/// Allocation::awards) of the awards concerned, for a violation about awards
/// (empty for one about the tree alone, such as an uncovered leaf); points
/// are the time points involved (absolute times, milestone times), for drawing.
struct Violation {
  std::string rule;
  std::vector<std::string> nodes;
  std::vector<std::string> robots;
  std::vector<int> awards;
  std::vector<double> points;
  std::string message;
  std::string hint;
  /// "rule: message (hint: hint)".
  [[nodiscard]] std::string describe() const;
};

/// The interval of one node as the checker computed it. Invariant: start <
/// end (durations are > 0). awarded ⇔ award >= 0: the interval of award
/// `award` (an index into Allocation::awards), [start, start + duration of its
/// winning bid or reserve]; otherwise an AND node above the cut (the hull of
/// its children) or an OR node above the cut (its chosen child's interval).
/// checked: the node is on or above the cut, so its window and the
/// constraints on it are checked (false for an award below another award and
/// for a second award on one node). partial: above the cut with some child's
/// interval unknown; the true interval contains this one, so only its window
/// (which a wider interval breaks too) is checked against it.
struct NodeInterval {
  std::string node;
  double start = 0.0;
  double end = 0.0;
  bool awarded = false;
  int award = -1;
  bool checked = true;
  bool partial = false;
};

/// Where a milestone's time came from.
enum class MilestoneSource {
  Fixed,  ///< the instance fixes it (`at`)
  Given,  ///< the allocation gives it
  Found,  ///< free and not given: the checker found this time satisfying all
          ///< its constraints within its AND node's interval
};

/// The time of a milestone of an AND node above the cut. Invariant: owner is
/// the AND node carrying it; time finite.
struct MilestoneTime {
  std::string milestone;
  std::string owner;
  double time = 0.0;
  MilestoneSource source = MilestoneSource::Fixed;
};

/// Invariants: valid() ⇔ violations empty; intervals lists every node whose
/// interval could be computed (awards with a known winner and finite start,
/// nodes above the cut whose chosen children have one), in tree pre-order,
/// awards on one node in award order; milestones lists the milestones of AND
/// nodes above the cut whose time is known or was found; computed_total_cost
/// is the sum of the winners' costs over all awards, empty when some award
/// has no such winner (unknown node or robot, no such bid).
struct Report {
  std::vector<Violation> violations;
  std::vector<NodeInterval> intervals;
  std::vector<MilestoneTime> milestones;
  std::optional<double> computed_total_cost;
  double epsilon = 0.0;
  [[nodiscard]] bool valid() const { return violations.empty(); }
  /// The checked interval of `node` (nullptr if none).
  [[nodiscard]] const NodeInterval* interval_of(std::string_view node) const;
};

/// Checks `allocation` against `instance`, every rule. Requires
/// model::validate(instance) to be empty (the allocation may be anything).
[[nodiscard]] Report check_allocation(const model::Instance& instance, const model::Allocation& allocation,
                                      const CheckOptions& options = {});

}  // namespace coba::verify
