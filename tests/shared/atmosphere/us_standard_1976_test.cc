// The U.S. Standard Atmosphere, 1976 against the standard's own published values
// (NOAA-S/T 76-1562), plus the physics the tables must obey: the hydrostatic equation,
// the gas law and continuity at the layer bases.
#include "shared/atmosphere/us_standard_1976.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>

#include "tests/support/published.h"

namespace sortie::atmosphere {
namespace {

using testing::HalfUnitInLastPlace;
using testing::ParsePrinted;

constexpr double kEarthRadiusM = 6356766.0;  // r0 of the standard, for geopotential height
constexpr double kG0 = 9.80665;
constexpr std::uint64_t kSeed = 0x5eed'0003;

// The geometric altitude whose geopotential height is h (the inverse of H = r0 Z / (r0 + Z)),
// written out here so the test does not lean on the function under test.
double GeometricFromGeopotential(double h) { return kEarthRadiusM * h / (kEarthRadiusM - h); }

// A published value, as printed, and the tolerance that printing implies: half a unit in
// its last digit (the standard's tables are rounded, not truncated).
void ExpectPrinted(double computed, const char* printed, const char* what) {
  EXPECT_NEAR(computed, ParsePrinted(printed), HalfUnitInLastPlace(printed))
      << what << " printed as " << printed;
}

TEST(UsStandard1976, SeaLevel) {
  const AirData sea_level = UsStandard1976(0.0, 0.0);
  // Sea-level temperature and pressure are defining constants: exact to rounding.
  EXPECT_DOUBLE_EQ(sea_level.temperature_k, 288.15);
  EXPECT_DOUBLE_EQ(sea_level.static_pressure_pa, 101325.0);
  // Density and speed of sound are derived; Table 1 prints them to 5 and 6 figures.
  ExpectPrinted(sea_level.density_kg_m3, "1.2250", "rho0");
  ExpectPrinted(sea_level.speed_of_sound_mps, "340.294", "a0");
}

TEST(UsStandard1976, LayerBasesByGeopotentialHeight) {
  // Base temperatures follow exactly from the lapse rates; base pressures are the ones
  // the standard computes (to seven figures) from the same constants, and are reproduced
  // here by integration from sea level, so they are matched to their printed precision.
  const struct {
    double geopotential_m;
    double temperature_k;
    const char* pressure_pa;
  } kBases[] = {
      {11000, 216.65, "22632.06"}, {20000, 216.65, "5474.889"}, {32000, 228.65, "868.0187"},
      {47000, 270.65, "110.9063"}, {51000, 270.65, "66.93887"}, {71000, 214.65, "3.956420"},
  };
  for (const auto& base : kBases) {
    const AirData air = UsStandard1976(GeometricFromGeopotential(base.geopotential_m), 0.0);
    // The altitude round trip through geopotential rounds at 1e-12 m; times a lapse rate
    // of at most 2.8e-3 K/m that is far below 1e-9 K.
    EXPECT_NEAR(air.temperature_k, base.temperature_k, 1e-9) << base.geopotential_m;
    ExpectPrinted(air.static_pressure_pa, base.pressure_pa, "base pressure");
  }
}

TEST(UsStandard1976, GeometricAltitudesFromTheTables) {
  // Table I of the standard, by geometric altitude: temperature to three decimals,
  // pressure and density to five significant figures (written here as the standard
  // prints them, mantissa and exponent).
  const struct {
    double altitude_m;
    const char* temperature_k;
    const char* pressure_pa;
    const char* density_kg_m3;
  } kRows[] = {
      {5000, "255.676", "5.4048e4", "7.3643e-1"},
      {10000, "223.252", "2.6500e4", "4.1351e-1"},
  };
  for (const auto& row : kRows) {
    const AirData air = UsStandard1976(row.altitude_m, 0.0);
    ExpectPrinted(air.temperature_k, row.temperature_k, "T");
    ExpectPrinted(air.static_pressure_pa, row.pressure_pa, "p");
    ExpectPrinted(air.density_kg_m3, row.density_kg_m3, "rho");
  }
  // At the top of the model (86 km), pressure and density (Table I: 3.7338e-1 Pa,
  // 6.958e-6 kg/m^3). Temperature is not compared there: the standard's kinetic
  // temperature falls below the molecular-scale temperature above 80 km (186.87 K
  // versus 186.946 K at 86 km) and this model returns the latter.
  const AirData top = UsStandard1976(86000.0, 0.0);
  ExpectPrinted(top.static_pressure_pa, "3.7338e-1", "p at 86 km");
  ExpectPrinted(top.density_kg_m3, "6.958e-6", "rho at 86 km");
}

TEST(UsStandard1976, GeopotentialFromGeometric) {
  EXPECT_EQ(GeopotentialFromGeometric(0.0), 0.0);
  // Z = 11019.1 m is H = 11000 m' in the standard's tables (rounded to 0.1 m).
  EXPECT_NEAR(GeopotentialFromGeometric(11019.1), 11000.0, 0.05);
  for (const double h : {-4000.0, 5000.0, 47000.0, 84852.0})
    EXPECT_NEAR(GeopotentialFromGeometric(GeometricFromGeopotential(h)), h,
                1e-9);  // rounding of r0-sized sums
}

TEST(UsStandard1976, ObeysTheHydrostaticEquationAndTheGasLaw) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> altitude(-4990.0, 85990.0);
  for (int i = 0; i < 2000; ++i) {
    const double z = altitude(rng);
    const AirData air = UsStandard1976(z, 0.0);
    // dp/dz = -rho g(z), with gravity falling off as (r0 / (r0 + z))^2. A central
    // difference over 1 m errs by ~(1 m / 6 km scale height)^2 / 6 ~ 1e-8 relative,
    // and by less than that across the kinks at the layer bases.
    constexpr double kStepM = 1.0;
    const double dp_dz = (UsStandard1976(z + kStepM, 0.0).static_pressure_pa -
                          UsStandard1976(z - kStepM, 0.0).static_pressure_pa) /
                         (2 * kStepM);
    const double g = kG0 * std::pow(kEarthRadiusM / (kEarthRadiusM + z), 2);
    EXPECT_NEAR(dp_dz / (-air.density_kg_m3 * g), 1.0, 1e-6) << z;
    // p = rho R T and a = sqrt(1.4 R T) with R = R* / M0 = 8.31432 / 0.0289644, which is
    // 287.053 J/(kg K) to six figures (half a unit there is 1.7e-6 relative).
    const double gas_constant = air.static_pressure_pa / (air.density_kg_m3 * air.temperature_k);
    EXPECT_NEAR(gas_constant, 287.053, HalfUnitInLastPlace("287.053")) << z;
    EXPECT_NEAR(air.speed_of_sound_mps * air.speed_of_sound_mps / (1.4 * air.temperature_k),
                287.053, HalfUnitInLastPlace("287.053"))
        << z;
  }
}

TEST(UsStandard1976, ContinuousAcrossLayerBases) {
  for (const double base_m : {11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0}) {
    const double z = GeometricFromGeopotential(base_m);
    const AirData below = UsStandard1976(z - 1e-6, 0.0);
    const AirData above = UsStandard1976(z + 1e-6, 0.0);
    // Over 2e-6 m the true change is below 3e-10 relative; a wrong base value or lapse
    // rate would jump by far more.
    EXPECT_NEAR(above.temperature_k / below.temperature_k, 1.0, 1e-9) << base_m;
    EXPECT_NEAR(above.static_pressure_pa / below.static_pressure_pa, 1.0, 1e-9) << base_m;
    EXPECT_NEAR(above.density_kg_m3 / below.density_kg_m3, 1.0, 1e-9) << base_m;
  }
}

TEST(UsStandard1976, ClampsOutsideItsRangeToFiniteValues) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const AirData bottom = UsStandard1976(kUs1976MinAltitudeM, 100.0);
  const AirData top = UsStandard1976(kUs1976MaxAltitudeM, 100.0);
  for (const double below : {-5000.001, -20000.0, -1e300, -kInf}) {
    const AirData air = UsStandard1976(below, 100.0);
    EXPECT_EQ(air.static_pressure_pa, bottom.static_pressure_pa) << below;
    EXPECT_EQ(air.density_kg_m3, bottom.density_kg_m3) << below;
    EXPECT_EQ(air.temperature_k, bottom.temperature_k) << below;
  }
  for (const double above : {86000.001, 120000.0, 1e300, kInf}) {
    const AirData air = UsStandard1976(above, 100.0);
    EXPECT_EQ(air.static_pressure_pa, top.static_pressure_pa) << above;
    EXPECT_EQ(air.density_kg_m3, top.density_kg_m3) << above;
    EXPECT_EQ(air.mach, top.mach) << above;
  }
  for (const AirData& air : {bottom, top}) {
    EXPECT_TRUE(std::isfinite(air.static_pressure_pa) && air.static_pressure_pa > 0);
    EXPECT_TRUE(std::isfinite(air.density_kg_m3) && air.density_kg_m3 > 0);
    EXPECT_TRUE(std::isfinite(air.temperature_k) && air.temperature_k > 0);
    EXPECT_TRUE(std::isfinite(air.speed_of_sound_mps) && air.speed_of_sound_mps > 0);
    EXPECT_TRUE(std::isfinite(air.dynamic_pressure_pa) && air.dynamic_pressure_pa > 0);
  }
  // -5 km extends the first layer's lapse rate: T = 288.15 - 6.5e-3 K/m' * H with
  // H = r0 Z / (r0 + Z) = -5003.9 m', about 320.676 K (rounding only: 1e-9 K).
  EXPECT_NEAR(bottom.temperature_k,
              288.15 - 6.5e-3 * (kEarthRadiusM * -5000.0 / (kEarthRadiusM - 5000.0)), 1e-9);
  EXPECT_GT(bottom.temperature_k, 320.0);
}

TEST(UsStandard1976, MachAndDynamicPressureAreConsistent) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> altitude(-5000.0, 86000.0), speed(0.0, 900.0);
  for (int i = 0; i < 1000; ++i) {
    const double z = altitude(rng), v = speed(rng);
    const AirData air = UsStandard1976(z, v);
    const AirData still = UsStandard1976(z, 0.0);
    // The state of the air does not depend on the airspeed.
    EXPECT_EQ(air.density_kg_m3, still.density_kg_m3);
    EXPECT_EQ(air.speed_of_sound_mps, still.speed_of_sound_mps);
    EXPECT_EQ(still.mach, 0.0);
    EXPECT_EQ(still.dynamic_pressure_pa, 0.0);
    // One rounding per operation: 1e-14 relative is dozens of ulps.
    EXPECT_NEAR(air.mach * air.speed_of_sound_mps, v, 1e-14 * (1 + v));
    EXPECT_NEAR(air.dynamic_pressure_pa, 0.5 * air.density_kg_m3 * v * v,
                1e-14 * (1 + air.dynamic_pressure_pa));
    // qbar = gamma / 2 p M^2: ties Mach to pressure through the gas law.
    EXPECT_NEAR(air.dynamic_pressure_pa, 0.7 * air.static_pressure_pa * air.mach * air.mach,
                1e-13 * (1 + air.dynamic_pressure_pa));
  }
}

}  // namespace
}  // namespace sortie::atmosphere
