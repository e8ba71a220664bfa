// verify's own "which basic relation holds", against the textbook definitions
// written out independently here, on every arrangement of small integer
// endpoints (which realises every order of four endpoints).
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "coba/temporal/relation.hpp"
#include "coba/verify/relations.hpp"
#include "naive.hpp"

namespace coba::verify {
namespace {

using temporal::basic_name;
using temporal::kIntervalInterval;
using temporal::kIntervalPoint;
using testing::naive_allen;
using testing::naive_interval_point;

TEST(Relations, CompareWithTolerance) {
  EXPECT_EQ(compare(1.0, 2.0, 0.0), -1);
  EXPECT_EQ(compare(2.0, 1.0, 0.0), 1);
  EXPECT_EQ(compare(1.0, 1.0, 0.0), 0);
  // Binary fractions, so that the boundary cases are exact.
  EXPECT_EQ(compare(1.0, 1.25, 0.25), 0);  // |a - b| <= eps, at the boundary
  EXPECT_EQ(compare(1.25, 1.0, 0.25), 0);
  EXPECT_EQ(compare(1.0, 1.5, 0.25), -1);  // a < b - eps
  EXPECT_EQ(compare(1.5, 1.0, 0.25), 1);   // a > b + eps
}

TEST(Relations, AllenAgreesWithTheDefinitionsOnEveryArrangement) {
  std::array<int, 13> seen{};
  for (int a = 0; a <= 5; ++a) {
    for (int b = a + 1; b <= 6; ++b) {
      for (int c = 0; c <= 5; ++c) {
        for (int d = c + 1; d <= 6; ++d) {
          const std::string expected = naive_allen(a, b, c, d);
          // Exact, with a tolerance below the unit spacing, and scaled with jitter inside the tolerance.
          for (const double eps : {0.0, 0.4}) {
            const int got = allen_relation(a, b, c, d, eps);
            EXPECT_EQ(basic_name(kIntervalInterval, got), expected)
                << a << " " << b << " " << c << " " << d << " eps " << eps;
          }
          const double s = 1000.0, jitter = 0.4e-6;
          const int jittered = allen_relation(a * s + jitter, b * s - jitter, c * s - jitter, d * s + jitter, 1e-6);
          EXPECT_EQ(basic_name(kIntervalInterval, jittered), expected);
          ++seen[static_cast<std::size_t>(allen_relation(a, b, c, d, 0.0))];
        }
      }
    }
  }
  for (int k = 0; k < 13; ++k) EXPECT_GT(seen[static_cast<std::size_t>(k)], 0) << basic_name(kIntervalInterval, k);
}

TEST(Relations, JitterBeyondTheToleranceSeparatesEndpoints) {
  // X ends 2e-6 after Y starts: with eps 1e-6 they overlap, not meet.
  EXPECT_EQ(basic_name(kIntervalInterval, allen_relation(0, 10 + 2e-6, 10, 20, 1e-6)), "o");
  EXPECT_EQ(basic_name(kIntervalInterval, allen_relation(0, 10 + 0.5e-6, 10, 20, 1e-6)), "m");
}

TEST(Relations, IntervalPointAgreesWithTheDefinitions) {
  std::array<int, 5> seen{};
  for (int a = 0; a <= 4; ++a) {
    for (int b = a + 1; b <= 5; ++b) {
      for (int twice_p = -1; twice_p <= 12; ++twice_p) {
        const double p = twice_p / 2.0;
        const std::string expected = naive_interval_point(a, b, p);
        for (const double eps : {0.0, 0.2}) {
          const int got = interval_point_relation(a, b, p, eps);
          EXPECT_EQ(basic_name(kIntervalPoint, got), expected) << a << " " << b << " " << p << " eps " << eps;
        }
        ++seen[static_cast<std::size_t>(interval_point_relation(a, b, p, 0.0))];
      }
    }
  }
  for (int k = 0; k < 5; ++k) EXPECT_GT(seen[static_cast<std::size_t>(k)], 0) << basic_name(kIntervalPoint, k);
}

}  // namespace
}  // namespace coba::verify
