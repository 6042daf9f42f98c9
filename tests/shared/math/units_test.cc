// The unit conversion factors against their definitions and published values.
#include "shared/math/units.h"

#include <gtest/gtest.h>

#include <numbers>

#include "tests/support/published.h"

namespace sortie::units {
namespace {

using testing::HalfUnitInLastPlace;
using testing::ParsePrinted;

// Factors that are exact by definition are compared with their defining decimal
// expressions; the only difference allowed is the rounding of that one expression
// (EXPECT_DOUBLE_EQ: within 4 ulps).
TEST(Units, ExactDefinitions) {
  EXPECT_EQ(kMetresPerFoot, 0.3048);
  EXPECT_EQ(kMetresPerSecondPerKnot, 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(kMetresPerSecondPerKnot, 0.51444444444444444);
  EXPECT_DOUBLE_EQ(kNewtonsPerPoundForce, 4.4482216152605);  // 0.45359237 kg * 9.80665 m/s^2
  EXPECT_DOUBLE_EQ(kKelvinPerRankine * 518.67, 288.15);      // 15 deg C: 518.67 R = 288.15 K
  EXPECT_DOUBLE_EQ(kRadiansPerDegree * 180.0, std::numbers::pi);
  EXPECT_DOUBLE_EQ(kDegreesPerRadian * std::numbers::pi, 180.0);
}

// Derived factors against published values, each matched to half a unit in its last
// printed digit: the slug to nine figures (the exact ratio lbf / (ft/s^2) rounded), the
// others to the seven figures of NIST SP 811 (2008), Appendix B.9.
TEST(Units, DerivedFactorsMatchPublishedValues) {
  const struct {
    const char* name;
    double factor;
    const char* published;
  } kCases[] = {
      {"kg per slug", kKilogramsPerSlug, "14.5939029"},
      {"kg per slug (NIST)", kKilogramsPerSlug, "14.59390"},
      {"kg/m^3 per slug/ft^3", kKgPerM3PerSlugPerFt3, "515.3788"},
      {"Pa per psf", kPascalsPerPsf, "47.88026"},
  };
  for (const auto& c : kCases)
    EXPECT_NEAR(c.factor, ParsePrinted(c.published), HalfUnitInLastPlace(c.published)) << c.name;
  // A slug ft^2 is a slug times the exact square foot.
  EXPECT_DOUBLE_EQ(kKgM2PerSlugFt2, kKilogramsPerSlug * 0.09290304);
}

TEST(Units, ConversionFunctionsInvertEachOther) {
  EXPECT_EQ(FeetToMetres(10000.0), 3048.0);
  EXPECT_DOUBLE_EQ(MetresToFeet(FeetToMetres(35000.0)), 35000.0);
  EXPECT_DOUBLE_EQ(DegToRad(90.0), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(RadToDeg(DegToRad(-37.5)), -37.5);
  static_assert(FeetToMetres(1.0) == 0.3048, "usable at compile time");
}

}  // namespace
}  // namespace sortie::units
