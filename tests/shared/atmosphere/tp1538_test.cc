// The F-16's air-data model (NASA TP-1538 / Stevens & Lewis subroutine ADC) with the
// constants from the F-16 data files, against values worked by hand from the formulas
// in the data README ("Atmosphere (adc)").
#include "shared/atmosphere/tp1538.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "shared/aircraft/f16/f16_data.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/math/units.h"

namespace sortie::atmosphere {
namespace {

using units::FeetToMetres;
using units::kKelvinPerRankine;
using units::kKgPerM3PerSlugPerFt3;
using units::kPascalsPerPsf;

// The hand computations use the same formula in double precision as the model, so the
// only difference is the order of roundings (and the ft <-> m round trip of the
// altitude): 1e-13 relative is hundreds of ulps.
constexpr double kSameFormula = 1e-13;

Tp1538Constants F16Atmosphere() {
  const auto data = aircraft::LoadEmbeddedF16Data();
  EXPECT_TRUE(data.has_value()) << data.error().message;
  return data->atmosphere;
}

// The README's formulas, written out with its literal constants, in the reference's
// units (ft, ft/s, slug/ft^3, deg R, lbf/ft^2).
struct HandWorked {
  double rho_slug_ft3, temperature_r, mach, qbar_psf, ps_psf;
};
HandWorked ByHand(double v_fps, double h_ft) {
  const double tfac = 1 - 0.703e-5 * h_ft;
  const double t = h_ft >= 35000 ? 390.0 : 519.0 * tfac;
  const double rho = 2.377e-3 * std::pow(tfac, 4.14);
  return {rho, t, v_fps / std::sqrt(1.4 * 1716.3 * t), 0.5 * rho * v_fps * v_fps, 1715.0 * rho * t};
}

void ExpectRelativelyNear(double actual, double expected, double relative, const char* what,
                          double h_ft) {
  EXPECT_NEAR(actual, expected, relative * std::fabs(expected)) << what << " at " << h_ft << " ft";
}

TEST(Tp1538, ConstantsAreThoseOfTheReference) {
  const Tp1538Constants c = F16Atmosphere();
  EXPECT_EQ(c.sea_level_density_slug_ft3, 2.377e-3);
  EXPECT_EQ(c.temperature_slope_per_ft, 0.703e-5);
  EXPECT_EQ(c.sea_level_temperature_r, 519.0);
  EXPECT_EQ(c.stratosphere_temperature_r, 390.0);
  EXPECT_EQ(c.stratosphere_altitude_ft, 35000.0);
  EXPECT_EQ(c.density_exponent, 4.14);
  EXPECT_EQ(c.gamma, 1.4);
  EXPECT_EQ(c.gas_constant_ft_lbf_slug_r, 1716.3);
  EXPECT_EQ(c.static_pressure_constant, 1715.0);
}

TEST(Tp1538, SeaLevel) {
  const AirData air = Tp1538AirData(F16Atmosphere(), 0.0, 0.0);
  // 2.377e-3 slug/ft^3 = 1.22506 kg/m^3 and 519 R = 288.333 K, up to rounding.
  EXPECT_NEAR(air.density_kg_m3, 2.377e-3 * kKgPerM3PerSlugPerFt3, 1e-15);
  EXPECT_NEAR(air.density_kg_m3, 1.22505545, 5e-9);  // worked to 9 figures
  EXPECT_NEAR(air.temperature_k, 519.0 * 5.0 / 9.0, 1e-12);
  EXPECT_NEAR(air.speed_of_sound_mps, FeetToMetres(std::sqrt(1.4 * 1716.3 * 519.0)), 1e-12);
  EXPECT_NEAR(air.static_pressure_pa, 1715.0 * 2.377e-3 * 519.0 * kPascalsPerPsf, 1e-9);
  EXPECT_EQ(air.mach, 0.0);
  EXPECT_EQ(air.dynamic_pressure_pa, 0.0);
}

TEST(Tp1538, MatchesTheReferenceFormulasAtEveryAltitude) {
  const Tp1538Constants c = F16Atmosphere();
  for (const double h_ft :
       {0.0, 5000.0, 10000.0, 20000.0, 30000.0, 34990.0, 35010.0, 40000.0, 50000.0, 60000.0}) {
    for (const double v_fps : {0.0, 153.0, 500.0, 1300.0}) {
      const AirData air = Tp1538AirData(c, FeetToMetres(v_fps), FeetToMetres(h_ft));
      const HandWorked hand = ByHand(v_fps, h_ft);
      ExpectRelativelyNear(air.density_kg_m3, hand.rho_slug_ft3 * kKgPerM3PerSlugPerFt3,
                           kSameFormula, "rho", h_ft);
      ExpectRelativelyNear(air.temperature_k, hand.temperature_r * kKelvinPerRankine, kSameFormula,
                           "T", h_ft);
      ExpectRelativelyNear(air.static_pressure_pa, hand.ps_psf * kPascalsPerPsf, kSameFormula, "ps",
                           h_ft);
      ExpectRelativelyNear(air.mach, hand.mach, kSameFormula, "Mach", h_ft);
      ExpectRelativelyNear(air.dynamic_pressure_pa, hand.qbar_psf * kPascalsPerPsf, kSameFormula,
                           "qbar", h_ft);
      ExpectRelativelyNear(air.mach * air.speed_of_sound_mps, FeetToMetres(v_fps), kSameFormula,
                           "V", h_ft);
    }
  }
}

TEST(Tp1538, HandWorkedCheckValues) {
  // Worked independently on paper from the README: at 20000 ft tfac = 0.8594,
  // T = 446.0286 R, rho = 2.377e-3 * 0.8594^4.14 = 1.2694e-3 slug/ft^3; at 500 ft/s
  // Mach = 500 / sqrt(1.4 * 1716.3 * 446.0286) = 0.48298 and qbar = 158.675 psf. Each is
  // matched to half a unit in the last figure written.
  const AirData air = Tp1538AirData(F16Atmosphere(), FeetToMetres(500.0), FeetToMetres(20000.0));
  EXPECT_NEAR(air.temperature_k / kKelvinPerRankine, 446.0286, 5e-5);
  EXPECT_NEAR(air.density_kg_m3 / kKgPerM3PerSlugPerFt3, 1.2694e-3, 5e-8);
  EXPECT_NEAR(air.mach, 0.48298, 5e-6);
  EXPECT_NEAR(air.dynamic_pressure_pa / kPascalsPerPsf, 158.675, 5e-4);
}

TEST(Tp1538, TemperatureIsFrozenAt390RankineAbove35000Feet) {
  const Tp1538Constants c = F16Atmosphere();
  for (const double h_ft : {35000.5, 36089.0, 40000.0, 50000.0, 65000.0}) {
    EXPECT_DOUBLE_EQ(Tp1538AirData(c, 0.0, FeetToMetres(h_ft)).temperature_k,
                     390.0 * kKelvinPerRankine)
        << h_ft;
    EXPECT_DOUBLE_EQ(Tp1538AirData(c, 250.0, FeetToMetres(h_ft)).speed_of_sound_mps,
                     FeetToMetres(std::sqrt(1.4 * 1716.3 * 390.0)))
        << h_ft;
  }
  // Just below, T = 519 tfac = 391.30 R: the reference switches with a 1.3 R step.
  const double below =
      Tp1538AirData(c, 0.0, FeetToMetres(34999.5)).temperature_k / kKelvinPerRankine;
  EXPECT_NEAR(below, 519.0 * (1 - 0.703e-5 * 34999.5), 1e-9);
  EXPECT_GT(below - 390.0, 1.2);
}

TEST(Tp1538, DensityIsContinuousAcross35000Feet) {
  const Tp1538Constants c = F16Atmosphere();
  // One power law at every altitude: over 2e-3 ft the density changes by
  // 4.14 * 0.703e-5 / tfac * 2e-3 = 8e-8 relative; a separate stratosphere law that did
  // not join up would jump by much more.
  const double below = Tp1538AirData(c, 0.0, FeetToMetres(35000.0 - 1e-3)).density_kg_m3;
  const double above = Tp1538AirData(c, 0.0, FeetToMetres(35000.0 + 1e-3)).density_kg_m3;
  EXPECT_NEAR(above / below, 1.0, 1e-7);
  EXPECT_LT(above, below);
}

TEST(Tp1538, CloseToTheStandardAtmosphereInTheTroposphere) {
  // A sanity check of the units: the power law was fitted to the standard troposphere
  // and stays within 0.17 % of its density up to 35000 ft (largest near 20000 ft); 0.25 %
  // holds that, while any unit slip (slug, ft, R) would be off by tens of percent.
  const Tp1538Constants c = F16Atmosphere();
  for (double h_ft = 0; h_ft <= 35000; h_ft += 2500) {
    const double h = FeetToMetres(h_ft);
    EXPECT_NEAR(Tp1538AirData(c, 0.0, h).density_kg_m3 / UsStandard1976(h, 0.0).density_kg_m3, 1.0,
                2.5e-3)
        << h_ft;
    // Temperature follows a slightly different lapse (0.703e-5 * 519 = 3.65 R per
    // 1000 ft vs 3.566): within 1.1 % to 35000 ft.
    EXPECT_NEAR(Tp1538AirData(c, 0.0, h).temperature_k / UsStandard1976(h, 0.0).temperature_k, 1.0,
                1.1e-2)
        << h_ft;
  }
}

TEST(Tp1538, StaysFiniteAboveTheFormulasRange) {
  // Above 1 / 0.703e-5 = 142248 ft tfac would go negative; it is held at a floor.
  const AirData air = Tp1538AirData(F16Atmosphere(), 300.0, FeetToMetres(200000.0));
  EXPECT_TRUE(std::isfinite(air.density_kg_m3));
  EXPECT_GT(air.density_kg_m3, 0.0);
  EXPECT_TRUE(std::isfinite(air.mach));
  EXPECT_TRUE(std::isfinite(air.dynamic_pressure_pa));
}

}  // namespace
}  // namespace sortie::atmosphere
