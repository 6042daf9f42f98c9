// The Cessna 172's handbook table, computed from the model itself (c172_performance.h)
// and held to the published figures with the tolerances and stated misses of
// c172_published.h. docs/VALIDATION.md, "Cessna 172", is the same table.
#include "shared/aircraft/c172/c172_performance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/aircraft/c172/c172_trim.h"
#include "shared/math/units.h"
#include "tests/shared/aircraft/c172/c172_published.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

namespace published = sortie::testing::c172;
using testing::Model;

constexpr double kKnot = units::kMetresPerSecondPerKnot;
constexpr double kFpm = units::kMetresPerFoot / 60.0;

TEST(C172Handbook, StallSpeedFlapsUp) {
  const auto stall = C172StallSpeed(Model(), 0, 1000.0);
  ASSERT_TRUE(stall.has_value()) << stall.error().message;
  EXPECT_NEAR(stall->calibrated_airspeed_mps / kKnot, published::kStallCleanKcas,
              published::kStallToleranceKt);
  // Power off in effect: the pilot's throttle holding 1 kt/s is at idle near the stall.
  EXPECT_LT(stall->thrust_n, 200.0);
  // Elevator-limited: at its stop, just past the lift peak (alpha 16 deg).
  EXPECT_NEAR(stall->elevator_rad, Model().elevator_min_rad, 1e-12);
  EXPECT_GT(stall->alpha_rad, units::DegToRad(15.0));
}

TEST(C172Handbook, StallSpeedFullFlaps) {
  const auto stall = C172StallSpeed(Model(), 3, 1000.0);
  ASSERT_TRUE(stall.has_value()) << stall.error().message;
  EXPECT_NEAR(stall->calibrated_airspeed_mps / kKnot, published::kStallFullFlapKcas,
              published::kStallToleranceKt);
  // The flaps' 0.35 of lift buys about 6 kt (the clean figure is 53.3 KCAS).
  EXPECT_LT(stall->calibrated_airspeed_mps / kKnot, published::kStallCleanKcas - 3.0);
}

TEST(C172Handbook, BestRateOfClimbAtSeaLevel) {
  const auto climb = C172BestRateOfClimb(Model(), 0.0, 0);
  ASSERT_TRUE(climb.has_value()) << climb.error().message;
  const double rate_fpm = climb->rate_of_climb_mps / kFpm;
  const double vy_kcas = climb->best_rate_calibrated_airspeed_mps / kKnot;
  EXPECT_NEAR(rate_fpm, published::kBestRateOfClimbFpm,
              published::kClimbRateTolerance * published::kBestRateOfClimbFpm);
  // The stated miss (c172_published.h): V_Y 12 kt above 73 KIAS.
  EXPECT_NEAR(vy_kcas, published::kClimbSpeedModelKcas, published::kClimbSpeedModelToleranceKt);
  EXPECT_GT(vy_kcas, published::kBestRateOfClimbSpeedKcas + 5.0);
  // Full throttle below the red line: the fixed-pitch propeller holds the rpm down.
  EXPECT_LT(climb->propeller_speed_radps, Model().engine.rated_speed_radps);
}

TEST(C172Handbook, RateOfClimbAtHandbookVy) {
  // At sea level the calibrated airspeed is the true one (no compressibility to speak of).
  const auto terrain = environment::Terrain::Flat(-400.0);
  ASSERT_TRUE(terrain.has_value());
  C172TrimRequest request;
  request.kind = C172TrimKind::kSteadyClimb;
  request.throttle = 1.0;
  request.airspeed_mps = published::kBestRateOfClimbSpeedKcas * kKnot;
  const auto trim = TrimC172(Model(), request, *terrain);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  const double rate_fpm = trim->airspeed_mps * std::sin(trim->flight_path_angle_rad) / kFpm;
  EXPECT_NEAR(rate_fpm, published::kBestRateOfClimbFpm,
              published::kClimbRateTolerance * published::kBestRateOfClimbFpm);
  // Below the best rate: the model's curve keeps rising past 73 kt.
  const auto best = C172BestRateOfClimb(Model(), 0.0, 0);
  ASSERT_TRUE(best.has_value());
  EXPECT_LT(rate_fpm, best->rate_of_climb_mps / kFpm);
}

TEST(C172Handbook, CruiseAt75PercentPowerAt8000Ft) {
  const auto cruise = C172CruiseSpeed(Model(), 0.75, units::FeetToMetres(8000.0));
  ASSERT_TRUE(cruise.has_value()) << cruise.error().message;
  EXPECT_NEAR(cruise->true_airspeed_mps / kKnot, published::kCruiseKtas,
              published::kCruiseToleranceKt);
  // The blade angle's calibration (c172_model.h): 75 % within the throttle's travel, at
  // no more than 1.5 % over the 2,700 rpm red line.
  EXPECT_FALSE(cruise->beyond_full_throttle);
  EXPECT_LT(cruise->propeller_speed_radps, 1.015 * Model().engine.rated_speed_radps);
  EXPECT_NEAR(cruise->full_throttle_power_fraction, published::kCruiseFullThrottlePowerFraction,
              0.01);
  EXPECT_GT(cruise->full_throttle_true_airspeed_mps, cruise->true_airspeed_mps);
}

TEST(C172Handbook, TakeoffGroundRollAtSeaLevel) {
  const auto run = C172TakeoffRoll(Model(), 0, 0.0, published::kRotationKcas * kKnot);
  ASSERT_TRUE(run.has_value()) << run.error().message;
  const double roll_ft = units::MetresToFeet(run->ground_roll_m);
  EXPECT_NEAR(roll_ft, published::kTakeoffGroundRollFt,
              published::kTakeoffTolerance * published::kTakeoffGroundRollFt);
  // Lift-off a few knots above the rotation speed, on the centreline.
  EXPECT_GT(run->lift_off_calibrated_airspeed_mps, published::kRotationKcas * kKnot);
  EXPECT_LT(run->lift_off_calibrated_airspeed_mps, (published::kRotationKcas + 6.0) * kKnot);
  EXPECT_LT(std::fabs(run->lateral_deviation_m), 2.0);
}

}  // namespace
}  // namespace sortie::aircraft
