// The interval-point algebra, derived from endpoint semantics.
//
// Nothing here is typed in: every table is computed from the definition of the
// basic relations on endpoints (semantics.hpp), by enumerating the orders of
// the endpoints of two or three variables. tests/temporal re-derives them.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <vector>

#include "coba/temporal/relation.hpp"

namespace coba::temporal {

/// The sorts of three variables x, z, y for a composition R_xz ∘ R_zy.
struct SortTriple {
  Sort x = Sort::Interval;
  Sort z = Sort::Interval;
  Sort y = Sort::Interval;
  [[nodiscard]] constexpr int index() const {
    return static_cast<int>(x) * 4 + static_cast<int>(z) * 2 + static_cast<int>(y);
  }
};

/// r ∘ · for one fixed Allen relation r: its four partial tables OR-ed into
/// two, so each composition is two look-ups (path consistency composes one
/// edge's relation with every relation of its triangles).
struct AllenLeft {
  std::array<std::uint16_t, 128> lo{};  // by the low 7 bits of the right operand
  std::array<std::uint16_t, 64> hi{};   // by its high 6 bits
  [[nodiscard]] Relation compose(Relation b) const {
    return {static_cast<std::uint16_t>(lo[b.bits & 127U] | hi[static_cast<unsigned>(b.bits) >> 7])};
  }
};

class Algebra {
 public:
  /// Derives every table; takes a few milliseconds.
  Algebra();

  [[nodiscard]] Relation converse(Relation rel, SortPair pair) const {
    return converse_[static_cast<std::size_t>(pair.index())][rel.bits];
  }

  /// R_xz ∘ R_zy: the relations between x and y compatible with a ∈ R_xz, b ∈ R_zy.
  [[nodiscard]] Relation compose(Relation a, Relation b, SortTriple sorts) const {
    return split_[static_cast<std::size_t>(sorts.index())].compose(a, b);
  }
  /// Allen composition (all three variables intervals): the hot path, with
  /// the split at bit 7 fixed at compile time.
  [[nodiscard]] Relation compose_allen(Relation a, Relation b) const {
    const unsigned a_lo = a.bits & 127U, a_hi = static_cast<unsigned>(a.bits) >> 7;
    const unsigned b_lo = b.bits & 127U, b_hi = static_cast<unsigned>(b.bits) >> 7;
    return {static_cast<std::uint16_t>(allen_ll_[(a_lo << 7) | b_lo] | allen_lh_[(a_lo << 6) | b_hi] |
                                       allen_hl_[(a_hi << 7) | b_lo] | allen_hh_[(a_hi << 6) | b_hi])};
  }
  /// The row r ∘ · of compose_allen, for composing r with many relations.
  void allen_left(Relation r, AllenLeft& out) const {
    const unsigned r_lo = r.bits & 127U, r_hi = static_cast<unsigned>(r.bits) >> 7;
    const std::uint16_t* const ll = allen_ll_.data() + (r_lo << 7);
    const std::uint16_t* const hl = allen_hl_.data() + (r_hi << 7);
    const std::uint16_t* const lh = allen_lh_.data() + (r_lo << 6);
    const std::uint16_t* const hh = allen_hh_.data() + (r_hi << 6);
    for (std::size_t b = 0; b < 128; ++b) out.lo[b] = static_cast<std::uint16_t>(ll[b] | hl[b]);
    for (std::size_t b = 0; b < 64; ++b) out.hi[b] = static_cast<std::uint16_t>(lh[b] | hh[b]);
  }
  /// Composition of two basic relations, from the derived basic table.
  [[nodiscard]] Relation compose_basic(int a, int b, SortTriple sorts) const {
    return basic_composition_[static_cast<std::size_t>(sorts.index())]
                             [static_cast<std::size_t>(a * 13 + b)];
  }

  /// The identity relation of a variable with itself ("=" or, for points, "=").
  [[nodiscard]] static Relation identity(Sort sort) {
    return Relation::basic(sort == Sort::Interval ? allen::kEquals : 1);
  }

  /// Membership in the ORD-Horn class (Nebel & Bürckert): relations definable by
  /// a conjunction of ORD-Horn clauses over the endpoints.
  [[nodiscard]] bool is_ord_horn(Relation rel, SortPair pair) const {
    return search_tables().ord_horn_[static_cast<std::size_t>(pair.index())][rel.bits] != 0;
  }
  /// Membership in the pointisable class: relations equal to the conjunction
  /// of their projections onto endpoint pairs.
  /// (Computed on each call: only tests and reports ask.)
  [[nodiscard]] bool is_pointisable(Relation rel, SortPair pair) const;
  /// A small cover of `rel` by ORD-Horn relations (each a subset of rel),
  /// largest first. {rel} itself when rel is ORD-Horn; empty for ∅.
  /// Computed on each call, in time 2^|rel| per piece: a search asks once per
  /// branching, and a table of all 4 × 8192 took 5 ms to derive, paid by
  /// every process that searches.
  [[nodiscard]] std::vector<Relation> ord_horn_split(Relation rel, SortPair pair) const;

  /// How little a relation constrains: the summed sizes of the compositions
  /// of its basic relations with every basic relation (a larger weight leaves
  /// more possibilities to the rest of a network).
  [[nodiscard]] int composition_weight(Relation rel, SortPair pair) const {
    return search_tables().weight_[static_cast<std::size_t>(pair.index())][rel.bits];
  }

  /// Dimension of a basic relation: how many of y's endpoints are free given
  /// x's (2 for < o d ..., 1 for m s f ..., 0 for =). Higher is "more generic".
  [[nodiscard]] int dimension(SortPair pair, int basic) const {
    return search_tables().dimension_[static_cast<std::size_t>(pair.index())][static_cast<std::size_t>(basic)];
  }

  /// The projections of `rel` onto the four endpoint comparisons
  /// q = (x- vs y-, x- vs y+, x+ vs y-, x+ vs y+): bits 3q..3q+2 say which of
  /// <, =, > occur among its basic relations.
  [[nodiscard]] std::uint16_t endpoint_projection(Relation rel, SortPair pair) const {
    return search_tables().projection_[static_cast<std::size_t>(pair.index())][rel.bits];
  }

  /// The basic relations of `rel`, most generic (highest dimension) first:
  /// the order in which searches over scenarios try them.
  [[nodiscard]] std::vector<Relation> basics_most_generic_first(Relation rel, SortPair pair) const;

  /// True when U ∘ r = U for every non-empty r of every sort triple: the
  /// property that lets path consistency skip universal edges.
  [[nodiscard]] bool universal_absorbs() const { return universal_absorbs_; }

 private:
  // Composition of relation sets by four look-ups: each operand is split into
  // its low 7 bits and the rest, and the four partial tables are OR-ed.
  struct SplitTable {
    int a_lo_bits = 0, a_hi_bits = 0, b_lo_bits = 0, b_hi_bits = 0;
    std::vector<std::uint16_t> ll, lh, hl, hh;
    [[nodiscard]] Relation compose(Relation a, Relation b) const {
      const unsigned a_lo = a.bits & ((1U << a_lo_bits) - 1U);
      const unsigned a_hi = static_cast<unsigned>(a.bits) >> 7;
      const unsigned b_lo = b.bits & ((1U << b_lo_bits) - 1U);
      const unsigned b_hi = static_cast<unsigned>(b.bits) >> 7;
      return {static_cast<std::uint16_t>(ll[(a_lo << b_lo_bits) | b_lo] |
                                         lh[(a_lo << b_hi_bits) | b_hi] |
                                         hl[(a_hi << b_lo_bits) | b_lo] |
                                         hh[(a_hi << b_hi_bits) | b_hi])};
    }
  };

  void derive_compositions();
  void derive_converses();
  // The tables only reasoning beyond path consistency needs (subclasses,
  // projections, weights) are derived on first use, so `coba temporal pc`
  // does not pay for them.
  void derive_subclasses() const;
  const Algebra& search_tables() const {
    std::call_once(search_once_, [this] { derive_subclasses(); });
    return *this;
  }

  std::array<std::vector<Relation>, 8> basic_composition_;  // [triple][a*13+b]
  std::array<SplitTable, 8> split_;
  std::array<std::uint16_t, 128 * 128> allen_ll_{};
  std::array<std::uint16_t, 128 * 64> allen_lh_{};
  std::array<std::uint16_t, 64 * 128> allen_hl_{};
  std::array<std::uint16_t, 64 * 64> allen_hh_{};
  std::array<std::vector<Relation>, 4> converse_;           // [pair][bits]
  mutable std::once_flag search_once_;
  mutable std::array<std::vector<std::uint8_t>, 4> ord_horn_;     // [pair][bits]
  mutable std::array<std::vector<std::uint16_t>, 4> projection_;  // [pair][bits]
  mutable std::array<std::vector<int>, 4> weight_;                // [pair][bits]
  mutable std::array<std::array<int, 13>, 4> dimension_{};
  bool universal_absorbs_ = false;
};

/// The one algebra instance: immutable, derived on first use, thread-safe.
[[nodiscard]] const Algebra& algebra();

}  // namespace coba::temporal
