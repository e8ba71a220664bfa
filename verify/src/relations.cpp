#include "coba/verify/relations.hpp"

#include "coba/temporal/relation.hpp"

namespace coba::verify {

namespace allen = temporal::allen;

// Bit indices of the interval-point sort pair (relation.hpp: > si di fi <).
namespace ip {
inline constexpr int kAfter = 0, kStartedBy = 1, kContains = 2, kFinishedBy = 3, kBefore = 4;
}  // namespace ip

int compare(double a, double b, double eps) {
  if (a < b - eps) return -1;
  if (a > b + eps) return 1;
  return 0;
}

int allen_relation(double xs, double xe, double ys, double ye, double eps) {
  if (compare(xe, ys, eps) < 0) return allen::kBefore;
  if (compare(xe, ys, eps) == 0) return allen::kMeets;
  if (compare(xs, ye, eps) > 0) return allen::kAfter;
  if (compare(xs, ye, eps) == 0) return allen::kMetBy;
  // The intervals share more than a point: the relation is fixed by how the
  // starts and the ends compare.
  const int starts = compare(xs, ys, eps);
  const int ends = compare(xe, ye, eps);
  if (starts == 0) {
    if (ends == 0) return allen::kEquals;
    return ends < 0 ? allen::kStarts : allen::kStartedBy;
  }
  if (ends == 0) return starts > 0 ? allen::kFinishes : allen::kFinishedBy;
  if (starts < 0) return ends < 0 ? allen::kOverlaps : allen::kContains;
  return ends < 0 ? allen::kDuring : allen::kOverlappedBy;
}

int interval_point_relation(double xs, double xe, double p, double eps) {
  if (compare(xe, p, eps) < 0) return ip::kBefore;
  if (compare(xe, p, eps) == 0) return ip::kFinishedBy;
  if (compare(xs, p, eps) > 0) return ip::kAfter;
  if (compare(xs, p, eps) == 0) return ip::kStartedBy;
  return ip::kContains;
}

}  // namespace coba::verify
