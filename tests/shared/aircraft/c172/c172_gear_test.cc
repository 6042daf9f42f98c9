// The C172 on its wheels: it settles at the static deflection its springs give, rolls
// straight in still air, weathervanes into a crosswind, steers and brakes, and the
// crash rules name a hard landing, a wing-tip strike and wheels in water.
#include "shared/aircraft/c172/c172_gear.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "shared/math/rotation.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

using testing::GroundStart;
using testing::Model;
using testing::StillAir;

double Heading(const C172State& s) { return math::EulerFromQuat(s.body.q_ned_from_body).yaw_rad; }

C172Demand Released(const C172Trim& start, double throttle) {
  C172Demand d = start.demand;
  d.brake_left = d.brake_right = 0.0;
  d.stick.throttle = throttle;
  return d;
}

TEST(C172Gear, SettlesAtTheStaticDeflectionOfItsSprings) {
  // Dropped 5 cm above the ground-start height, brakes on, idling: after 3 s the
  // damped springs have settled.
  C172Trim start = GroundStart();
  C172State state = start.state;
  state.body.position_ned_m.z() -= 0.05;
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(TickC172(Model(), start.demand, StillAir(), state));

  // The expected deflections, from the spring constants and the geometry alone: the
  // vertical force and the pitching moment balance with the weight and the idle thrust
  // (99 N, 0.25 m below the c.g.), at a pitch the deflections themselves set.
  const C172Model& m = Model();
  const C172Evaluation e = EvaluateC172(m, state, StillAir());
  const double thrust = e.propeller.thrust_n;
  bool with_brakes_holding = true;
  const auto residual = [&](const Eigen::Vector2d& x) {  // x = (c.g. height above ground, pitch)
    const double h = x[0], theta = x[1];
    double vertical = 0.0, moment = 0.0;
    for (int i = 0; i < kWheelCount; ++i) {
      const math::Vec3& r = m.wheel_body_m[i];
      const double depth =
          -r.x() * std::sin(theta) + r.z() * std::cos(theta);                // below the c.g., NED
      const double arm = r.x() * std::cos(theta) + r.z() * std::sin(theta);  // ahead of it
      const double force = m.gear.spring_n_per_m[i] * std::max(depth - h, 0.0);
      vertical += force;
      moment += arm * force;  // nose-up for a wheel ahead of the c.g.
    }
    vertical += thrust * std::sin(theta);
    moment += m.thrust_body_m.z() * thrust;  // thrust below the c.g.: nose-up
    // The braked mains hold the thrust back at the ground, below the c.g.: nose-down.
    if (with_brakes_holding) {
      const math::Vec3& r = m.wheel_body_m[kLeftMainWheel];
      moment -= (-r.x() * std::sin(theta) + r.z() * std::cos(theta)) * thrust * std::cos(theta);
    }
    return Eigen::Vector2d(vertical - m.weight_n, moment);
  };
  const auto solve = [&] {
    Eigen::Vector2d x(1.28, 0.0);
    for (int it = 0; it < 20; ++it) {
      Eigen::Matrix2d j;
      for (int c = 0; c < 2; ++c) {
        Eigen::Vector2d dx = Eigen::Vector2d::Zero();
        dx[c] = 1e-7;
        j.col(c) = (residual(x + dx) - residual(x - dx)) / 2e-7;
      }
      x -= j.fullPivLu().solve(residual(x));
    }
    std::array<double, kWheelCount> deflection{};
    for (int i = 0; i < kWheelCount; ++i) {
      const math::Vec3& r = m.wheel_body_m[i];
      deflection[i] = -r.x() * std::sin(x[1]) + r.z() * std::cos(x[1]) - x[0];
    }
    return deflection;
  };
  const std::array<double, kWheelCount> expected = solve();
  // About 9.5 cm on the nose and 5 cm on each main (1,800 and 5,400 lbf/ft). The mains
  // differ by the engine torque's roll (27 N m at idle: 0.2 mm). So 0.5 mm.
  for (int i = 0; i < kWheelCount; ++i)
    EXPECT_NEAR(state.gear_compression_m[i], expected[i], 5e-4) << i;
  EXPECT_NEAR(state.gear_compression_m[kNoseWheel], 0.095, 0.005);
  EXPECT_NEAR(state.gear_compression_m[kLeftMainWheel], 0.049, 0.005);
  // The ground start solves the equilibrium at rest, where the regularised friction is
  // zero (the brakes take the idle thrust only once it creeps): the same statics
  // without the brakes' moment.
  with_brakes_holding = false;
  const std::array<double, kWheelCount> at_rest = solve();
  for (int i = 0; i < kWheelCount; ++i)
    EXPECT_NEAR(start.state.gear_compression_m[i], at_rest[i], 5e-4) << i;
  // And it is at rest: creep against the brakes at idle is a fraction of a mm/s.
  EXPECT_LT(state.body.velocity_body_mps.norm(), 1e-3);
}

TEST(C172Gear, RollsStraightInStillAir) {
  const C172Trim start = GroundStart();
  C172State state = start.state;
  const C172Demand demand = Released(start, 0.5);
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(TickC172(Model(), demand, StillAir(), state));
  // 10 s at half throttle: 4.8 m/s and 22 m down the runway. Nothing but the engine
  // acts asymmetrically (its torque reaction loads the left main a little more; the
  // propeller's gyroscopic moment yaws the nose as the attitude settles); measured
  // 0.13 deg of heading to the right and 2 cm of drift.
  EXPECT_GT(state.body.position_ned_m.x() - start.state.body.position_ned_m.x(), 15.0);
  EXPECT_NEAR(Heading(state), 0.0, units::DegToRad(0.5));
  EXPECT_NEAR(state.body.position_ned_m.y(), 0.0, 0.3);
}

TEST(C172Gear, WeathervanesIntoACrosswind) {
  // 15 kt from the right (from the east): the fin turns the nose into it.
  const C172Trim start = GroundStart();
  C172State state = start.state;
  const C172Demand demand = Released(start, 0.5);
  const environment::Environment crosswind{
      &testing::Airfield(), math::Vec3(0.0, -15.0 * units::kMetresPerSecondPerKnot, 0.0)};
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(TickC172(Model(), demand, crosswind, state));
  // Measured: 9.8 deg to the right after 10 s; in still air the same run holds its
  // heading within 0.13 deg (the test above).
  EXPECT_GT(Heading(state), units::DegToRad(5.0));
  EXPECT_LT(Heading(state), units::DegToRad(60.0));
}

TEST(C172Gear, NoseWheelSteersAndBrakesStop) {
  const C172Trim start = GroundStart();
  C172State state = start.state;
  C172Demand demand = Released(start, 0.4);
  demand.stick.yaw = 1.0;  // full right pedal: 10 deg of nose wheel
  for (int k = 0; k < 8000; ++k) ASSERT_TRUE(TickC172(Model(), demand, StillAir(), state));
  EXPECT_GT(Heading(state), units::DegToRad(20.0));
  // Throttle closed, full brakes: stopped within a few seconds (about 0.4 g).
  demand.stick.yaw = 0.0;
  demand.stick.throttle = 0.0;
  demand.brake_left = demand.brake_right = 1.0;
  for (int k = 0; k < 6000; ++k) ASSERT_TRUE(TickC172(Model(), demand, StillAir(), state));
  EXPECT_LT(state.body.velocity_body_mps.norm(), 0.01);
}

TEST(C172Gear, IsSkippedWellAboveTheGround) {
  const C172Trim trim = testing::StraightTrim(90.0, 300.0);
  const C172Ground ground = SampleC172Ground(Model(), trim.state.body, testing::Airfield());
  EXPECT_FALSE(ground.near);
  const C172Evaluation e = EvaluateC172(Model(), trim.state, StillAir());
  EXPECT_EQ(e.gear.force_body_n, math::Vec3::Zero());
  EXPECT_EQ(e.height_over_span, 10.0);  // out of ground effect
}

TEST(C172Crash, ATouchdownAboveTheReserveEnergySinkRateIsAHardLanding) {
  const C172Trim start = GroundStart();
  const C172State at_rest = start.state;
  EXPECT_FALSE(CheckC172Crash(Model(), at_rest, StillAir()).has_value());
  // Level attitude, sinking at 3.5 m/s (about 700 fpm), the wheels touching.
  C172State state = at_rest;
  state.body.q_ned_from_body = math::QuatFromEuler({0.0, 0.0, 0.0});
  state.body.position_ned_m.z() = -(Model().wheel_body_m[kLeftMainWheel].z() - 0.001);
  state.body.velocity_body_mps = math::Vec3(25.0, 0.0, 3.5);
  auto crash = CheckC172Crash(Model(), state, StillAir());
  ASSERT_TRUE(crash.has_value());
  EXPECT_EQ(crash->reason, C172CrashReason::kHardLanding);
  EXPECT_NEAR(crash->value, 3.5, 1e-9);
  // 2.5 m/s (500 fpm, about the 23.473 limit descent velocity) is firm, not a crash.
  state.body.velocity_body_mps.z() = 2.5;
  EXPECT_FALSE(CheckC172Crash(Model(), state, StillAir()).has_value());
}

TEST(C172Crash, AWingTipOnTheGroundIsAStructureStrike) {
  C172State state = GroundStart().state;
  state.body.q_ned_from_body =
      math::QuatFromEuler({units::DegToRad(30.0), 0.0, 0.0});  // right wing down
  const auto crash = CheckC172Crash(Model(), state, StillAir());
  ASSERT_TRUE(crash.has_value());
  EXPECT_EQ(crash->reason, C172CrashReason::kStructureStrike);
  EXPECT_EQ(crash->part, kRightWingTip);
}

TEST(C172Crash, WheelsInWaterAreACrash) {
  environment::HeightGrid grid;
  grid.spacing_m = 100.0;
  grid.rows = grid.cols = 3;
  grid.north0_m = grid.east0_m = -100.0;
  grid.height_m.assign(9, 0.0f);
  grid.surface.assign(9, environment::Surface::kWater);
  const auto lake = environment::Terrain::FromGrid(grid, {}, "lake");
  ASSERT_TRUE(lake.has_value()) << lake.error().message;
  C172TrimRequest request;
  request.kind = C172TrimKind::kGroundStart;
  EXPECT_FALSE(TrimC172(Model(), request, *lake).has_value());  // no ground start in water
  const C172State state = GroundStart().state;  // the same attitude and height, over the lake
  const auto crash =
      CheckC172Crash(Model(), state, environment::Environment{&*lake, math::Vec3::Zero()});
  ASSERT_TRUE(crash.has_value());
  EXPECT_EQ(crash->reason, C172CrashReason::kWheelsInWater);
}

}  // namespace
}  // namespace sortie::aircraft
