// io::human_number: the shortest decimal within half the resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coba/io/number.hpp"

namespace {

using coba::io::human_number;

TEST(HumanNumber, DropsDigitsBelowTheResolution) {
  EXPECT_EQ(human_number(14.577379737113251), "14.57738");
  EXPECT_EQ(human_number(-15.000499999999999), "-15.0005");
  EXPECT_EQ(human_number(0.27499999999999997), "0.275");
  EXPECT_EQ(human_number(31.90593516490639, 0.01), "31.91");
  EXPECT_EQ(human_number(240.0), "240");
  EXPECT_EQ(human_number(1e-9), "0");
  EXPECT_EQ(human_number(-1e-9), "0");
}

TEST(HumanNumber, ValuesFartherApartThanTheResolutionPrintDifferently) {
  for (double x = -3.0; x < 3.0; x += 0.0137) {
    for (const double res : {1e-6, 1e-3, 0.05}) {
      EXPECT_NE(human_number(x, res), human_number(x + 1.01 * res, res)) << x << " " << res;
      EXPECT_LE(std::fabs(std::stod(human_number(x, res)) - x), res / 2 + 1e-12);
    }
  }
}

TEST(HumanNumber, LargeAndSpecialValues) {
  EXPECT_EQ(human_number(1e300), "1e+300");
  EXPECT_EQ(human_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(human_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(human_number(std::nan("")), "nan");
  EXPECT_EQ(human_number(12345678901234.0), "12345678901234");
}

TEST(CountOf, PluralUnlessOne) {
  EXPECT_EQ(coba::io::count_of(1, "type", "types"), "1 type");
  EXPECT_EQ(coba::io::count_of(0, "type", "types"), "0 types");
  EXPECT_EQ(coba::io::count_of(2, "sub-network", "sub-networks"), "2 sub-networks");
}

}  // namespace
