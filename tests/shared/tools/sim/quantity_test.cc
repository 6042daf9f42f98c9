// Values with unit suffixes on the command line.
#include "shared/tools/sim/quantity.h"

#include <gtest/gtest.h>

#include "shared/math/units.h"

namespace sortie::tools {
namespace {

TEST(Quantity, ConvertsEachUnitToSi) {
  EXPECT_DOUBLE_EQ(*ParseQuantity("502ft/s", Dimension::kSpeed), 502 * 0.3048);
  EXPECT_DOUBLE_EQ(*ParseQuantity("300kt", Dimension::kSpeed), 300 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(*ParseQuantity("36km/h", Dimension::kSpeed), 10.0);
  EXPECT_DOUBLE_EQ(*ParseQuantity("150m/s", Dimension::kSpeed), 150.0);
  EXPECT_DOUBLE_EQ(*ParseQuantity("1000ft", Dimension::kLength), 304.8);
  EXPECT_DOUBLE_EQ(*ParseQuantity("2nmi", Dimension::kLength), 3704.0);
  EXPECT_DOUBLE_EQ(*ParseQuantity("-1.5km", Dimension::kLength), -1500.0);
  EXPECT_DOUBLE_EQ(*ParseQuantity("20deg", Dimension::kAngle), units::DegToRad(20.0));
  EXPECT_DOUBLE_EQ(*ParseQuantity("0.5rad", Dimension::kAngle), 0.5);
  EXPECT_DOUBLE_EQ(*ParseQuantity("180deg/s", Dimension::kAngularRate), units::DegToRad(180.0));
  EXPECT_DOUBLE_EQ(*ParseQuantity("250ms", Dimension::kTime), 0.25);
  EXPECT_DOUBLE_EQ(*ParseQuantity("+0.35", Dimension::kDimensionless), 0.35);
  EXPECT_DOUBLE_EQ(*ParseQuantity("1e3m", Dimension::kLength), 1000.0);
}

TEST(Quantity, RejectsWhatItCannotReadAndSaysWhy) {
  EXPECT_EQ(ParseQuantity("502", Dimension::kSpeed).error(), "'502' needs a unit (m/s, ft/s, kt, km/h)");
  EXPECT_EQ(ParseQuantity("502kts", Dimension::kSpeed).error(),
            "'502kts': unknown unit 'kts' (use m/s, ft/s, kt, km/h)");
  EXPECT_EQ(ParseQuantity("20ft", Dimension::kAngle).error(), "'20ft': unknown unit 'ft' (use deg, rad)");
  EXPECT_EQ(ParseQuantity("fast", Dimension::kSpeed).error(), "'fast' is not a number");
  EXPECT_EQ(ParseQuantity("", Dimension::kLength).error(), "'' is not a number");
  EXPECT_EQ(ParseQuantity("nan", Dimension::kDimensionless).error(), "'nan' is not finite");
  EXPECT_EQ(ParseQuantity("inf", Dimension::kDimensionless).error(), "'inf' is not finite");
  EXPECT_EQ(ParseQuantity("0.4m", Dimension::kDimensionless).error(), "'0.4m' takes no unit");
}

}  // namespace
}  // namespace sortie::tools
