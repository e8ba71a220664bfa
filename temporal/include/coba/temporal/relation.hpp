// Relations between two temporal variables (intervals or time points).
//
// A variable has a Sort: an Interval [x-, x+] with x- < x+, or a Point p
// (a degenerate interval, p- = p+). The basic relations between two variables
// depend on their sorts:
//   interval-interval: Allen's 13   = < > d di o oi m mi s si f fi
//   point-point:       3            < = >
//   point-interval:    Vilain's 5   < s d f >   (p before / starts / during /
//                                                finishes / after the interval)
//   interval-point:    their 5 converses  > si di fi <
// A Relation is a set of basic relations of one sort pair, stored as a bitset;
// bit k is the k-th basic relation in the order listed above. What a bit
// means is fixed by the sort pair, which the caller always knows (a network
// stores its variables' sorts).
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace coba::temporal {

enum class Sort : std::uint8_t { Interval = 0, Point = 1 };

/// The sorts of an ordered pair of variables (x, y).
struct SortPair {
  Sort x = Sort::Interval;
  Sort y = Sort::Interval;
  friend constexpr bool operator==(SortPair, SortPair) = default;
  /// 0..3: II, IP, PI, PP.
  [[nodiscard]] constexpr int index() const {
    return static_cast<int>(x) * 2 + static_cast<int>(y);
  }
  [[nodiscard]] constexpr SortPair flipped() const { return {y, x}; }
};

inline constexpr SortPair kIntervalInterval{Sort::Interval, Sort::Interval};
inline constexpr SortPair kPointPoint{Sort::Point, Sort::Point};
inline constexpr SortPair kPointInterval{Sort::Point, Sort::Interval};
inline constexpr SortPair kIntervalPoint{Sort::Interval, Sort::Point};

/// Number of basic relations of a sort pair: 13, 5, 5 or 3.
[[nodiscard]] constexpr int basic_count(SortPair pair) {
  constexpr std::array<int, 4> counts{13, 5, 5, 3};
  return counts[static_cast<std::size_t>(pair.index())];
}

/// A set of basic relations. Invariant (kept by every producer in coba): no
/// bit at or above basic_count(pair) of the pair it is used with.
struct Relation {
  std::uint16_t bits = 0;

  [[nodiscard]] constexpr bool empty() const { return bits == 0; }
  [[nodiscard]] constexpr int size() const { return std::popcount(bits); }
  [[nodiscard]] constexpr bool is_basic() const { return std::has_single_bit(bits); }
  [[nodiscard]] constexpr bool contains(Relation other) const {
    return (bits & other.bits) == other.bits;
  }
  [[nodiscard]] constexpr bool has(int basic) const { return ((bits >> basic) & 1U) != 0; }
  /// Index of the lowest basic relation in the set (undefined for empty).
  [[nodiscard]] constexpr int first() const { return std::countr_zero(bits); }

  friend constexpr Relation operator&(Relation a, Relation b) {
    return {static_cast<std::uint16_t>(a.bits & b.bits)};
  }
  friend constexpr Relation operator|(Relation a, Relation b) {
    return {static_cast<std::uint16_t>(a.bits | b.bits)};
  }
  constexpr Relation& operator&=(Relation b) { bits &= b.bits; return *this; }
  constexpr Relation& operator|=(Relation b) { bits |= b.bits; return *this; }
  friend constexpr bool operator==(Relation, Relation) = default;

  [[nodiscard]] static constexpr Relation basic(int index) {
    return {static_cast<std::uint16_t>(1U << index)};
  }
  [[nodiscard]] static constexpr Relation universal(SortPair pair) {
    return {static_cast<std::uint16_t>((1U << basic_count(pair)) - 1U)};
  }
};

/// Allen's basic relations, by bit index (interval-interval).
namespace allen {
inline constexpr int kEquals = 0, kBefore = 1, kAfter = 2, kDuring = 3, kContains = 4,
                     kOverlaps = 5, kOverlappedBy = 6, kMeets = 7, kMetBy = 8,
                     kStarts = 9, kStartedBy = 10, kFinishes = 11, kFinishedBy = 12;
inline constexpr int kCount = 13;
inline constexpr Relation kUniversal = Relation::universal(kIntervalInterval);
}  // namespace allen

/// Name of basic relation `basic` of `pair` (e.g. "di").
[[nodiscard]] std::string_view basic_name(SortPair pair, int basic);

/// Index of the basic relation of `pair` named `name`, if any. Besides the
/// canonical names, accepts "b"/"bi" for "<"/">" and "eq" for "=".
[[nodiscard]] std::optional<int> parse_basic(SortPair pair, std::string_view name);

/// What readers say of a name parse_basic does not know: "unknown relation
/// \"x\" between two intervals; expected one of: = < > d ...".
[[nodiscard]] std::string unknown_relation_message(SortPair pair, std::string_view name);

/// "( < m o )": the basic relations of `rel` in bit order, GQR style.
[[nodiscard]] std::string format_relation(Relation rel, SortPair pair);

/// Bare space-separated names "< m o" (empty string for the empty relation).
[[nodiscard]] std::string relation_names(Relation rel, SortPair pair);

}  // namespace coba::temporal
