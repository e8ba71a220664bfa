// The algebra: tables re-derived from endpoint semantics, subclasses counted,
// and the algebraic laws checked by property tests.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "coba/temporal/algebra.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::temporal {
namespace {

constexpr Sort kI = Sort::Interval, kP = Sort::Point;
const std::array<SortTriple, 8> kTriples{{{kI, kI, kI}, {kI, kI, kP}, {kI, kP, kI}, {kI, kP, kP},
                                          {kP, kI, kI}, {kP, kI, kP}, {kP, kP, kI}, {kP, kP, kP}}};

// Endpoints of a sort with values in [0, 8): an independent, wider grid
// than the algebra's own enumeration.
std::vector<Endpoints> grid(Sort s) {
  std::vector<Endpoints> out;
  for (int lo = 0; lo < 8; ++lo) {
    for (int hi = lo; hi < 8; ++hi) {
      if ((s == kP) == (lo == hi)) out.push_back({lo, hi});
    }
  }
  return out;
}

Relation naive_compose(Relation a, Relation b, SortTriple t) {
  Relation out{};
  for (int i = 0; i < 13; ++i) {
    if (!a.has(i)) continue;
    for (int j = 0; j < 13; ++j) {
      if (b.has(j)) out |= algebra().compose_basic(i, j, t);
    }
  }
  return out;
}

TEST(Algebra, CompositionTablesMatchEndpointEnumeration) {
  for (const SortTriple t : kTriples) {
    const SortPair xz{t.x, t.z}, zy{t.z, t.y}, xy{t.x, t.y};
    std::vector<Relation> derived(13 * 13);
    for (const auto x : grid(t.x)) {
      for (const auto z : grid(t.z)) {
        for (const auto y : grid(t.y)) {
          derived[static_cast<std::size_t>(basic_between(xz, x, z) * 13 + basic_between(zy, z, y))] |=
              Relation::basic(basic_between(xy, x, y));
        }
      }
    }
    for (int a = 0; a < basic_count(xz); ++a) {
      for (int b = 0; b < basic_count(zy); ++b) {
        EXPECT_EQ(algebra().compose_basic(a, b, t), derived[static_cast<std::size_t>(a * 13 + b)])
            << basic_name(xz, a) << " o " << basic_name(zy, b) << " triple " << t.index();
        EXPECT_EQ(algebra().compose(Relation::basic(a), Relation::basic(b), t),
                  derived[static_cast<std::size_t>(a * 13 + b)]);
      }
    }
  }
}

TEST(Algebra, WellKnownAllenEntries) {
  using namespace allen;
  auto comp = [](int a, int b) { return algebra().compose_allen(Relation::basic(a), Relation::basic(b)); };
  EXPECT_EQ(comp(kBefore, kBefore), Relation::basic(kBefore));
  EXPECT_EQ(comp(kMeets, kMeets), Relation::basic(kBefore));
  EXPECT_EQ(comp(kDuring, kDuring), Relation::basic(kDuring));
  EXPECT_EQ(comp(kBefore, kAfter), kUniversal);
  EXPECT_EQ(comp(kDuring, kContains), kUniversal);
  int universal_entries = 0;
  for (int a = 0; a < 13; ++a) {
    for (int b = 0; b < 13; ++b) universal_entries += comp(a, b) == kUniversal ? 1 : 0;
  }
  EXPECT_EQ(universal_entries, 3);
  EXPECT_EQ(format_relation(comp(kOverlaps, kOverlappedBy), kIntervalInterval), "( = d di o oi s si f fi )");
}

TEST(Algebra, SplitTableCompositionMatchesNaiveOnAllSmallSets) {
  // Every pair of relations with at most 3 basics (378 of each), every triple.
  for (const SortTriple t : kTriples) {
    const int na = basic_count({t.x, t.z}), nb = basic_count({t.z, t.y});
    for (unsigned a = 0; a < (1U << na); ++a) {
      if (std::popcount(a) > 3) continue;
      for (unsigned b = 0; b < (1U << nb); ++b) {
        if (std::popcount(b) > 3) continue;
        const Relation ra{static_cast<std::uint16_t>(a)}, rb{static_cast<std::uint16_t>(b)};
        ASSERT_EQ(algebra().compose(ra, rb, t), naive_compose(ra, rb, t));
      }
    }
  }
}

TEST(Algebra, AllenLeftRowsComposeAsTheFourTables) {
  // Every left operand against 135 right operands (a stride of 61, from an
  // offset that varies with it): each of the 128 + 64 row entries is read.
  AllenLeft left;
  for (unsigned a = 0; a < 8192; ++a) {
    const Relation ra{static_cast<std::uint16_t>(a)};
    algebra().allen_left(ra, left);
    for (unsigned b = (a * 7919U) % 61U; b < 8192; b += 61) {
      const Relation rb{static_cast<std::uint16_t>(b)};
      ASSERT_EQ(left.compose(rb), algebra().compose_allen(ra, rb)) << a << " o " << b;
    }
  }
}

TEST(Algebra, ConverseMatchesSemantics) {
  for (const SortPair pair : {kIntervalInterval, kIntervalPoint, kPointInterval, kPointPoint}) {
    for (const auto x : grid(pair.x)) {
      for (const auto y : grid(pair.y)) {
        const int b = basic_between(pair, x, y);
        EXPECT_EQ(algebra().converse(Relation::basic(b), pair), Relation::basic(basic_between(pair.flipped(), y, x)));
      }
    }
  }
}

TEST(Algebra, SubclassCounts) {
  int horn = 0, point = 0;
  for (unsigned r = 0; r < 8192; ++r) {
    horn += algebra().is_ord_horn({static_cast<std::uint16_t>(r)}, kIntervalInterval) ? 1 : 0;
    point += algebra().is_pointisable({static_cast<std::uint16_t>(r)}, kIntervalInterval) ? 1 : 0;
  }
  // Nebel & Bürckert: 868 ORD-Horn relations; van Beek: 188 pointisable ones
  // (both counts include the empty relation).
  EXPECT_EQ(horn, 868);
  EXPECT_EQ(point, 188);
  // Pointisable ⊂ ORD-Horn; every basic and the universal relation are in both.
  for (unsigned r = 0; r < 8192; ++r) {
    const Relation rel{static_cast<std::uint16_t>(r)};
    if (algebra().is_pointisable(rel, kIntervalInterval)) {
      EXPECT_TRUE(algebra().is_ord_horn(rel, kIntervalInterval));
    }
  }
  for (int b = 0; b < 13; ++b) EXPECT_TRUE(algebra().is_pointisable(Relation::basic(b), kIntervalInterval));
  EXPECT_TRUE(algebra().is_ord_horn(allen::kUniversal, kIntervalInterval));
  // The point algebra is entirely ORD-Horn.
  for (unsigned r = 0; r < 8; ++r) EXPECT_TRUE(algebra().is_ord_horn({static_cast<std::uint16_t>(r)}, kPointPoint));
}

TEST(Algebra, OrdHornClosedUnderCompositionIntersectionConverse) {
  std::vector<Relation> horn;
  for (unsigned r = 0; r < 8192; ++r) {
    if (algebra().is_ord_horn({static_cast<std::uint16_t>(r)}, kIntervalInterval)) horn.push_back({static_cast<std::uint16_t>(r)});
  }
  for (std::size_t a = 0; a < horn.size(); a += 7) {
    EXPECT_TRUE(algebra().is_ord_horn(algebra().converse(horn[a], kIntervalInterval), kIntervalInterval));
    for (std::size_t b = 0; b < horn.size(); b += 5) {
      EXPECT_TRUE(algebra().is_ord_horn(algebra().compose_allen(horn[a], horn[b]), kIntervalInterval));
      EXPECT_TRUE(algebra().is_ord_horn(horn[a] & horn[b], kIntervalInterval));
    }
  }
}

TEST(Algebra, SplitsCoverWithOrdHornSubsets) {
  for (const SortPair pair : {kIntervalInterval, kIntervalPoint, kPointInterval, kPointPoint}) {
    for (unsigned r = 0; r < (1U << basic_count(pair)); ++r) {
      const Relation rel{static_cast<std::uint16_t>(r)};
      Relation covered{};
      for (const Relation piece : algebra().ord_horn_split(rel, pair)) {
        EXPECT_TRUE(rel.contains(piece));
        EXPECT_TRUE(algebra().is_ord_horn(piece, pair));
        covered |= piece;
      }
      EXPECT_EQ(covered, rel);
      if (algebra().is_ord_horn(rel, pair) && !rel.empty()) {
        EXPECT_EQ(algebra().ord_horn_split(rel, pair).size(), 1U);
      }
    }
  }
}

TEST(Algebra, UniversalAbsorbs) { EXPECT_TRUE(algebra().universal_absorbs()); }

TEST(Algebra, NamesRoundTrip) {
  for (const SortPair pair : {kIntervalInterval, kIntervalPoint, kPointInterval, kPointPoint}) {
    for (int b = 0; b < basic_count(pair); ++b) EXPECT_EQ(parse_basic(pair, basic_name(pair, b)), b);
  }
  EXPECT_EQ(parse_basic(kIntervalInterval, "b"), allen::kBefore);
  EXPECT_FALSE(parse_basic(kPointPoint, "d").has_value());
}

// --- Laws, as properties over random relations of random sort triples. ---

Relation random_relation(SortPair pair) {
  return {static_cast<std::uint16_t>(*rc::gen::inRange<unsigned>(0, 1U << basic_count(pair)))};
}
SortTriple random_triple() { return kTriples[static_cast<std::size_t>(*rc::gen::inRange(0, 8))]; }

RC_GTEST_PROP(AlgebraLaws, ConverseIsAnInvolution, ()) {
  const SortTriple t = random_triple();
  const SortPair pair{t.x, t.y};
  const Relation r = random_relation(pair);
  RC_ASSERT(algebra().converse(algebra().converse(r, pair), pair.flipped()) == r);
}

RC_GTEST_PROP(AlgebraLaws, ConverseOfCompositionIsCompositionOfConverses, ()) {
  const SortTriple t = random_triple();
  const Relation a = random_relation({t.x, t.z}), b = random_relation({t.z, t.y});
  const Relation lhs = algebra().converse(algebra().compose(a, b, t), {t.x, t.y});
  const Relation rhs = algebra().compose(algebra().converse(b, {t.z, t.y}), algebra().converse(a, {t.x, t.z}), {t.y, t.z, t.x});
  RC_ASSERT(lhs == rhs);
}

RC_GTEST_PROP(AlgebraLaws, CompositionDistributesOverUnion, ()) {
  const SortTriple t = random_triple();
  const Relation a = random_relation({t.x, t.z}), b = random_relation({t.z, t.y}), c = random_relation({t.z, t.y});
  RC_ASSERT(algebra().compose(a, b | c, t) == (algebra().compose(a, b, t) | algebra().compose(a, c, t)));
  RC_ASSERT(algebra().compose(b | c, algebra().converse(a, {t.x, t.z}), {t.y, t.z, t.x}) ==
            (algebra().compose(b, algebra().converse(a, {t.x, t.z}), {t.y, t.z, t.x}) |
             algebra().compose(c, algebra().converse(a, {t.x, t.z}), {t.y, t.z, t.x})));
}

RC_GTEST_PROP(AlgebraLaws, CompositionIsAssociative, ()) {
  const Sort s[4] = {*rc::gen::element(kI, kP), *rc::gen::element(kI, kP), *rc::gen::element(kI, kP),
                     *rc::gen::element(kI, kP)};
  const Relation a = random_relation({s[0], s[1]}), b = random_relation({s[1], s[2]}), c = random_relation({s[2], s[3]});
  const Relation left = algebra().compose(algebra().compose(a, b, {s[0], s[1], s[2]}), c, {s[0], s[2], s[3]});
  const Relation right = algebra().compose(a, algebra().compose(b, c, {s[1], s[2], s[3]}), {s[0], s[1], s[3]});
  RC_ASSERT(left == right);
}

RC_GTEST_PROP(AlgebraLaws, IdentityIsNeutral, ()) {
  const SortTriple t = random_triple();
  const Relation r = random_relation({t.x, t.y});
  RC_ASSERT(algebra().compose(Algebra::identity(t.x), r, {t.x, t.x, t.y}) == r);
  RC_ASSERT(algebra().compose(r, Algebra::identity(t.y), {t.x, t.y, t.y}) == r);
}

RC_GTEST_PROP(AlgebraLaws, CompositionIsSoundOnEndpoints, ()) {
  const SortTriple t = random_triple();
  auto draw = [](Sort s) {
    const auto lo = *rc::gen::inRange<std::int64_t>(-50, 50);
    return Endpoints{lo, s == kP ? lo : lo + *rc::gen::inRange<std::int64_t>(1, 40)};
  };
  const Endpoints x = draw(t.x), z = draw(t.z), y = draw(t.y);
  const int xz = basic_between({t.x, t.z}, x, z), zy = basic_between({t.z, t.y}, z, y), xy = basic_between({t.x, t.y}, x, y);
  RC_ASSERT(algebra().compose_basic(xz, zy, t).has(xy));
}

}  // namespace
}  // namespace coba::temporal
