// The Allen basic relation between two intervals given by exact numbers, for
// the code that builds instances (the checker in verify/ has its own).
#pragma once

#include "coba/temporal/relation.hpp"

namespace coba::model::detail {

/// Allen basic relation between [a0, a1] and [b0, b1] (a0 < a1, b0 < b1), exact.
inline int allen_between(double a0, double a1, double b0, double b1) {
  using namespace temporal::allen;
  if (a1 < b0) return kBefore;
  if (b1 < a0) return kAfter;
  if (a1 == b0) return kMeets;
  if (b1 == a0) return kMetBy;
  if (a0 == b0 && a1 == b1) return kEquals;
  if (a0 == b0) return a1 < b1 ? kStarts : kStartedBy;
  if (a1 == b1) return a0 > b0 ? kFinishes : kFinishedBy;
  if (a0 > b0 && a1 < b1) return kDuring;
  if (a0 < b0 && a1 > b1) return kContains;
  return a0 < b0 ? kOverlaps : kOverlappedBy;
}

}  // namespace coba::model::detail
