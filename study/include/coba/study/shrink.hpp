// Shrinking an instance on which a method misbehaves (docs/gap-study.md):
// delete one piece at a time while the misbehaviour persists and the
// instance stays valid, within a budget of reruns and seconds.
#pragma once

#include <functional>
#include <vector>

#include "coba/model/instance.hpp"
#include "coba/study/study.hpp"

namespace coba::study {

/// Invariants: runs >= 1; seconds >= 0 (0: no time budget).
struct ShrinkBudget {
  int runs = 4000;
  double seconds = 0.0;
};

/// Invariants: instance valid; runs <= budget.runs.
struct Shrunk {
  model::Instance instance;
  int runs = 0;             ///< times `fails` was asked
  bool exhausted = false;   ///< the budget ran out before no single deletion kept it failing
};

/// Deletes subtrees, robots, constraints, milestones, windows, bids and
/// reserves one at a time (the biggest first) while `fails` still holds and
/// the instance stays valid, until no single deletion keeps it failing or the
/// budget is spent.
[[nodiscard]] Shrunk shrink_instance(const model::Instance& instance,
                                     const std::function<bool(const model::Instance&)>& fails, const ShrinkBudget& budget);

/// "The method still misbehaves the same way on `candidate`": the same
/// outcome (for a crash, the same signal), rerunning the exact solver for the
/// reference when the misbehaviour is a cost below it.
[[nodiscard]] bool still_misbehaves(const Misbehaviour& original, const model::Instance& candidate, const StudyOptions& options);

/// The misbehaviour's instance shrunk with still_misbehaves().
[[nodiscard]] Shrunk shrink_misbehaviour(const Misbehaviour& original, const StudyOptions& options, const ShrinkBudget& budget);

/// Every misbehaviour shrunk, in their order, options.jobs at a time (each
/// with its own budget).
[[nodiscard]] std::vector<Shrunk> shrink_all(const std::vector<Misbehaviour>& found, const StudyOptions& options,
                                             const ShrinkBudget& budget);

}  // namespace coba::study
