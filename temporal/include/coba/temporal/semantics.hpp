// Endpoint semantics: the definition of every basic relation.
//
// This is the single source of truth of the algebra: each basic relation is a
// condition on the order of the endpoints of its two variables. Everything in
// algebra.hpp is derived from basic_between() by enumeration.
#pragma once

#include <cstdint>

#include "coba/temporal/relation.hpp"

namespace coba::temporal {

/// Endpoints of a variable. Invariant: lo < hi for an interval, lo == hi for a point.
struct Endpoints {
  std::int64_t lo = 0;
  std::int64_t hi = 0;
};

/// Which basic relation of `pair` holds between x and y; -1 when the endpoints
/// do not fit the sorts (an interval with lo >= hi, a point with lo != hi).
[[nodiscard]] int basic_between(SortPair pair, Endpoints x, Endpoints y);

}  // namespace coba::temporal
