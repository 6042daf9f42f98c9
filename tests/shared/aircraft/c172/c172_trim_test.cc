// Trims of the C172: straight flight at rounding-level residuals with the engine and
// propeller in torque balance, the climb and power trims, the ground start, and each
// failure named for its cause.
#include "shared/aircraft/c172/c172_trim.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "shared/aircraft/c172/c172_engine.h"
#include "shared/math/rotation.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

using testing::Airfield;
using ::testing::HasSubstr;
using testing::Model;
using units::kMetresPerSecondPerKnot;

double MaxResidual(const C172Trim& t) {
  double m = 0.0;
  for (double r : t.residuals) m = std::max(m, std::fabs(r));
  return m;
}

TEST(C172Trim, StraightAndLevelBalancesEveryAxisAndThePropeller) {
  for (double kt : {65.0, 90.0, 120.0}) {
    const C172Trim t = testing::StraightTrim(kt, 1500.0);
    EXPECT_LT(MaxResidual(t), 1e-9) << kt;
    EXPECT_NEAR(t.airspeed_mps, kt * kMetresPerSecondPerKnot, 1e-9);
    // The engine's torque reaction is trimmed with aileron (a fraction of a degree) and
    // the rudder's side force with a hair of bank.
    EXPECT_GT(t.controls.aileron_rad, 0.0);
    EXPECT_LT(std::fabs(t.roll_rad), units::DegToRad(0.1));
    EXPECT_GE(t.controls.throttle, 0.0);
    EXPECT_LE(t.controls.throttle, 1.0);
  }
  // Slower needs more nose-up elevator and more alpha.
  EXPECT_LT(testing::StraightTrim(65.0, 1500.0).controls.elevator_rad,
            testing::StraightTrim(90.0, 1500.0).controls.elevator_rad);
}

TEST(C172Trim, ClimbsAndDescentsAndFlaps) {
  const C172Trim climb = testing::StraightTrim(75.0, 500.0, 0, units::DegToRad(3.0));
  const C172Trim level = testing::StraightTrim(75.0, 500.0);
  EXPECT_LT(MaxResidual(climb), 1e-9);
  EXPECT_GT(climb.controls.throttle, level.controls.throttle);
  const C172Trim approach = testing::StraightTrim(65.0, 300.0, 3, units::DegToRad(-3.0));
  EXPECT_LT(MaxResidual(approach), 1e-9);
  EXPECT_EQ(approach.state.flap_detent, 3u);
  EXPECT_NEAR(units::RadToDeg(approach.state.flap_rad), 30.0, 1e-12);
  EXPECT_LT(approach.alpha_rad, testing::StraightTrim(65.0, 300.0).alpha_rad);  // the flaps lift
}

TEST(C172Trim, SteadyClimbAtFullThrottleSolvesTheFlightPathAngle) {
  C172TrimRequest r;
  r.kind = C172TrimKind::kSteadyClimb;
  r.airspeed_mps = 80.0 * kMetresPerSecondPerKnot;
  r.altitude_m = 500.0;
  r.throttle = 1.0;
  const auto t = TrimC172(Model(), r, Airfield());
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_LT(MaxResidual(*t), 1e-9);
  EXPECT_EQ(t->controls.throttle, 1.0);
  EXPECT_GT(t->flight_path_angle_rad, units::DegToRad(2.0));
  // Straight trims either side of that climb angle: a tenth of a degree shallower needs
  // a little less than full throttle, a tenth steeper is beyond the available power.
  const C172Trim shallower =
      testing::StraightTrim(80.0, 500.0, 0, t->flight_path_angle_rad - units::DegToRad(0.1));
  EXPECT_LT(shallower.controls.throttle, 1.0);
  EXPECT_GT(shallower.controls.throttle, 0.97);
  C172TrimRequest steeper;
  steeper.airspeed_mps = r.airspeed_mps;
  steeper.altitude_m = r.altitude_m;
  steeper.flight_path_angle_rad = t->flight_path_angle_rad + units::DegToRad(0.1);
  const auto beyond = TrimC172(Model(), steeper, Airfield());
  ASSERT_FALSE(beyond.has_value());
  EXPECT_THAT(beyond.error().message, HasSubstr("beyond the available power"));
}

TEST(C172Trim, LevelPowerTrimFindsTheFrontSideAirspeed) {
  C172TrimRequest r;
  r.kind = C172TrimKind::kLevelPower;
  r.altitude_m = 1000.0;
  r.power_fraction = 0.65;
  const auto t = TrimC172(Model(), r, Airfield());
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_LT(MaxResidual(*t), 1e-9);
  EXPECT_NEAR(t->engine_power_w / Model().engine.rated_power_w, 0.65, 1e-9);
  EXPECT_GT(t->airspeed_mps,
            100.0 * kMetresPerSecondPerKnot);  // the fast solution, not the one near the stall
  C172TrimRequest by_throttle = r;
  by_throttle.power_fraction = -1.0;
  by_throttle.throttle = t->controls.throttle;
  const auto same = TrimC172(Model(), by_throttle, Airfield());
  ASSERT_TRUE(same.has_value()) << same.error().message;
  EXPECT_NEAR(same->airspeed_mps, t->airspeed_mps, 1e-6);
}

TEST(C172Trim, FailuresSayWhy) {
  C172TrimRequest r;
  r.altitude_m = 1000.0;
  r.airspeed_mps = 40.0 * kMetresPerSecondPerKnot;
  auto t = TrimC172(Model(), r, Airfield());
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message, HasSubstr("below the stall speed"));
  r.airspeed_mps = 140.0 * kMetresPerSecondPerKnot;
  t = TrimC172(Model(), r, Airfield());
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message, HasSubstr("beyond the available power"));
  r.airspeed_mps = 100.0 * kMetresPerSecondPerKnot;
  r.flight_path_angle_rad = units::DegToRad(-15.0);
  t = TrimC172(Model(), r, Airfield());
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message, HasSubstr("too steep for idle power"));
  C172TrimRequest power;
  power.kind = C172TrimKind::kLevelPower;
  power.altitude_m = 1000.0;
  power.power_fraction = 0.1;  // 16 hp holds no level flight
  t = TrimC172(Model(), power, Airfield());
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message, HasSubstr("no level flight"));
  C172TrimRequest low;
  low.altitude_m = 2.0;
  low.airspeed_mps = 40.0;
  t = TrimC172(Model(), low, Airfield());
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message, HasSubstr("would touch it"));
}

TEST(C172Trim, GroundStartStandsOnTheTerrainAtRestWithTheEngineIdling) {
  C172TrimRequest r;
  r.kind = C172TrimKind::kGroundStart;
  r.north_m = 100.0;
  r.east_m = 3.0;
  r.heading_rad = units::DegToRad(30.0);
  const auto t = TrimC172(Model(), r, Airfield());
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_LT(std::fabs(t->residuals[0]), 1e-9);
  EXPECT_LT(std::fabs(t->residuals[1]), 1e-9);
  EXPECT_LT(std::fabs(t->residuals[2]), 1e-9);
  EXPECT_EQ(t->state.body.velocity_body_mps, math::Vec3::Zero());
  EXPECT_NEAR(math::EulerFromQuat(t->state.body.q_ned_from_body).yaw_rad, units::DegToRad(30.0),
              1e-12);
  EXPECT_EQ(t->demand.brake_left, 1.0);
  EXPECT_EQ(t->demand.stick.throttle, 0.0);
  EXPECT_GT(t->state.gear_compression_m.minCoeff(), 0.03);
  // Over a 500 m high plateau the engine idles a little slower in the thinner air.
  const auto plateau = environment::Terrain::Flat(500.0);
  const auto high = TrimC172(Model(), r, *plateau);
  ASSERT_TRUE(high.has_value()) << high.error().message;
  // The same stance: only the idle thrust's small nose-up moment differs (a few um).
  EXPECT_NEAR(-high->state.body.position_ned_m.z() - 500.0, -t->state.body.position_ned_m.z(),
              1e-4);
  EXPECT_LT(high->propeller_speed_radps, t->propeller_speed_radps);
}

}  // namespace
}  // namespace sortie::aircraft
