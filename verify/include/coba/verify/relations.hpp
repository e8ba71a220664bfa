// Which basic relation holds between two intervals, or an interval and a
// point, read off the numbers with one tolerance. verify/ recomputes every
// relation itself (it shares no solving code with temporal/); only the bit
// order of coba::temporal::Relation is common, so that a relation set from the
// instance can be tested with Relation::has().
#pragma once

namespace coba::verify {

/// -1, 0, +1 for a < b, a = b, a > b with tolerance eps >= 0:
/// a < b iff a < b - eps, a = b iff |a - b| <= eps, a > b iff a > b + eps.
/// Exactly one holds for finite numbers.
[[nodiscard]] int compare(double a, double b, double eps);

/// The Allen basic relation of X=[xs, xe] to Y=[ys, ye], as a bit index of
/// coba::temporal::allen (= < > d di o oi m mi s si f fi). Requires xs < xe and
/// ys < ye; for intervals shorter than eps (which the comparisons cannot tell
/// from points) the result is still one relation, chosen by the fixed order
/// before, meets, after, met-by, then the start/end comparisons.
[[nodiscard]] int allen_relation(double xs, double xe, double ys, double ye, double eps);

/// The interval-point basic relation of X=[xs, xe] to point p, as a bit index
/// of the interval-point sort pair (> si di fi <: X after p, started by p,
/// contains p, finished by p, before p). Requires xs < xe.
[[nodiscard]] int interval_point_relation(double xs, double xe, double p, double eps);

}  // namespace coba::verify
