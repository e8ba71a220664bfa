#include "coba/temporal/semantics.hpp"

namespace coba::temporal {
namespace {

// Sign of a - b: -1, 0, +1.
int cmp(std::int64_t a, std::int64_t b) { return (a > b) - (a < b); }

bool fits(Sort sort, Endpoints e) {
  return sort == Sort::Interval ? e.lo < e.hi : e.lo == e.hi;
}

// Allen's definitions, x = [a, b], y = [c, d].
int allen_between(Endpoints x, Endpoints y) {
  const int ac = cmp(x.lo, y.lo), ad = cmp(x.lo, y.hi);
  const int bc = cmp(x.hi, y.lo), bd = cmp(x.hi, y.hi);
  if (bc < 0) return allen::kBefore;                       // b < c
  if (ad > 0) return allen::kAfter;                        // a > d
  if (bc == 0) return allen::kMeets;                       // b = c
  if (ad == 0) return allen::kMetBy;                       // a = d
  if (ac == 0 && bd == 0) return allen::kEquals;           // a = c, b = d
  if (ac == 0) return bd < 0 ? allen::kStarts : allen::kStartedBy;
  if (bd == 0) return ac > 0 ? allen::kFinishes : allen::kFinishedBy;
  if (ac > 0 && bd < 0) return allen::kDuring;             // c < a, b < d
  if (ac < 0 && bd > 0) return allen::kContains;           // a < c, d < b
  return ac < 0 ? allen::kOverlaps : allen::kOverlappedBy; // a < c < b < d, or converse
}

// Vilain's point-interval relations, in the order  < s d f >.
int point_interval_between(std::int64_t p, Endpoints y) {
  if (p < y.lo) return 0;
  if (p == y.lo) return 1;
  if (p < y.hi) return 2;
  if (p == y.hi) return 3;
  return 4;
}

}  // namespace

int basic_between(SortPair pair, Endpoints x, Endpoints y) {
  if (!fits(pair.x, x) || !fits(pair.y, y)) return -1;
  switch (pair.index()) {
    case 0: return allen_between(x, y);
    case 1: return point_interval_between(y.lo, x);  // interval-point: > si di fi <
    case 2: return point_interval_between(x.lo, y);
    default: return cmp(x.lo, y.lo) + 1;                 // point-point: < = >
  }
}

}  // namespace coba::temporal
