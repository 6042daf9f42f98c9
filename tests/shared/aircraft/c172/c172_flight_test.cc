// A whole circuit in miniature on one long runway: a scripted pilot takes off, climbs
// to 10 m, reduces the power, lowers the flaps, descends, flares, lands and brakes to
// a stop, and nothing on the way crashes, stalls or faults.
#include <gtest/gtest.h>

#include <cmath>

#include "shared/aircraft/c172/c172_gear.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

constexpr double kDt = dynamics::kStepSeconds;

// A solo student with little fuel (1,985 lb): the circuit is the same, the run shorter.
const C172Model& LightModel() {
  static const C172Model model = *MakeEmbeddedC172Model({900.0});
  return model;
}

const environment::Terrain& LongRunway() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(
      0.0, {environment::Runway{"36", 0.0, 0.0, 0.0, 0.0, 3000.0, 30.0}});
  return terrain;
}

enum class Phase { kTakeoffRoll, kClimb, kDescent, kFlare, kRollout };

TEST(C172Flight, TakesOffClimbsLandsAndStopsOnTheRunway) {
  const C172Model& model = LightModel();
  const environment::Environment env{&LongRunway(), math::Vec3::Zero()};
  C172TrimRequest request;
  request.kind = C172TrimKind::kGroundStart;
  request.north_m = 50.0;
  const auto start = TrimC172(model, request, LongRunway());
  ASSERT_TRUE(start.has_value()) << start.error().message;
  C172State state = start->state;
  C172Demand demand = start->demand;
  demand.brake_left = demand.brake_right = 0.0;
  demand.stick.throttle = 1.0;

  Phase phase = Phase::kTakeoffRoll;
  double pitch_target = 0.0, pitch_integral = 0.0, max_height = 0.0, touchdown_sink = 0.0;
  double lift_off_x = 0.0, touchdown_x = 0.0;
  int flap_presses = 0, rollout_ticks = 0;
  bool stopped = false;
  for (int k = 0; k < 90000 && !stopped; ++k) {
    const math::EulerZyx euler = math::EulerFromQuat(state.body.q_ned_from_body);
    const math::Vec3& w = state.body.omega_body_radps;
    const double speed = state.body.velocity_body_mps.norm();
    // The main wheels' height above the runway (at a level attitude).
    const double height = -state.body.position_ned_m.z() - model.wheel_body_m[kLeftMainWheel].z();
    const double cas = C172CalibratedAirspeed(
        atmosphere::UsStandard1976(-state.body.position_ned_m.z(), 0.0), speed);
    const bool on_wheels = state.gear_compression_m.maxCoeff() > 0.0;
    const math::Vec3 v_ned = dynamics::NedFromBody(state.body) * state.body.velocity_body_mps;
    max_height = std::max(max_height, height);

    // The pilot's script: a phase, its targets, the change to the next.
    switch (phase) {
      case Phase::kTakeoffRoll:
        pitch_target = cas > 55.0 * units::kMetresPerSecondPerKnot ? units::DegToRad(10.0) : -1.0;
        if (!on_wheels) {
          phase = Phase::kClimb;
          lift_off_x = state.body.position_ned_m.x();
        }
        break;
      case Phase::kClimb:
        pitch_target = units::DegToRad(8.0);
        if (height > 10.0) phase = Phase::kDescent;
        break;
      case Phase::kDescent:
        demand.stick.throttle = 0.3;
        pitch_target = 0.0;
        // Flaps to 20 deg: two presses, a tick apart.
        demand.buttons = flap_presses < 2 && k % 2 == 0 ? control::kButtonFlapsDown : 0u;
        if (demand.buttons != 0) ++flap_presses;
        if (height < 4.0) phase = Phase::kFlare;
        break;
      case Phase::kFlare:
        // Sink rate brought down with height (0.2 m/s per metre plus 0.2 m/s), by pitch.
        demand.buttons = 0;
        demand.stick.throttle = 0.1;
        pitch_target = std::clamp(units::DegToRad(2.0) + 0.1 * (v_ned.z() - (0.2 * height + 0.2)),
                                  0.0, units::DegToRad(10.0));
        if (on_wheels) {
          phase = Phase::kRollout;
          touchdown_x = state.body.position_ned_m.x();
          touchdown_sink = v_ned.z();
        }
        break;
      case Phase::kRollout:
        pitch_target = -1.0;  // elevator neutral: let the nose down
        if (++rollout_ticks > 500) demand.brake_left = demand.brake_right = 1.0;
        stopped = speed < 0.3;
        break;
    }
    // Pitch: neutral elevator (target -1) or a PI attitude hold with rate damping.
    if (pitch_target == -1.0) {
      demand.stick.pitch = 0.0;
      pitch_integral = 0.0;
    } else {
      const double error = pitch_target - euler.pitch_rad;
      const double pitch = 6.0 * error + pitch_integral - 1.0 * w.y();
      if (std::fabs(pitch) < 1.0) pitch_integral += 4.0 * error * kDt;
      demand.stick.pitch = std::clamp(pitch, -1.0, 1.0);
    }
    // The centreline: a heading back towards it (at most 5 deg), held with the pedals
    // (and the nose wheel); in the air the wings bank gently towards that heading.
    const double heading =
        std::clamp(-0.05 * state.body.position_ned_m.y() - 0.2 * v_ned.y() / std::max(speed, 5.0),
                   -units::DegToRad(5.0), units::DegToRad(5.0));
    const double heading_error = heading - euler.yaw_rad;
    demand.stick.yaw = std::clamp(3.0 * heading_error - 1.0 * w.z(), -1.0, 1.0);
    const double bank =
        on_wheels ? 0.0
                  : std::clamp(1.0 * heading_error, -units::DegToRad(10.0), units::DegToRad(10.0));
    demand.stick.roll = std::clamp(2.0 * (bank - euler.roll_rad) - 0.5 * w.x(), -1.0, 1.0);

    ASSERT_TRUE(TickC172(model, demand, env, state)) << "tick " << k;
    const auto crash = CheckC172Crash(model, state, env);
    ASSERT_FALSE(crash.has_value()) << ToString(crash->reason) << " at tick " << k;
    ASSERT_EQ(state.stall_branch, 0.0) << "stalled at tick " << k;
  }
  ASSERT_TRUE(stopped);
  EXPECT_GT(max_height, 10.0);
  EXPECT_EQ(state.flap_detent, 2u);
  // A gentle touchdown (measured 0.5 m/s, 100 fpm), well inside the 3.07 m/s crash limit.
  EXPECT_LT(touchdown_sink, 1.5);
  EXPECT_GT(touchdown_x, lift_off_x + 150.0);
  // Stopped on the runway, near its centreline.
  EXPECT_LT(state.body.position_ned_m.x(), 3000.0);
  EXPECT_LT(std::fabs(state.body.position_ned_m.y()), 5.0);
  EXPECT_NE(env.terrain->RunwayAt(state.body.position_ned_m.x(), state.body.position_ned_m.y()),
            nullptr);
}

}  // namespace
}  // namespace sortie::aircraft
