// The textbook definitions of the basic relations, written out independently
// of verify/ and temporal/, for exact (integer or half-integer) endpoints.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace coba::verify::testing {

/// The Allen relation of X=[a, b] to Y=[c, d] (a < b, c < d), by name; each of
/// the 13 conditions is tested and exactly one must hold.
inline std::string naive_allen(double a, double b, double c, double d) {
  std::string found;
  int count = 0;
  auto take = [&](bool holds, const char* name) {
    if (holds) {
      found = name;
      ++count;
    }
  };
  take(b < c, "<");
  take(d < a, ">");
  take(b == c, "m");
  take(d == a, "mi");
  take(a < c && c < b && b < d, "o");
  take(c < a && a < d && d < b, "oi");
  take(a == c && b < d, "s");
  take(a == c && d < b, "si");
  take(c < a && b < d, "d");
  take(a < c && d < b, "di");
  take(b == d && c < a, "f");
  take(b == d && a < c, "fi");
  take(a == c && b == d, "=");
  EXPECT_EQ(count, 1) << a << " " << b << " " << c << " " << d;
  return found;
}

/// Interval [a, b] to point p: after, started by, contains, finished by, before.
inline std::string naive_interval_point(double a, double b, double p) {
  if (p < a) return ">";
  if (p == a) return "si";
  if (p < b) return "di";
  if (p == b) return "fi";
  return "<";
}

}  // namespace coba::verify::testing
