// The checker's derived algebra against well-known facts of Allen's interval algebra
// and the point algebra.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <initializer_list>
#include <string>

#include "coba/proofs/endpoint_algebra.hpp"

namespace {

using coba::proofs::Algebra;
using coba::proofs::basic_count;
using coba::proofs::basic_index;
using coba::proofs::basic_names;
using coba::proofs::basic_of;
using coba::proofs::Endpoints;
using coba::proofs::format_relation;
using coba::proofs::Mask;
using coba::proofs::Sort;
using coba::proofs::universal;

constexpr Sort I = Sort::interval;
constexpr Sort P = Sort::point;
constexpr std::array<Sort, 2> kSorts = {I, P};

int bit(Sort a, Sort b, const char* name) {
  const auto k = basic_index(a, b, name);
  EXPECT_TRUE(k.has_value()) << name;
  return k.value_or(0);
}

Mask set(Sort a, Sort b, std::initializer_list<const char*> names) {
  Mask m = 0;
  for (const char* nm : names) m = static_cast<Mask>(m | (1u << bit(a, b, nm)));
  return m;
}

Mask allen(const char* b1, const char* b2) {
  return Algebra::instance().compose_basic(I, I, I, bit(I, I, b1), bit(I, I, b2));
}

Mask ii(std::initializer_list<const char*> names) { return set(I, I, names); }

TEST(EndpointAlgebra, NamesAndCountsPerSortPair) {
  EXPECT_EQ(basic_count(I, I), 13);
  EXPECT_EQ(basic_count(I, P), 5);
  EXPECT_EQ(basic_count(P, I), 5);
  EXPECT_EQ(basic_count(P, P), 3);
  const std::array<const char*, 13> allen_names = {"=", "<", ">", "d", "di", "o", "oi",
                                                   "m", "mi", "s", "si", "f", "fi"};
  for (std::size_t k = 0; k < allen_names.size(); ++k) EXPECT_EQ(basic_names(I, I)[k], allen_names[k]);
  EXPECT_EQ(format_relation(I, P, universal(I, P)), "( > si di fi < )");
  EXPECT_EQ(format_relation(P, I, universal(P, I)), "( < s d f > )");
  EXPECT_EQ(format_relation(P, P, universal(P, P)), "( < = > )");
  EXPECT_EQ(format_relation(I, I, 0), "( )");
  EXPECT_EQ(universal(I, I), 0x1FFF);
  EXPECT_FALSE(basic_index(P, P, "d").has_value());
  EXPECT_FALSE(basic_index(I, P, "s").has_value());
  EXPECT_FALSE(basic_index(P, I, "si").has_value());
}

TEST(EndpointAlgebra, BasicRelationsFromEndpoints) {
  EXPECT_EQ(basic_of(I, {0, 2}, I, {0, 2}), bit(I, I, "="));
  EXPECT_EQ(basic_of(I, {0, 1}, I, {2, 3}), bit(I, I, "<"));
  EXPECT_EQ(basic_of(I, {1, 2}, I, {0, 3}), bit(I, I, "d"));
  EXPECT_EQ(basic_of(I, {0, 2}, I, {1, 3}), bit(I, I, "o"));
  EXPECT_EQ(basic_of(I, {0, 1}, I, {1, 3}), bit(I, I, "m"));
  EXPECT_EQ(basic_of(I, {0, 1}, I, {0, 3}), bit(I, I, "s"));
  EXPECT_EQ(basic_of(I, {2, 3}, I, {0, 3}), bit(I, I, "f"));
  EXPECT_EQ(basic_of(I, {0, 3}, I, {2, 3}), bit(I, I, "fi"));
  EXPECT_EQ(basic_of(I, {2, 4}, P, {1, 1}), bit(I, P, ">"));
  EXPECT_EQ(basic_of(I, {2, 4}, P, {2, 2}), bit(I, P, "si"));
  EXPECT_EQ(basic_of(I, {2, 4}, P, {3, 3}), bit(I, P, "di"));
  EXPECT_EQ(basic_of(I, {2, 4}, P, {4, 4}), bit(I, P, "fi"));
  EXPECT_EQ(basic_of(I, {2, 4}, P, {5, 5}), bit(I, P, "<"));
  EXPECT_EQ(basic_of(P, {2, 2}, I, {2, 4}), bit(P, I, "s"));
  EXPECT_EQ(basic_of(P, {4, 4}, I, {2, 4}), bit(P, I, "f"));
  EXPECT_EQ(basic_of(P, {1, 1}, P, {1, 1}), bit(P, P, "="));
  EXPECT_EQ(basic_of(I, {2, 2}, I, {0, 1}), -1);  // not an interval
  EXPECT_EQ(basic_of(P, {0, 1}, I, {0, 1}), -1);  // not a point
}

TEST(EndpointAlgebra, DerivationIsConsistent) { EXPECT_TRUE(Algebra::instance().consistent()); }

TEST(EndpointAlgebra, WellKnownAllenEntries) {
  EXPECT_EQ(allen("<", "<"), ii({"<"}));
  EXPECT_EQ(allen(">", ">"), ii({">"}));
  EXPECT_EQ(allen("d", "d"), ii({"d"}));
  EXPECT_EQ(allen("m", "m"), ii({"<"}));
  EXPECT_EQ(allen("o", "oi"), ii({"o", "oi", "d", "di", "s", "si", "f", "fi", "="}));
  EXPECT_EQ(allen("o", "o"), ii({"<", "o", "m"}));
  EXPECT_EQ(allen("m", "mi"), ii({"f", "fi", "="}));
  EXPECT_EQ(allen("mi", "m"), ii({"s", "si", "="}));
  EXPECT_EQ(allen("s", "si"), ii({"s", "si", "="}));
  EXPECT_EQ(allen("f", "fi"), ii({"f", "fi", "="}));
  EXPECT_EQ(allen("d", "<"), ii({"<"}));
  EXPECT_EQ(allen("<", "d"), ii({"<", "o", "m", "d", "s"}));
  EXPECT_EQ(allen("di", "d"), ii({"o", "oi", "d", "di", "s", "si", "f", "fi", "="}));
  EXPECT_EQ(allen("s", "d"), ii({"d"}));
  EXPECT_EQ(allen("m", "d"), ii({"o", "d", "s"}));
}

TEST(EndpointAlgebra, AllenTableShape) {
  const auto& alg = Algebra::instance();
  int entries = 0, universal_entries = 0;
  for (int b1 = 0; b1 < 13; ++b1) {
    for (int b2 = 0; b2 < 13; ++b2) {
      ++entries;
      const Mask r = alg.compose_basic(I, I, I, b1, b2);
      EXPECT_NE(r, 0) << b1 << " " << b2;  // every composition of basics is satisfiable
      if (r == universal(I, I)) ++universal_entries;
    }
  }
  EXPECT_EQ(entries, 169);
  EXPECT_EQ(universal_entries, 3);
  EXPECT_EQ(allen("<", ">"), universal(I, I));
  EXPECT_EQ(allen(">", "<"), universal(I, I));
  EXPECT_EQ(allen("d", "di"), universal(I, I));
}

TEST(EndpointAlgebra, EqualityIsTheIdentity) {
  const auto& alg = Algebra::instance();
  for (Sort x : kSorts) {
    for (Sort y : kSorts) {
      const int eq_x = x == I ? bit(I, I, "=") : bit(P, P, "=");
      const int eq_y = y == I ? bit(I, I, "=") : bit(P, P, "=");
      for (int b = 0; b < basic_count(x, y); ++b) {
        EXPECT_EQ(alg.compose_basic(x, x, y, eq_x, b), Mask(1u << b));
        EXPECT_EQ(alg.compose_basic(x, y, y, b, eq_y), Mask(1u << b));
      }
    }
  }
}

TEST(EndpointAlgebra, PointAlgebra) {
  const auto& alg = Algebra::instance();
  EXPECT_EQ(alg.compose_basic(P, P, P, bit(P, P, "<"), bit(P, P, "<")), set(P, P, {"<"}));
  EXPECT_EQ(alg.compose_basic(P, P, P, bit(P, P, "<"), bit(P, P, ">")), universal(P, P));
  // A point during an interval that is before another interval is before it.
  EXPECT_EQ(alg.compose_basic(P, I, I, bit(P, I, "d"), bit(I, I, "<")), set(P, I, {"<"}));
  // An interval started by p, p before q: q is after the start of x.
  EXPECT_EQ(alg.compose_basic(I, P, P, bit(I, P, "si"), bit(P, P, "<")), set(I, P, {"di", "fi", "<"}));
  // Two points inside an interval: any order.
  EXPECT_EQ(alg.compose_basic(P, I, P, bit(P, I, "d"), bit(I, P, "di")), universal(P, P));
}

TEST(EndpointAlgebra, ConverseIsAnInvolution) {
  const auto& alg = Algebra::instance();
  for (Sort x : kSorts)
    for (Sort y : kSorts)
      for (int b = 0; b < basic_count(x, y); ++b)
        EXPECT_EQ(alg.converse_basic(y, x, alg.converse_basic(x, y, b)), b);
  EXPECT_EQ(alg.converse(I, I, ii({"<", "d", "s", "fi", "="})), ii({">", "di", "si", "f", "="}));
  EXPECT_EQ(alg.converse(I, I, ii({"o", "m"})), ii({"oi", "mi"}));
  EXPECT_EQ(alg.converse(I, P, set(I, P, {">", "si", "di", "fi", "<"})), set(P, I, {"<", "s", "d", "f", ">"}));
  EXPECT_EQ(alg.converse(I, P, set(I, P, {"si"})), set(P, I, {"s"}));
  EXPECT_EQ(alg.converse(P, P, set(P, P, {"<"})), set(P, P, {">"}));
}

TEST(EndpointAlgebra, ConverseOfACompositionIsTheReversedComposition) {
  const auto& alg = Algebra::instance();
  for (Sort x : kSorts)
    for (Sort z : kSorts)
      for (Sort y : kSorts)
        for (int b1 = 0; b1 < basic_count(x, z); ++b1)
          for (int b2 = 0; b2 < basic_count(z, y); ++b2)
            EXPECT_EQ(alg.converse(x, y, alg.compose_basic(x, z, y, b1, b2)),
                      alg.compose_basic(y, z, x, alg.converse_basic(z, y, b2), alg.converse_basic(x, z, b1)));
}

TEST(EndpointAlgebra, SetCompositionIsTheUnionOfBasicCompositions) {
  const auto& alg = Algebra::instance();
  EXPECT_EQ(alg.compose(I, I, I, ii({"<", "m"}), ii({"<"})), ii({"<"}));
  EXPECT_EQ(alg.compose(I, I, I, ii({"d", "o"}), ii({"d"})), ii({"d", "o", "s"}));
  EXPECT_EQ(alg.compose(I, I, I, 0, universal(I, I)), 0);
  EXPECT_EQ(alg.compose(I, I, I, universal(I, I), universal(I, I)), universal(I, I));
}

Endpoints gen_value(Sort s) {
  const auto lo = *rc::gen::inRange<std::int64_t>(-1000, 1000);
  if (s == P) return {lo, lo};
  return {lo, lo + *rc::gen::inRange<std::int64_t>(1, 50)};
}

// Small values make coincident endpoints (m, s, f, =) frequent.
Endpoints gen_small(Sort s) {
  const auto lo = *rc::gen::inRange<std::int64_t>(0, 6);
  if (s == P) return {lo, lo};
  return {lo, lo + *rc::gen::inRange<std::int64_t>(1, 4)};
}

RC_GTEST_PROP(EndpointAlgebraProperty, CompositionContainsEveryIntervalTriple, ()) {
  const auto& alg = Algebra::instance();
  const bool small = *rc::gen::arbitrary<bool>();
  const Endpoints x = small ? gen_small(I) : gen_value(I);
  const Endpoints y = small ? gen_small(I) : gen_value(I);
  const Endpoints z = small ? gen_small(I) : gen_value(I);
  const int xz = basic_of(I, x, I, z), zy = basic_of(I, z, I, y), xy = basic_of(I, x, I, y);
  RC_ASSERT(xz >= 0 && zy >= 0 && xy >= 0);
  RC_ASSERT((alg.compose_basic(I, I, I, xz, zy) >> xy) & 1u);
}

RC_GTEST_PROP(EndpointAlgebraProperty, CompositionContainsEveryMixedTriple, ()) {
  const auto& alg = Algebra::instance();
  const Sort sx = *rc::gen::element(I, P), sz = *rc::gen::element(I, P), sy = *rc::gen::element(I, P);
  const Endpoints x = gen_small(sx), y = gen_small(sy), z = gen_small(sz);
  const int xz = basic_of(sx, x, sz, z), zy = basic_of(sz, z, sy, y), xy = basic_of(sx, x, sy, y);
  RC_ASSERT((alg.compose_basic(sx, sz, sy, xz, zy) >> xy) & 1u);
  RC_ASSERT(alg.converse_basic(sx, sy, xy) == basic_of(sy, y, sx, x));
}

}  // namespace
